# Differential-drive motion model: exact arc integration, Jacobians, process noise, and
# (v, w) from encoder odometry.
mrslam_add_library(motion
  SOURCES
    arc_motion.h
    diff_drive_model.h diff_drive_model.cc
    odometry_velocity.h odometry_velocity.cc
  PROTOS motion_model_options.proto
  DEPS mrslam::geometry mrslam::sensor mrslam::time mrslam::status mrslam::config Eigen3::Eigen
  PRIVATE_DEPS mrslam::check)
