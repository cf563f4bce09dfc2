# Owned by the eval module; see mrslam_add_library in the top CMakeLists.txt.
