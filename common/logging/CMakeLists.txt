mrslam_add_library(logging SOURCES logging.h logging.cc PROTOS logging_options.proto
  DEPS spdlog::spdlog mrslam::config)
