mrslam_add_test(health_test SOURCES input_monitor_test.cc latency_tracker_test.cc
  DEPS mrslam::health)
