# Tests of common/holds.
mrslam_add_test(holds_test
  SOURCES hold_primitives_test.cc hold_test.cc hold_factory_test.cc hold_evaluation_test.cc
  DEPS mrslam::holds)
