mrslam_add_test(time_test SOURCES time_test.cc DEPS mrslam::time)
