mrslam_add_library(check SOURCES check.h)
