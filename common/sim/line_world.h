#ifndef MRSLAM_COMMON_SIM_LINE_WORLD_H_
#define MRSLAM_COMMON_SIM_LINE_WORLD_H_

// A planar world made of straight segments, and the laser's view of it.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "common/geometry/pose2d.h"
#include "common/map/line_map.h"
#include "common/sim/scenario.pb.h"
#include "common/status/status.h"

namespace mrslam::sim {

// What a segment belongs to (scenario.proto ObstacleKind).
enum class SegmentKind { kWall, kDoor, kShelf, kPillar, kClutter, kGlass };

// Static structure (walls, shelves, pillars, glass) goes into the known map; doors and
// clutter do not.
bool IsStructure(SegmentKind kind);

struct WorldSegment {
  Eigen::Vector2d a = Eigen::Vector2d::Zero();  // end points, world frame, m
  Eigen::Vector2d b = Eigen::Vector2d::Zero();
  SegmentKind kind = SegmentKind::kWall;
};

// Where a ray hit: the distance along it and what it hit.
struct RayHit {
  double range = 0.0;
  size_t segment = 0;  // index into LineWorld::segments()
};

// An immutable set of segments. Thread-compatible; const methods are safe to call
// concurrently.
class LineWorld {
 public:
  LineWorld() = default;
  // `glass_max_incidence` (rad): a ray meets a kGlass segment within this angle of its
  // normal and is stopped there; further off it passes through.
  explicit LineWorld(std::vector<WorldSegment> segments, double glass_max_incidence = 0.35);

  // Builds the world of a scenario: every polyline piece and the four sides of every box.
  // Fails on a polyline with an odd number of coordinates or fewer than two points, or a
  // degenerate (zero-length) segment, naming it.
  static Status FromProto(const WorldProto& proto, LineWorld* world);

  const std::vector<WorldSegment>& segments() const { return segments_; }
  // Axis-aligned bounds of all segments (min x, min y, max x, max y).
  Eigen::Vector4d Bounds() const;

  // First segment hit by the ray from `origin` along the unit vector `direction`, at a
  // range in (0, max_range]; nullopt when nothing is hit. A ray grazing a segment end point
  // counts as a hit; a ray along a segment does not, nor one that meets glass too obliquely.
  std::optional<RayHit> CastRay(const Eigen::Vector2d& origin, const Eigen::Vector2d& direction,
                                double max_range) const;
  // A laser's fan of `beams` rays from `world_from_laser`, at bearings angle_min + i *
  // angle_increment in the laser frame: the range of each (CastRay), +infinity where
  // nothing is hit.
  std::vector<double> CastFan(const Pose2D& world_from_laser, double angle_min,
                              double angle_increment, int beams, double max_range) const;

  // The known map of the structure (walls, shelves, pillars): one landmark per segment,
  // with the segment's end points and a fixed covariance (sigma_rho^2, sigma_theta^2).
  // Doors and clutter are left out: a map of a real floor would not have them either.
  LineMap KnownMap(double sigma_rho, double sigma_theta) const;

 private:
  std::vector<WorldSegment> segments_;
  double glass_min_cos_incidence_ = 0.94;  // cos(glass_max_incidence)
};

// The infinite line through a segment, canonical (PAPER.md conventions).
Line2D LineThrough(const Eigen::Vector2d& a, const Eigen::Vector2d& b);

}  // namespace mrslam::sim

#endif  // MRSLAM_COMMON_SIM_LINE_WORLD_H_
