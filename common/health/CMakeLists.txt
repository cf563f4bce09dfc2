mrslam_add_library(health
  SOURCES
    health_report.h health_report.cc
    input_monitor.h input_monitor.cc
    latency_tracker.h latency_tracker.cc
    plausibility.h plausibility.cc
    data_clock_guard.h data_clock_guard.cc
  DEPS mrslam::time mrslam::check mrslam::sensor mrslam::status)
