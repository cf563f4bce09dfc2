mrslam_add_library(config SOURCES options_loader.h options_loader.cc
  PROTOS validation.proto DEPS mrslam::status)
