# Owned by the pose module; see mrslam_add_library in the top CMakeLists.txt.
