# Tests of common/io.

# --- engineer sim ---
mrslam_add_test(map_file_test SOURCES map_file_test.cc DEPS mrslam::map_file)
mrslam_add_test(recording_test SOURCES recording_test.cc DEPS mrslam::recording ZLIB::ZLIB)
mrslam_add_test(unused_path_test SOURCES unused_path_test.cc DEPS mrslam::recording)
mrslam_add_test(carmen_writer_test SOURCES carmen_writer_test.cc
  DEPS mrslam::carmen_writer mrslam::carmen)
# --- end engineer sim ---

# --- engineer lines: CARMEN reader ---
mrslam_add_test(carmen_reader_test SOURCES carmen_reader_test.cc DEPS mrslam::carmen)
# --- end engineer lines ---

# --- lead: the one way in for logs ---
mrslam_add_test(sensor_log_test SOURCES sensor_log_test.cc DEPS mrslam::sensor_log mrslam::recording)
mrslam_add_test(odometry_clock_test SOURCES odometry_clock_test.cc DEPS mrslam::odometry_clock)
mrslam_add_test(laser_mount_test SOURCES laser_mount_test.cc DEPS mrslam::laser_mount)
# --- end lead ---
