# Owned by the sim module; see mrslam_add_library in the top CMakeLists.txt.
