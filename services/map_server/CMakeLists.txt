mrslam_add_library(map_server_service
  SOURCES map_server_service.h map_server_service.cc
  PROTOS map_server_options.proto
  DEPS mrslam::service mrslam::map_file mrslam::plot mrslam::dds mrslam::health)
mrslam_add_executable(mrslam-map-server SOURCES main.cc DEPS mrslam::map_server_service)
