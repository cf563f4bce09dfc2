#include "common/sim/scenario.h"

#include <fstream>
#include <sstream>

#include "common/config/options_loader.h"

namespace mrslam::sim {
namespace {

Status ReadText(const std::string& path, std::string* text) {
  std::ifstream in(path);
  if (!in) return Status::Error("cannot open " + path);
  std::ostringstream contents;
  contents << in.rdbuf();
  *text = contents.str();
  return Status::Ok();
}

}  // namespace

Status ScenarioFromProto(const ScenarioProto& proto, Scenario* scenario) {
  Status valid = CheckOptions(proto);
  if (!valid.ok()) return valid;
  Scenario result;
  result.proto = proto;
  const PathProto& path = proto.path();
  if (path.waypoints_xy_size() % 2 != 0 || path.waypoints_xy_size() < 2) {
    return Status::Error("path.waypoints_xy needs x, y pairs for at least one waypoint, has " +
                         std::to_string(path.waypoints_xy_size()) + " values");
  }
  result.path.emplace_back(path.start().x(), path.start().y());
  for (int i = 0; i + 1 < path.waypoints_xy_size(); i += 2) {
    result.path.emplace_back(path.waypoints_xy(i), path.waypoints_xy(i + 1));
  }
  double length = 0.0;
  for (size_t i = 1; i < result.path.size(); ++i) {
    length += (result.path[i] - result.path[i - 1]).norm();
  }
  if (length <= 0.0) return Status::Error("path has zero length");
  Status world = LineWorld::FromProto(proto.world(), &result.world);
  if (!world.ok()) return Status::Error("world: " + world.message());
  if (result.world.segments().empty()) return Status::Error("world has no obstacles");
  *scenario = std::move(result);
  return Status::Ok();
}

Status LoadScenarioFile(const std::string& path, Scenario* scenario) {
  std::string text;
  Status status = ReadText(path, &text);
  if (!status.ok()) return status;
  ScenarioProto proto;
  status = ParseOptionsText(text, path, &proto);
  if (!status.ok()) return status;
  if (proto.has_world_file()) {
    const size_t slash = path.find_last_of('/');
    const std::string dir = slash == std::string::npos ? "" : path.substr(0, slash + 1);
    const std::string world_path = !proto.world_file().empty() && proto.world_file()[0] == '/'
                                       ? proto.world_file()
                                       : dir + proto.world_file();
    status = ReadText(world_path, &text);
    if (!status.ok()) return Status::Error(path + ": world_file: " + status.message());
    WorldProto world;
    status = ParseOptionsText(text, world_path, &world);
    if (!status.ok()) return status;
    *proto.mutable_world() = world;
    proto.clear_world_file();
  }
  status = ScenarioFromProto(proto, scenario);
  if (!status.ok()) return Status::Error(path + ": " + status.message());
  return Status::Ok();
}

}  // namespace mrslam::sim
