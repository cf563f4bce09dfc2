mrslam_add_library(time SOURCES time.h time.cc)
