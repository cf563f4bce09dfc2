#include "common/slam/curve_chords.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>

#include "common/geometry/angle.h"

namespace mrslam::slam {
namespace {

// Angle between two undirected lines of normal angles a and b, in [0, pi/2].
double TurnBetween(double a, double b) { return std::abs(std::remainder(a - b, kPi)); }

bool EndsMeet(const LineFeature& a, const LineFeature& b, double max_gap) {
  for (const Eigen::Vector2d& p : {a.first_point, a.last_point}) {
    for (const Eigen::Vector2d& q : {b.first_point, b.last_point}) {
      if ((p - q).norm() <= max_gap) return true;
    }
  }
  return false;
}

}  // namespace

std::vector<double> ChordTurns(const std::vector<LineFeature>& lines, double max_gap,
                               double min_turn, double max_turn) {
  std::vector<double> turns(lines.size(), 0.0);
  for (size_t i = 0; i < lines.size(); ++i) {
    for (size_t j = i + 1; j < lines.size(); ++j) {
      const double turn = TurnBetween(lines[i].theta, lines[j].theta);
      const bool in_band = turn >= min_turn && turn <= max_turn;  // false for a NaN heading
      if (!in_band || !EndsMeet(lines[i], lines[j], max_gap)) continue;
      turns[i] = std::max(turns[i], turn);
      turns[j] = std::max(turns[j], turn);
    }
  }
  return turns;
}

bool EndsAtEdgeOfView(const LineFeature& line, const LaserScan* scan) {
  if (scan == nullptr || scan->ranges.size() < 2) return false;
  const double step = std::abs(scan->angle_increment);
  if (!(step > 0.0)) return false;  // no bearings, no edges
  const double span = step * static_cast<double>(scan->ranges.size() - 1);
  // A laser that sees all round has no edge: its first and last beams are neighbours.
  if (!(2.0 * kPi - span > 1.5 * step)) return false;
  // Bearings from the low edge of the view, in [0, 2 pi): no wrap wherever the view lies.
  const double low = scan->angle_increment >= 0.0 ? scan->angle_min : scan->angle_min - span;
  const double margin = kViewEdgeBeams * step;
  for (const Eigen::Vector2d& p : {line.first_point, line.last_point}) {
    double from_low = std::fmod(std::atan2(p.y(), p.x()) - low, 2.0 * kPi);
    if (from_low < 0.0) from_low += 2.0 * kPi;
    // A point in the blind sector (behind the laser) counts as at an edge.
    if (from_low < margin || from_low > span - margin) return true;
  }
  return false;
}

}  // namespace mrslam::slam
