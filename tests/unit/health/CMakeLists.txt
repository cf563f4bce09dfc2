mrslam_add_test(health_test SOURCES input_monitor_test.cc latency_tracker_test.cc
  plausibility_test.cc data_clock_guard_test.cc
  DEPS mrslam::health)
