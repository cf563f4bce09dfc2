# Owned by the motion module; see mrslam_add_library in the top CMakeLists.txt.
