# Owned by the plot module; see mrslam_add_library in the top CMakeLists.txt.
