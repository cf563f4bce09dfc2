mrslam_add_library(status SOURCES status.h)
