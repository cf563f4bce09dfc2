# Tests of common/fusion.
mrslam_add_test(fusion_test SOURCES multirate_scheduler_test.cc DEPS mrslam::fusion)
