# Pure libraries (no DDS, no I/O in the algorithms), one folder a module. common/dds is
# the one exception: the only library that talks to Cyclone DDS.

mrslam_add_library(time SOURCES time/time.cc)
mrslam_add_library(status SOURCES status/status.h)
mrslam_add_library(geometry SOURCES geometry/angle.h geometry/pose2d.h geometry/line2d.h
  DEPS Eigen3::Eigen)
mrslam_add_library(sensor SOURCES sensor/sensor_data.h sensor/pose_estimate.h
  DEPS mrslam::geometry mrslam::time)
mrslam_add_library(map SOURCES map/line_map.h DEPS mrslam::geometry mrslam::time)
mrslam_add_library(health SOURCES health/health_report.cc DEPS mrslam::time)
mrslam_add_library(config SOURCES config/options_loader.cc
  PROTOS config/validation.proto DEPS mrslam::status)
mrslam_add_library(logging SOURCES logging/logging.cc DEPS spdlog::spdlog)

add_subdirectory(dds)
