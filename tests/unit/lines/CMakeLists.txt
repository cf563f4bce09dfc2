# Tests of common/lines.
mrslam_add_test(lines_test
  SOURCES line_fit_test.cc multiple_line_fit_test.cc split_and_merge_test.cc
  DEPS mrslam::lines mrslam::sim)
# Its own binary: it replaces the global operator new to count allocations.
mrslam_add_test(line_extractor_test SOURCES line_extractor_test.cc
  DEPS mrslam::lines mrslam::carmen mrslam::sim)
