#ifndef MRSLAM_COMMON_POSE_SCAN_SUBMAP_H_
#define MRSLAM_COMMON_POSE_SCAN_SUBMAP_H_

// A local submap: the beams of several recent scans placed in one frame, as one reference
// for the scan matcher (MatchToReference), so that a scan is matched against what the robot
// saw over the last metres and not only one scan back. Where the walls are curved or
// cluttered, or the previous scan saw little, the older scans still hold the heading: each
// of them adds its structure, and the match to them does not add one matching error per
// scan. Cartographer's local SLAM and Hector mapping match against a local map for the same
// reason. Pure: no I/O.

#include <Eigen/Core>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "common/geometry/pose2d.h"
#include "common/pose/scan_matcher.h"

namespace mrslam {

// Thread-compatible.
class ScanSubmap : public MatchReference {
 public:
  // `cell_m`: the side of the grid cells the nearest-point search looks in; searches of a
  // radius up to it look at 2x2 to 3x3 cells.
  explicit ScanSubmap(double cell_m);

  void Clear();
  // Adds the points of `scan` that have a normal, and its field of view, placed in the
  // submap's frame by `frame_from_robot` (the robot at that scan).
  void Add(const ScanPoints& scan, const Pose2D& frame_from_robot);
  int scans() const { return static_cast<int>(views_.size()); }
  int size() const { return static_cast<int>(points_.size()); }

  bool empty() const override { return points_.empty(); }
  const Eigen::Vector2d& point(int j) const override { return points_[j]; }
  const Eigen::Vector2d& normal(int j) const override { return normals_[j]; }
  // Nearest within `radius` (at most the cell side; the cells beyond are not searched).
  // In view: within the field of view of any of the scans.
  int Nearest(const Eigen::Vector2d& q, double radius, double* distance2,
              bool* in_view) const override;

 private:
  struct View {
    Pose2D laser_from_frame;
    double center = 0.0;
    double half_width = 0.0;
  };
  int64_t CellKey(int64_t cx, int64_t cy) const;

  double cell_m_;
  std::vector<Eigen::Vector2d> points_;
  std::vector<Eigen::Vector2d> normals_;
  std::vector<View> views_;
  std::unordered_map<int64_t, std::vector<int>> cells_;
};

}  // namespace mrslam

#endif  // MRSLAM_COMMON_POSE_SCAN_SUBMAP_H_
