mrslam_add_test(conversions_test SOURCES conversions_test.cc DEPS mrslam::dds)
mrslam_add_test(reactor_test SOURCES reactor_test.cc DEPS mrslam::dds LABELS "unit;dds")
