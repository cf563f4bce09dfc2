# The multirate scheduler (PAPER.md 4): streams merged in stamp order, predictions every
# Ts through the holds, updates at the measurement stamps.
mrslam_add_library(fusion
  SOURCES
    multirate_filter.h
    multirate_scheduler.h multirate_scheduler.cc
  PROTOS scheduler_options.proto
  DEPS mrslam::holds mrslam::sensor mrslam::time mrslam::status mrslam::config Eigen3::Eigen
  PRIVATE_DEPS mrslam::check)
