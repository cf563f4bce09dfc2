mrslam_add_library(acquisition_service
  SOURCES acquisition_service.h acquisition_service.cc replay_clock.h
  PROTOS acquisition_options.proto
  DEPS mrslam::service mrslam::sensor_log mrslam::sim mrslam::dds mrslam::eval)
mrslam_add_executable(mrslam-acquisition SOURCES main.cc
  DEPS mrslam::acquisition_service mrslam::number_flag)
