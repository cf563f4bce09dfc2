#include "common/eval/relations.h"

#include <cmath>
#include <fstream>
#include <sstream>

namespace mrslam::eval {
namespace {

// Tolerance for the out-of-plane fields that must be zero in a 2D benchmark file.
constexpr double kPlanarTolerance = 1e-6;

}  // namespace

Status ParseRelations(std::istream& in, const std::string& source_name,
                      std::vector<Relation>* relations) {
  relations->clear();
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    const size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::string where = source_name + ":" + std::to_string(line_number) + ": ";
    std::istringstream row(line);
    std::string t1, t2, extra;
    double x, y, z, roll, pitch, yaw;
    if (!(row >> t1 >> t2 >> x >> y >> z >> roll >> pitch >> yaw)) {
      return Status::Error(where + "expected `timestamp1 timestamp2 x y z roll pitch yaw`");
    }
    if (row >> extra) return Status::Error(where + "unexpected extra field \"" + extra + "\"");
    const std::optional<Time> from = ParseTimeSeconds(t1);
    const std::optional<Time> to = ParseTimeSeconds(t2);
    if (!from) return Status::Error(where + "bad timestamp1 \"" + t1 + "\"");
    if (!to) return Status::Error(where + "bad timestamp2 \"" + t2 + "\"");
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(yaw)) {
      return Status::Error(where + "relation is not finite");
    }
    if (std::abs(z) > kPlanarTolerance || std::abs(roll) > kPlanarTolerance ||
        std::abs(pitch) > kPlanarTolerance) {
      return Status::Error(where + "z, roll and pitch must be 0 for a planar relation");
    }
    relations->push_back({*from, *to, Pose2D(x, y, yaw)});
  }
  return Status::Ok();
}

Status ReadRelationsFile(const std::string& path, std::vector<Relation>* relations) {
  std::ifstream in(path);
  if (!in) return Status::Error("cannot open relations file " + path);
  return ParseRelations(in, path, relations);
}

}  // namespace mrslam::eval
