# Owned by the lines module; see mrslam_add_library in the top CMakeLists.txt.
mrslam_add_library(lines
  SOURCES
    adaptive_breakpoints.h adaptive_breakpoints.cc
    corners.h corners.cc
    line_extractor.h line_extractor.cc
    line_fit.h line_fit.cc
    multiple_line_fit.h multiple_line_fit.cc
    split_and_merge.h split_and_merge.cc
  PROTOS line_extraction_options.proto
  DEPS mrslam::geometry mrslam::sensor mrslam::config mrslam::check Eigen3::Eigen)
