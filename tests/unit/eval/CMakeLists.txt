# Tests of common/eval.
mrslam_add_test(trajectory_test SOURCES trajectory_test.cc DEPS mrslam::eval)
mrslam_add_test(relations_metric_test SOURCES relations_metric_test.cc DEPS mrslam::eval)
mrslam_add_test(absolute_trajectory_error_test SOURCES absolute_trajectory_error_test.cc
  DEPS mrslam::eval)
