mrslam_add_library(line_extractor_service
  SOURCES line_extractor_service.h line_extractor_service.cc
  PROTOS line_extractor_options.proto
  DEPS mrslam::service mrslam::lines mrslam::dds mrslam::health mrslam::logging)
mrslam_add_executable(mrslam-line-extractor SOURCES main.cc DEPS mrslam::line_extractor_service)
