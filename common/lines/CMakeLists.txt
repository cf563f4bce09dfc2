# Owned by the lines module; see mrslam_add_library in the top CMakeLists.txt.
