# Asynchronous holds (PAPER.md 3, Algorithm 3, Table 2).
mrslam_add_library(holds
  SOURCES
    hold.h hold.cc
    hold_primitives.h hold_primitives.cc
    hold_factory.h hold_factory.cc
    hold_evaluation.h hold_evaluation.cc
  PROTOS hold_options.proto
  DEPS mrslam::time mrslam::status mrslam::config Eigen3::Eigen
  PRIVATE_DEPS mrslam::check)
