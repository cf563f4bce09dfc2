mrslam_add_library(map SOURCES line_map.h DEPS mrslam::geometry mrslam::time)
