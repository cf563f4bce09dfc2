#include "common/sim/generated_world.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "common/geometry/angle.h"

namespace mrslam::sim {
namespace {

using Vec = Eigen::Vector2d;

// Clutter and corners: the chair (about 0.7 m wide) needs this much free either side of
// the corridor's centre line, where it drives.
constexpr double kClearance = 0.55;
// No clutter this close to a corner: pure pursuit cuts corners by up to about 0.35 m.
constexpr double kCornerKeepOut = 2.5;
// Curved walls are drawn as chords of at most this angle.
constexpr double kArcStep = 5.0 * kPi / 180.0;

class Draw {
 public:
  explicit Draw(uint64_t seed) : rng_(seed * 0x9E3779B97F4A7C15ULL + 0x5EED) {}
  double Uniform(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(rng_() >> 11) * 0x1.0p-53;
  }
  bool Chance(double p) { return Uniform(0.0, 1.0) < p; }
  int Index(int n) { return std::min(n - 1, static_cast<int>(Uniform(0.0, n))); }

 private:
  std::mt19937_64 rng_;
};

enum class WallKind { kWall, kGlass, kNone };

// A stretch of one corridor wall, by arc length along the centre line.
struct WallStretch {
  double from = 0.0;
  double to = 0.0;
  WallKind kind = WallKind::kWall;
};

// The corridors' centre line: a closed polyline, counter-clockwise, so the ring's inside
// is on the left (+normal) and the outside on the right.
class CentreLine {
 public:
  explicit CentreLine(std::vector<Vec> points) : points_(std::move(points)) {
    arc_.push_back(0.0);
    for (size_t i = 0; i < points_.size(); ++i) {
      arc_.push_back(arc_.back() + (Point(i + 1) - Point(i)).norm());
    }
  }
  size_t size() const { return points_.size(); }
  double length() const { return arc_.back(); }
  double ArcAt(size_t vertex) const { return arc_[vertex]; }
  const Vec& Point(size_t i) const { return points_[i % points_.size()]; }
  Vec Direction(size_t segment) const {
    return (Point(segment + 1) - Point(segment)).normalized();
  }
  Vec Normal(size_t segment) const {
    const Vec d = Direction(segment);
    return Vec(-d.y(), d.x());
  }
  size_t SegmentAt(double s) const {
    const auto it = std::upper_bound(arc_.begin(), arc_.end(), s);
    const size_t i = static_cast<size_t>(std::max<ptrdiff_t>(0, it - arc_.begin() - 1));
    return std::min(i, points_.size() - 1);
  }
  Vec At(double s) const {
    const size_t i = SegmentAt(s);
    return Point(i) + Direction(i) * (s - arc_[i]);
  }
  // The point `offset` to the left (negative: right) of the centre line at `s`; at a vertex
  // the mitre point, so that wall pieces on either side of a corner meet.
  Vec Offset(double s, double offset) const {
    const size_t i = SegmentAt(s);
    if (std::abs(s - arc_[i]) < 1e-9) return Mitre(i, offset);
    if (std::abs(s - arc_[i + 1]) < 1e-9) return Mitre(i + 1, offset);
    return At(s) + Normal(i) * offset;
  }
  Vec Mitre(size_t vertex, double offset) const {
    const size_t in = (vertex + points_.size() - 1) % points_.size();
    const size_t out = vertex % points_.size();
    const Vec m = (Normal(in) + Normal(out)).normalized();
    return Point(vertex) + m * (offset / m.dot(Normal(out)));
  }
  // Vertices strictly between s0 and s1 (s0 < s1 <= length()).
  std::vector<size_t> VerticesBetween(double s0, double s1) const {
    std::vector<size_t> vertices;
    for (size_t v = 1; v <= points_.size(); ++v) {
      if (arc_[v] > s0 + 1e-9 && arc_[v] < s1 - 1e-9) vertices.push_back(v);
    }
    return vertices;
  }
  // How much the heading turns at the vertex nearest to s within `radius` (rad).
  bool NearCorner(double s, double radius) const {
    for (size_t v = 0; v <= points_.size(); ++v) {
      if (std::abs(arc_[v] - s) > radius) continue;
      const Vec a = Direction((v + points_.size() - 1) % points_.size());
      const Vec b = Direction(v % points_.size());
      if (a.dot(b) < std::cos(DegToRad(20.0))) return true;
    }
    return false;
  }

