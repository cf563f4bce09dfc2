#ifndef MRSLAM_COMMON_SIM_SCENARIO_H_
#define MRSLAM_COMMON_SIM_SCENARIO_H_

// A simulation scenario: world, path, wheelchair and sensors (scenario.proto), checked and
// ready to run. Scenario files are Protobuf text; the bundled ones are in
// deploy/scenarios/ (loop.pbtxt, lshape.pbtxt over the floor of floor.pbtxt).

#include <string>
#include <vector>

#include "common/sim/line_world.h"
#include "common/sim/scenario.pb.h"
#include "common/status/status.h"

namespace mrslam::sim {

struct Scenario {
  ScenarioProto proto;  // with its world resolved (inline), defaults applied on read
  LineWorld world;
  std::vector<Eigen::Vector2d> path;  // start position, then the waypoints
};

// Validates the options against their declared limits, checks the path and builds the
// world. The proto must carry its world inline (LoadScenarioFile resolves world_file).
Status ScenarioFromProto(const ScenarioProto& proto, Scenario* scenario);

// Reads a scenario file (Protobuf text). A `world_file` is read relative to the scenario
// file's folder and replaces `world`. Errors name the file and line.
Status LoadScenarioFile(const std::string& path, Scenario* scenario);

}  // namespace mrslam::sim

#endif  // MRSLAM_COMMON_SIM_SCENARIO_H_
