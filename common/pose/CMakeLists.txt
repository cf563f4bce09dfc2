# Owned by the pose module; see mrslam_add_library in the top CMakeLists.txt.
mrslam_add_library(pose
  SOURCES
    pose_from_lines.h pose_from_lines.cc
    araujo_pose.h araujo_pose.cc
    scan_matcher.h scan_matcher.cc
    scan_submap.h scan_submap.cc
  PROTOS scan_match_options.proto
  DEPS mrslam::geometry mrslam::sensor mrslam::config Eigen3::Eigen)
