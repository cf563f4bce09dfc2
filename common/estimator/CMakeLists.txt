mrslam_add_library(estimator
  SOURCES slam_estimator.h slam_estimator.cc
  PROTOS estimator_options.proto
  DEPS mrslam::slam mrslam::fusion mrslam::motion mrslam::lines mrslam::map mrslam::sensor
    mrslam::config)
