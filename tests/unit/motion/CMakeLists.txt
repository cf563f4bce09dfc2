# Tests of common/motion.
mrslam_add_test(motion_test
  SOURCES arc_motion_test.cc diff_drive_model_test.cc odometry_velocity_test.cc
  DEPS mrslam::motion)
