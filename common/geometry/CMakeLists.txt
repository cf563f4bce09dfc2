mrslam_add_library(geometry SOURCES angle.h pose2d.h pose_mean.h line2d.h DEPS Eigen3::Eigen)
