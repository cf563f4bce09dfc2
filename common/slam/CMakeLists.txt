# Owned by the slam module; see mrslam_add_library in the top CMakeLists.txt.
mrslam_add_library(slam
  SOURCES
    line_landmark.h line_landmark.cc
    landmark_store.h landmark_store.cc
    path_tree.h path_tree.cc
    resampling.h resampling.cc
    data_association.h data_association.cc
    beam_map_matcher.h beam_map_matcher.cc
    laser_view.h laser_view.cc
    scan_match_odometry.h scan_match_odometry.cc
    line_noise_estimator.h line_noise_estimator.cc
    fastslam.h fastslam.cc
    curve_chords.h curve_chords.cc
    mcl.h mcl.cc
    pose_graph.h pose_graph.cc
    loop_closure.h loop_closure.cc
  PROTOS fastslam_options.proto map_match_options.proto line_noise_options.proto
  DEPS mrslam::geometry mrslam::time mrslam::sensor mrslam::map mrslam::status mrslam::config
    mrslam::motion mrslam::pose Eigen3::Eigen
  PRIVATE_DEPS mrslam::check)
