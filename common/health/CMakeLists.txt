mrslam_add_library(health SOURCES health_report.h health_report.cc DEPS mrslam::time)
