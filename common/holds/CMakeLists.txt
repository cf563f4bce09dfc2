# Owned by the holds module; see mrslam_add_library in the top CMakeLists.txt.