 private:
  std::vector<Vec> points_;
  std::vector<double> arc_;  // arc_[i]: arc length at vertex i; arc_[size()] = length()
};

void AddPolyline(ObstacleKind kind, const std::vector<Vec>& points, bool closed,
                 const std::string& name, WorldProto* world) {
  if (points.size() < 2) return;
  Polyline* line = world->add_polyline();
  line->set_kind(kind);
  line->set_name(name);
  line->set_closed(closed);
  for (const Vec& p : points) {
    line->add_xy(p.x());
    line->add_xy(p.y());
  }
}

std::vector<Vec> Circle(const Vec& centre, double radius, int sides) {
  std::vector<Vec> points;
  for (int k = 0; k < sides; ++k) {
    const double a = 2.0 * kPi * k / sides;
    points.push_back(centre + radius * Vec(std::cos(a), std::sin(a)));
  }
  return points;
}

// An arc of the circle (centre, radius) from angle a0 to a1 (a1 > a0), in chords.
std::vector<Vec> Arc(const Vec& centre, double radius, double a0, double a1) {
  const int pieces = std::max(1, static_cast<int>(std::ceil((a1 - a0) / kArcStep)));
  std::vector<Vec> points;
  for (int k = 0; k <= pieces; ++k) {
    const double a = a0 + (a1 - a0) * k / pieces;
    points.push_back(centre + radius * Vec(std::cos(a), std::sin(a)));
  }
  return points;
}

ObstacleKind ToProto(WallKind kind) { return kind == WallKind::kGlass ? GLASS : WALL; }

// Marks [from, to] of a wall as `kind`, splitting the stretches it overlaps.
void Mark(std::vector<WallStretch>* wall, double from, double to, WallKind kind) {
  std::vector<WallStretch> out;
  for (const WallStretch& w : *wall) {
    if (w.to <= from || w.from >= to) {
      out.push_back(w);
      continue;
    }
    if (w.from < from) out.push_back({w.from, from, w.kind});
    if (w.to > to) out.push_back({to, w.to, w.kind});
  }
  out.push_back({std::max(from, 0.0), to, kind});
  std::sort(out.begin(), out.end(),
            [](const WallStretch& a, const WallStretch& b) { return a.from < b.from; });
  *wall = std::move(out);
}

struct Side {
  size_t first_vertex = 0;  // where it starts on the centre line
  size_t end_vertex = 0;    // the next corner
  bool straight = true;
};

enum class Feature { kAtrium, kArc, kFeatureless, kGlass, kGaps, kDoors };

const char* FeatureName(Feature f) {
  switch (f) {
    case Feature::kAtrium:
      return "atrium";
    case Feature::kArc:
      return "arc";
    case Feature::kFeatureless:
      return "featureless";
    case Feature::kGlass:
      return "glass wall";
    case Feature::kGaps:
      return "missing walls";
    case Feature::kDoors:
      return "doors";
  }
  return "?";
}

void SetSensors(uint64_t seed, SensorOptions* sensors, std::ostringstream* about) {
  EncoderOptions* encoders = sensors->mutable_encoders();
  GyroOptions* gyro = sensors->mutable_gyro();
  switch (seed % 3) {
    case 0:
      encoders->set_slip_sigma(0.004);
      encoders->set_wheelbase_error(0.005);
      encoders->set_left_radius_error(0.0004);
      encoders->set_right_radius_error(-0.0002);
      gyro->set_bias(1e-4);
      gyro->set_noise_sigma(1e-3);
      gyro->set_bias_walk_sigma(5e-6);
      *about << "odometry noise low";
      break;
    case 1:
      *about << "odometry noise medium (the simulator's defaults)";
      break;
    default:
      encoders->set_slip_sigma(0.03);
      encoders->set_wheelbase_error(0.03);
      encoders->set_left_radius_error(0.004);
      encoders->set_right_radius_error(-0.003);
      gyro->set_bias(1e-3);
      gyro->set_noise_sigma(4e-3);
      gyro->set_bias_walk_sigma(5e-5);
      *about << "odometry noise high";
      break;
  }
  LaserOptions* laser = sensors->mutable_laser();
  laser->set_angle_min_deg(-90);
  if ((seed / 3) % 2 == 0) {
    laser->set_num_beams(361);
    laser->set_angle_increment_deg(0.5);
    *about << ", laser 361 beams at 0.5 deg";
  } else {
    laser->set_num_beams(180);
    laser->set_angle_increment_deg(1.0);
    *about << ", laser 180 beams at 1 deg";
  }
}

}  // namespace

ScenarioProto GenerateScenario(uint64_t seed) {
  Draw draw(seed);
  const double width = draw.Uniform(2.2, 3.4);
  const double half = width / 2;
  const double lx = draw.Uniform(24, 60);
  const double ly = draw.Uniform(14, 30);
  const Vec corners[4] = {{0, 0}, {lx, 0}, {lx, ly}, {0, ly}};
  const double side_length[4] = {lx, ly, lx, ly};

  // Which side gets which feature: the curved one anywhere, the line-poor one on the longest
  // straight side left, missing walls and doors on the other two.
  std::vector<Feature> features(4, Feature::kDoors);
  const int curved = draw.Index(4);
  int line_poor = -1;
  for (int k = 0; k < 4; ++k) {
    if (k == curved) continue;
    if (line_poor < 0 || side_length[k] > side_length[line_poor] + 1e-9) line_poor = k;
  }
  const double perpendicular = (curved % 2 == 0) ? ly : lx;  // across the ring
  const double atrium_radius_max =
      std::min({7.0, perpendicular - width - 2.0, side_length[curved] / 2 - 3.0});
  const bool atrium = draw.Chance(0.5) && atrium_radius_max >= 3.5;
  features[curved] = atrium ? Feature::kAtrium : Feature::kArc;
  features[line_poor] = draw.Chance(0.5) ? Feature::kFeatureless : Feature::kGlass;
  std::vector<int> rest;
  for (int k = 0; k < 4; ++k) {
    if (k != curved && k != line_poor) rest.push_back(k);
  }
  const bool gaps_first = draw.Chance(0.5);
  features[rest[gaps_first ? 0 : 1]] = Feature::kGaps;
  features[rest[gaps_first ? 1 : 0]] = Feature::kDoors;

  // The centre line; an arc side bows into the ring by its sagitta.
  std::vector<Vec> points;
  Side sides[4];
  double sagitta = 0.0;
  for (int k = 0; k < 4; ++k) {
    const Vec a = corners[k], b = corners[(k + 1) % 4];
    sides[k].first_vertex = points.size();
    points.push_back(a);
    if (features[k] == Feature::kArc) {
      const double chord = (b - a).norm();
      sagitta = std::min(draw.Uniform(0.08, 0.18) * chord, perpendicular - 2 * width - 2.0);
      if (sagitta < 1.0) {
        features[k] = Feature::kFeatureless;  // too narrow a ring to bow
        continue;
      }
      sides[k].straight = false;
      const Vec d = (b - a).normalized();
      const Vec n(-d.y(), d.x());
      const double radius = (chord * chord / 4 + sagitta * sagitta) / (2 * sagitta);
      const Vec centre = (a + b) / 2 + n * (sagitta - radius);
      const double half_angle = std::asin(chord / 2 / radius);
      const double mid_angle = std::atan2(n.y(), n.x());
      // From a to b: clockwise about the centre, which lies outside the ring.
      const int pieces = std::max(2, static_cast<int>(std::ceil(2 * half_angle / kArcStep)));
      for (int i = 1; i < pieces; ++i) {
        const double angle = mid_angle + half_angle - 2 * half_angle * i / pieces;
        points.push_back(centre + radius * Vec(std::cos(angle), std::sin(angle)));
      }
    }
  }
  const CentreLine centre(points);
  for (int k = 0; k < 4; ++k) {
    sides[k].end_vertex = (k == 3) ? centre.size() : sides[(k + 1) % 4].first_vertex;
  }

  ScenarioProto scenario;
  std::ostringstream about;
  about << "generated world " << seed << ": ring " << std::lround(lx) << " m x "
        << std::lround(ly) << " m, corridors " << std::round(width * 10) / 10 << " m wide;";
  scenario.set_name("generated-" + std::to_string(seed));
  WorldProto* world = scenario.mutable_world();
  world->set_name("generated-" + std::to_string(seed));

  // Walls: index 0 inside the ring (left, +half), 1 outside (right, -half).
  std::vector<WallStretch> walls[2];
  for (auto& wall : walls) wall.push_back({0.0, centre.length(), WallKind::kWall});
  const double wall_offset[2] = {half, -half};
  const double away[2] = {1.0, -1.0};  // from the corridor into the space behind each wall
  std::vector<std::pair<double, double>> keep_clear;  // arc ranges with no clutter strewn
  int door_count = 0, gap_count = 0, pillar_count = 0;

  for (int k = 0; k < 4; ++k) {
    const double s0 = centre.ArcAt(sides[k].first_vertex);
    const double s1 = centre.ArcAt(sides[k].end_vertex);
    const double length = s1 - s0;
    const Vec d = centre.Direction(sides[k].first_vertex);
    const Vec n = centre.Normal(sides[k].first_vertex);
    about << " " << FeatureName(features[k]);
    switch (features[k]) {
      case Feature::kAtrium: {
        const double radius = draw.Uniform(3.5, atrium_radius_max);
        const double mid = (s0 + s1) / 2;
        const Vec c = centre.At(mid);
        const double along = std::sqrt(radius * radius - half * half);
        for (auto& wall : walls) Mark(&wall, mid - along, mid + along, WallKind::kNone);
        keep_clear.push_back({mid - radius - 1.0, mid + radius + 1.0});
        const double direction = std::atan2(d.y(), d.x());
        const double entry = std::atan2(half, along);
        AddPolyline(WALL, Arc(c, radius, direction + entry, direction + kPi - entry), false,
                    "atrium wall, inside the ring", world);
        AddPolyline(WALL, Arc(c, radius, direction + kPi + entry, direction + 2 * kPi - entry),
                    false, "atrium wall, outside the ring", world);
        for (int j = 0; j < 4; ++j) {
          const double a = direction + kPi / 4 + j * kPi / 2 + draw.Uniform(-0.2, 0.2);
          const Vec at = c + 0.62 * radius * Vec(std::cos(a), std::sin(a));
          AddPolyline(PILLAR, Circle(at, draw.Uniform(0.2, 0.4), 12), true,
                      "atrium pillar " + std::to_string(j), world);
          ++pillar_count;
        }
        // People in the atrium, off the path through it.
        const int people = draw.Index(5);
        for (int j = 0; j < people; ++j) {
          const double lateral = (draw.Chance(0.5) ? 1 : -1) * draw.Uniform(1.2, 0.45 * radius);
          const Vec at = c + d * draw.Uniform(-0.5, 0.5) * radius + n * lateral;
          AddPolyline(CLUTTER, Circle(at, draw.Uniform(0.18, 0.28), 8), true,
                      "person in the atrium", world);
        }
        about << " (r " << std::round(radius * 10) / 10 << " m, 4 pillars)";
        break;
      }
      case Feature::kArc:
        about << " (sagitta " << std::round(sagitta * 10) / 10 << " m)";
        break;
      case Feature::kFeatureless:
        about << " (" << std::lround(length) << " m)";
        break;
      case Feature::kGlass: {
        const int wall = draw.Index(2);
        Mark(&walls[wall], s0 + 2.0, s1 - 2.0, WallKind::kGlass);
        about << " (" << std::lround(length - 4) << " m, " << (wall == 0 ? "inner" : "outer")
              << ")";
        break;
      }
      case Feature::kGaps: {
        for (int wall = 0; wall < 2; ++wall) {
          double s = s0 + draw.Uniform(3.0, 6.0);
          while (true) {
            const double gap = draw.Uniform(1.5, 5.0);
            if (s + gap > s1 - 3.0) break;
            if (draw.Chance(0.7)) {
              Mark(&walls[wall], s, s + gap, WallKind::kNone);
              ++gap_count;
            }
            s += gap + draw.Uniform(3.0, 8.0);
          }
        }
        break;
      }
      case Feature::kDoors: {
        constexpr double kDoorWidth = 0.9;
        for (int wall = 0; wall < 2; ++wall) {
          double s = s0 + draw.Uniform(2.5, 6.0);
          while (s + kDoorWidth < s1 - 2.5) {
            Mark(&walls[wall], s, s + kDoorWidth, WallKind::kNone);
            const Vec hinge = centre.Offset(s, wall_offset[wall]);
            if (draw.Chance(0.3)) {  // closed, set back a little into its frame
              AddPolyline(DOOR, {hinge + n * away[wall] * 0.04,
                                 centre.Offset(s + kDoorWidth, wall_offset[wall]) +
                                     n * away[wall] * 0.04},
                          false, "closed door", world);
            } else {  // open into the room behind it
              AddPolyline(DOOR, {hinge, hinge + n * away[wall] * (kDoorWidth - 0.05)}, false,
                          "open door", world);
            }
            ++door_count;
            s += kDoorWidth + draw.Uniform(4.0, 9.0);
          }
        }
        break;
      }
    }
    about << (k < 3 ? "," : ";");
  }

  for (int wall = 0; wall < 2; ++wall) {
    for (const WallStretch& stretch : walls[wall]) {
      if (stretch.kind == WallKind::kNone || stretch.to - stretch.from < 1e-6) continue;
      std::vector<Vec> line = {centre.Offset(stretch.from, wall_offset[wall])};
      for (size_t v : centre.VerticesBetween(stretch.from, stretch.to)) {
        line.push_back(centre.Mitre(v, wall_offset[wall]));
      }
      line.push_back(centre.Offset(stretch.to, wall_offset[wall]));
      AddPolyline(ToProto(stretch.kind), line, false,
                  wall == 0 ? "corridor wall, inside the ring" : "corridor wall, outside the ring",
                  world);
    }
  }

  // Clutter along the corridors: people and furniture against the walls, clear of the path,
  // the corners and the atrium.
  const double density = draw.Uniform(0.0, 0.15);  // per metre of corridor
  int people = 0, furniture = 0;
  for (double s = draw.Uniform(0.5, 3.0); s < centre.length();
       s += density > 0 ? draw.Uniform(0.5, 1.5) / density : centre.length()) {
    if (centre.NearCorner(s, kCornerKeepOut)) continue;
    bool clear = true;
    for (const auto& [from, to] : keep_clear) clear = clear && (s < from || s > to);
    if (!clear) continue;
    const size_t segment = centre.SegmentAt(s);
    const Vec n = centre.Normal(segment);
    const Vec d = centre.Direction(segment);
    const int wall = draw.Index(2);
    const double side = wall == 0 ? 1.0 : -1.0;
    if (draw.Chance(0.5)) {
      const double radius = draw.Uniform(0.18, 0.28);
      if (half - radius - 0.05 < kClearance + radius) continue;  // too narrow here
      const double lateral = draw.Uniform(kClearance + radius, half - radius - 0.05);
      AddPolyline(CLUTTER, Circle(centre.At(s) + n * side * lateral, radius, 8), true,
                  "person", world);
      ++people;
    } else {
      if (half - kClearance - 0.05 < 0.3) continue;  // no room for furniture
      const double depth = draw.Uniform(0.3, half - kClearance - 0.05);
      const double along = draw.Uniform(0.5, 1.2);
      Box* box = world->add_box();
      box->set_kind(CLUTTER);
      box->set_name("furniture");
      const Vec at = centre.At(s) + n * side * (half - 0.05 - depth / 2);
      box->set_cx(at.x());
      box->set_cy(at.y());
      box->set_width(along);
      box->set_depth(depth);
      box->set_angle_deg(RadToDeg(std::atan2(d.y(), d.x())));
      ++furniture;
    }
  }

  // The building's shell, far enough out that beams through the gaps meet something.
  Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
  for (const Polyline& line : world->polyline()) {
    for (int i = 0; i + 1 < line.xy_size(); i += 2) {
      lo = lo.cwiseMin(Vec(line.xy(i), line.xy(i + 1)));
      hi = hi.cwiseMax(Vec(line.xy(i), line.xy(i + 1)));
    }
  }
  lo.array() -= draw.Uniform(3.0, 8.0);
  hi.array() += draw.Uniform(3.0, 8.0);
  AddPolyline(WALL, {lo, {hi.x(), lo.y()}, hi, {lo.x(), hi.y()}}, true, "building shell",
              world);

  about << " " << door_count << " doors, " << gap_count << " gaps, " << pillar_count
        << " pillars, " << people << " people and " << furniture << " pieces of furniture; ";
  SetSensors(seed, scenario.mutable_sensors(), &about);
  scenario.set_description(about.str());

  // Once round, from 1.5 m along the first side back to the same pose.
  const double start_s = 1.5;
  const Vec start = centre.At(start_s);
  const double heading = std::atan2(centre.Direction(0).y(), centre.Direction(0).x());
  PathProto* path = scenario.mutable_path();
  path->mutable_start()->set_x(start.x());
  path->mutable_start()->set_y(start.y());
  path->mutable_start()->set_theta(heading);
  for (size_t v = 1; v <= centre.size(); ++v) {
    if (centre.ArcAt(v) <= start_s) continue;
    const Vec p = centre.Point(v);
    path->add_waypoints_xy(p.x());
    path->add_waypoints_xy(p.y());
  }
  path->add_waypoints_xy(start.x());
  path->add_waypoints_xy(start.y());
  path->set_goal_theta(heading);
  return scenario;
}

}  // namespace mrslam::sim
