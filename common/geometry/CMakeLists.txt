mrslam_add_library(geometry SOURCES angle.h pose2d.h line2d.h DEPS Eigen3::Eigen)
