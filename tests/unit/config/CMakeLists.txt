mrslam_add_library(test_options_proto SOURCES PROTOS test_options.proto DEPS mrslam::config)
mrslam_add_test(options_loader_test SOURCES options_loader_test.cc
  DEPS mrslam::config mrslam::test_options_proto)
