mrslam_add_library(recorder_service
  SOURCES recorder_service.h recorder_service.cc
  PROTOS recorder_options.proto
  DEPS mrslam::service mrslam::recording mrslam::dds mrslam::health)
mrslam_add_executable(mrslam-recorder SOURCES main.cc DEPS mrslam::recorder_service)
