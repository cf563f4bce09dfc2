# Owned by the fusion module; see mrslam_add_library in the top CMakeLists.txt.
