# Owned by the plot module; see mrslam_add_library in the top CMakeLists.txt.
mrslam_add_library(plot SOURCES svg_plot.h svg_plot.cc DEPS Eigen3::Eigen)
