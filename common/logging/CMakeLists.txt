mrslam_add_library(logging SOURCES logging.h logging.cc DEPS spdlog::spdlog)
