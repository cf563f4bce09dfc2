# Owned by the io module; see mrslam_add_library in the top CMakeLists.txt.

# --- engineer sim: map files, recordings, CARMEN writer ---
find_package(ZLIB REQUIRED)
mrslam_add_library(atomic_file SOURCES atomic_file.h atomic_file.cc DEPS mrslam::status)
mrslam_add_library(map_file SOURCES map_file.h map_file.cc PROTOS line_map.proto
  DEPS mrslam::map mrslam::status PRIVATE_DEPS mrslam::atomic_file ZLIB::ZLIB)
mrslam_add_library(recording SOURCES recording.h recording.cc unused_path.h unused_path.cc PROTOS recording.proto
  DEPS mrslam::map_file mrslam::sensor mrslam::map mrslam::status
  PRIVATE_DEPS mrslam::atomic_file ZLIB::ZLIB)
mrslam_add_library(carmen_writer SOURCES carmen_writer.h carmen_writer.cc
  DEPS mrslam::sensor mrslam::geometry mrslam::time mrslam::status)
# --- end engineer sim ---

# --- engineer lines: CARMEN text log reader (FLASER, ROBOTLASER1, ODOM) ---
mrslam_add_library(carmen SOURCES carmen_reader.h carmen_reader.cc
  DEPS mrslam::sensor mrslam::geometry mrslam::time mrslam::status)
# --- end engineer lines ---

# --- lead: a whole log's sensor inputs, from CARMEN or a recording ---
mrslam_add_library(odometry_clock SOURCES odometry_clock.h odometry_clock.cc
  DEPS mrslam::sensor mrslam::geometry mrslam::time)
mrslam_add_library(laser_mount SOURCES laser_mount.h laser_mount.cc DEPS mrslam::geometry)
mrslam_add_library(sensor_log SOURCES sensor_log.h sensor_log.cc
  DEPS mrslam::sensor mrslam::status mrslam::carmen PRIVATE_DEPS mrslam::recording mrslam::odometry_clock mrslam::laser_mount)
# --- end lead ---
