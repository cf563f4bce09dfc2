mrslam_add_test(geometry_test SOURCES angle_test.cc pose2d_test.cc line2d_test.cc
  DEPS mrslam::geometry)
