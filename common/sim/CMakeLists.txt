# Owned by the sim module; see mrslam_add_library in the top CMakeLists.txt.
# The simulated wheelchair (PAPER.md 5): line world, path follower, sensor models, runs.
# scenario.cc reads scenario files (Protobuf text): the module's one file-reading edge.
mrslam_add_library(sim
  SOURCES
    line_world.h line_world.cc
    sample_clock.h sample_clock.cc
    sensor_models.h sensor_models.cc
    path_follower.h path_follower.cc
    scenario.h scenario.cc
    simulator.h simulator.cc
    generated_world.h generated_world.cc
  PROTOS scenario.proto
  DEPS mrslam::config mrslam::geometry mrslam::sensor mrslam::map mrslam::status mrslam::time
    mrslam::check)
