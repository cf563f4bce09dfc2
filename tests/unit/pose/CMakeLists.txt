# Tests of common/pose.
mrslam_add_test(pose_test SOURCES pose_from_lines_test.cc DEPS mrslam::pose)
mrslam_add_test(scan_matcher_test SOURCES scan_matcher_test.cc DEPS mrslam::pose mrslam::sim)
mrslam_add_test(scan_submap_test SOURCES scan_submap_test.cc DEPS mrslam::pose mrslam::sim)
