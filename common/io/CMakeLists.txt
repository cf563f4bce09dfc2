# Owned by the io module; see mrslam_add_library in the top CMakeLists.txt.
