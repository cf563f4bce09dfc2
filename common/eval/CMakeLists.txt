# Owned by the eval module; see mrslam_add_library in the top CMakeLists.txt.
mrslam_add_library(eval
  SOURCES
    trajectory.h trajectory.cc
    relations.h relations.cc
    relations_metric.h relations_metric.cc
    absolute_trajectory_error.h absolute_trajectory_error.cc
  DEPS mrslam::geometry mrslam::time mrslam::status mrslam::check)
