mrslam_add_test(logging_test SOURCES logging_test.cc DEPS mrslam::logging)
