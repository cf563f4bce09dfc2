# Tests of common/sim.
mrslam_add_test(line_world_test SOURCES line_world_test.cc DEPS mrslam::sim)
mrslam_add_test(sample_clock_test SOURCES sample_clock_test.cc DEPS mrslam::sim)
mrslam_add_test(sensor_models_test SOURCES sensor_models_test.cc DEPS mrslam::sim)
mrslam_add_test(simulator_test SOURCES simulator_test.cc DEPS mrslam::sim)
mrslam_add_test(sim_logs_test SOURCES sim_logs_test.cc
  DEPS mrslam::sim mrslam::carmen_writer mrslam::carmen mrslam::recording)
mrslam_add_test(path_follower_test SOURCES path_follower_test.cc DEPS mrslam::sim)
mrslam_add_test(generated_world_test SOURCES generated_world_test.cc DEPS mrslam::sim)
