mrslam_add_library(sensor SOURCES sensor_data.h pose_estimate.h DEPS mrslam::geometry mrslam::time)
