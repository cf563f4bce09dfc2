# Tests of common/slam.
foreach(test line_landmark data_association resampling landmark_store path_tree fastslam)
  mrslam_add_test(${test}_test SOURCES ${test}_test.cc DEPS mrslam::slam)
endforeach()
mrslam_add_test(fastslam_log_test SOURCES fastslam_log_test.cc
  DEPS mrslam::slam mrslam::eval mrslam::carmen mrslam::lines mrslam::motion TIMEOUT 300)
