#include "common/sim/line_world.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mrslam::sim {
namespace {

// Segments shorter than this are rejected as typos in a scenario.
constexpr double kMinSegmentLength = 1e-6;
// Rays closer than this to parallel with a segment do not hit it.
constexpr double kParallelTolerance = 1e-12;
// Tolerance on the segment parameter so that a ray through an end point still hits.
constexpr double kEndPointTolerance = 1e-9;

SegmentKind KindFromProto(ObstacleKind kind) {
  switch (kind) {
    case WALL:
      return SegmentKind::kWall;
    case DOOR:
      return SegmentKind::kDoor;
    case SHELF:
      return SegmentKind::kShelf;
    case PILLAR:
      return SegmentKind::kPillar;
    case CLUTTER:
      return SegmentKind::kClutter;
    case GLASS:
      return SegmentKind::kGlass;
  }
  return SegmentKind::kWall;
}

double Cross(const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
  return u.x() * v.y() - u.y() * v.x();
}

}  // namespace

bool IsStructure(SegmentKind kind) {
  return kind == SegmentKind::kWall || kind == SegmentKind::kShelf ||
         kind == SegmentKind::kPillar || kind == SegmentKind::kGlass;
}

LineWorld::LineWorld(std::vector<WorldSegment> segments, double glass_max_incidence)
    : segments_(std::move(segments)), glass_min_cos_incidence_(std::cos(glass_max_incidence)) {}

Status LineWorld::FromProto(const WorldProto& proto, LineWorld* world) {
  std::vector<WorldSegment> segments;
  auto add = [&segments](const Eigen::Vector2d& a, const Eigen::Vector2d& b, SegmentKind kind,
                         const std::string& what) {
    if ((b - a).norm() < kMinSegmentLength) {
      return Status::Error(what + ": zero-length segment at (" + std::to_string(a.x()) + ", " +
                           std::to_string(a.y()) + ")");
    }
    segments.push_back({a, b, kind});
    return Status::Ok();
  };
  for (int i = 0; i < proto.polyline_size(); ++i) {
    const Polyline& line = proto.polyline(i);
    const std::string what =
        "polyline " + std::to_string(i) + (line.has_name() ? " (" + line.name() + ")" : "");
    if (line.xy_size() % 2 != 0 || line.xy_size() < 4) {
      return Status::Error(what + ": xy needs pairs of coordinates for at least two points, has " +
                           std::to_string(line.xy_size()) + " values");
    }
    const int n = line.xy_size() / 2;
    for (int k = 0; k + 1 < n + (line.closed() ? 1 : 0); ++k) {
      const int j = (k + 1) % n;
      Status s = add({line.xy(2 * k), line.xy(2 * k + 1)}, {line.xy(2 * j), line.xy(2 * j + 1)},
                     KindFromProto(line.kind()), what);
      if (!s.ok()) return s;
    }
  }
  for (int i = 0; i < proto.box_size(); ++i) {
    const Box& box = proto.box(i);
    const Pose2D world_from_box(box.cx(), box.cy(), box.angle_deg() * kPi / 180.0);
    const double hw = box.width() / 2, hd = box.depth() / 2;
    const Eigen::Vector2d corners[4] = {
        world_from_box * Eigen::Vector2d(-hw, -hd), world_from_box * Eigen::Vector2d(hw, -hd),
        world_from_box * Eigen::Vector2d(hw, hd), world_from_box * Eigen::Vector2d(-hw, hd)};
    for (int k = 0; k < 4; ++k) {
      segments.push_back({corners[k], corners[(k + 1) % 4], KindFromProto(box.kind())});
    }
  }
  *world = LineWorld(std::move(segments), DegToRad(proto.glass_max_incidence_deg()));
  return Status::Ok();
}

Eigen::Vector4d LineWorld::Bounds() const {
  if (segments_.empty()) return Eigen::Vector4d::Zero();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  Eigen::Vector4d bounds(kInf, kInf, -kInf, -kInf);
  for (const WorldSegment& s : segments_) {
    for (const Eigen::Vector2d& p : {s.a, s.b}) {
      bounds[0] = std::min(bounds[0], p.x());
      bounds[1] = std::min(bounds[1], p.y());
      bounds[2] = std::max(bounds[2], p.x());
      bounds[3] = std::max(bounds[3], p.y());
    }
  }
  return bounds;
}

std::optional<RayHit> LineWorld::CastRay(const Eigen::Vector2d& origin,
                                         const Eigen::Vector2d& direction, double max_range) const {
  // Ray origin + t d, segment a + u (b - a): solve origin + t d = a + u e for (t, u) by
  // Cramer's rule; a hit needs t in (0, max_range] and u in [0, 1].
  std::optional<RayHit> best;
  double best_t = max_range;
  for (size_t i = 0; i < segments_.size(); ++i) {
    const WorldSegment& s = segments_[i];
    const Eigen::Vector2d e = s.b - s.a;
    const double denom = Cross(direction, e);
    if (std::abs(denom) < kParallelTolerance * e.norm()) continue;
    const Eigen::Vector2d w = s.a - origin;
    const double t = Cross(w, e) / denom;
    const double u = Cross(w, direction) / denom;
    if (t <= 0.0 || t > best_t) continue;
    if (u < -kEndPointTolerance || u > 1.0 + kEndPointTolerance) continue;
    // |sin| of the angle between ray and segment is the cosine of the incidence angle.
    if (s.kind == SegmentKind::kGlass &&
        std::abs(denom) / e.norm() < glass_min_cos_incidence_) {
      continue;
    }
    best_t = t;
    best = RayHit{t, i};
  }
  return best;
}

std::vector<double> LineWorld::CastFan(const Pose2D& world_from_laser, double angle_min,
                                       double angle_increment, int beams, double max_range) const {
  std::vector<double> ranges(static_cast<size_t>(std::max(beams, 0)),
                             std::numeric_limits<double>::infinity());
  for (int i = 0; i < beams; ++i) {
    const double bearing = world_from_laser.theta + angle_min + i * angle_increment;
    const std::optional<RayHit> hit =
        CastRay(world_from_laser.translation(),
                Eigen::Vector2d(std::cos(bearing), std::sin(bearing)), max_range);
    if (hit) ranges[i] = hit->range;
  }
  return ranges;
}

Line2D LineThrough(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d d = (b - a).normalized();
  const Eigen::Vector2d normal(-d.y(), d.x());
  return CanonicalLine(normal.dot(a), std::atan2(normal.y(), normal.x()));
}

LineMap LineWorld::KnownMap(double sigma_rho, double sigma_theta) const {
  LineMap map;
  map.frame_id = "map";
  map.version = 1;
  uint64_t id = 1;
  for (const WorldSegment& s : segments_) {
    if (!IsStructure(s.kind)) continue;
    MapLandmark landmark;
    landmark.id = id++;
    landmark.line = LineThrough(s.a, s.b);
    landmark.covariance << sigma_rho * sigma_rho, 0.0, 0.0, sigma_theta * sigma_theta;
    landmark.first_point = s.a;
    landmark.last_point = s.b;
    landmark.existence = 1.0;
    map.landmarks.push_back(landmark);
  }
  return map;
}

}  // namespace mrslam::sim
