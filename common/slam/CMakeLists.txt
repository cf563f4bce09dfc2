# Owned by the slam module; see mrslam_add_library in the top CMakeLists.txt.
