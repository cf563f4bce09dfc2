# Tests of common/slam.
foreach(test line_landmark data_association resampling landmark_store path_tree
    line_noise_estimator curve_chords pose_graph)
  mrslam_add_test(${test}_test SOURCES ${test}_test.cc DEPS mrslam::slam)
endforeach()
# The scan-matching tests ray cast their scans with the simulator (tests/support/wall_scan.h).
mrslam_add_test(fastslam_test SOURCES fastslam_test.cc DEPS mrslam::slam mrslam::sim)
mrslam_add_test(fastslam_log_test SOURCES fastslam_log_test.cc
  DEPS mrslam::slam mrslam::eval mrslam::carmen mrslam::lines mrslam::motion TIMEOUT 300)
mrslam_add_test(beam_map_matcher_test SOURCES beam_map_matcher_test.cc
  DEPS mrslam::slam mrslam::sim)
mrslam_add_test(laser_view_test SOURCES laser_view_test.cc DEPS mrslam::slam mrslam::sim)
mrslam_add_test(scan_match_odometry_test SOURCES scan_match_odometry_test.cc
  DEPS mrslam::slam mrslam::sim)
mrslam_add_test(loop_closure_test SOURCES loop_closure_test.cc DEPS mrslam::slam mrslam::sim)
