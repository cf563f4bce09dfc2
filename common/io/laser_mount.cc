#include "common/io/laser_mount.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>

namespace mrslam {
namespace {

double Percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  const size_t k = std::min(values.size() - 1, static_cast<size_t>(p * values.size()));
  std::nth_element(values.begin(), values.begin() + k, values.end());
  return values[k];
}

Pose2D MedianMount(const std::vector<Pose2D>& mounts) {
  std::vector<double> x, y, angle;
  for (const Pose2D& m : mounts) {
    x.push_back(m.x);
    y.push_back(m.y);
    angle.push_back(AngleDifference(m.theta, mounts.front().theta));
  }
  return Pose2D(Percentile(x, 0.5), Percentile(y, 0.5),
                mounts.front().theta + Percentile(angle, 0.5));
}

// One window's motions: the robot's by its odometry (a) and the laser's as written (b).
struct WindowMotion {
  Pose2D a;
  Pose2D b;
};

// The mount M with M b = a M over `windows`, in closed form: the translations give
// R(phi) t_b - (R_a - I) m = t_a, linear in (cos phi, sin phi, m) and solved as such,
// with the length of (cos phi, sin phi) left free: a scale error of the odometry's
// translations scales the solution, and is divided out. Nothing when the turns do not
// pin m down.
std::optional<Pose2D> FitMount(const std::vector<WindowMotion>& windows) {
  // m is seen only through turns: sum (R_a - I)^T (R_a - I) = sum 2 (1 - cos turn) I.
  // Ask for as much as twenty turns of 0.1 rad give.
  const double enough = 20.0 * 2.0 * (1.0 - std::cos(0.1));
  double turns = 0.0;
  for (const WindowMotion& w : windows) turns += 2.0 * (1.0 - std::cos(w.a.theta));
  if (turns < enough) return std::nullopt;
  Eigen::Matrix4d joint_normal = Eigen::Matrix4d::Zero();
  Eigen::Vector4d joint_rhs = Eigen::Vector4d::Zero();
  for (const WindowMotion& w : windows) {
    const double c = std::cos(w.a.theta), s = std::sin(w.a.theta);
    Eigen::Matrix<double, 2, 4> rows;
    rows << w.b.x, -w.b.y, -(c - 1.0), s, w.b.y, w.b.x, -s, -(c - 1.0);
    joint_normal += rows.transpose() * rows;
    joint_rhs += rows.transpose() * Eigen::Vector2d(w.a.x, w.a.y);
  }
  const Eigen::Vector4d joint = joint_normal.ldlt().solve(joint_rhs);
  if (!joint.allFinite() || std::hypot(joint(0), joint(1)) < 1e-6) return std::nullopt;
  // A scale error s of the odometry's translations scales the whole solution by s.
  const double scale = std::hypot(joint(0), joint(1));
  return Pose2D(joint(2) / scale, joint(3) / scale, std::atan2(joint(1), joint(0)));
}

double Residual(const WindowMotion& w, const Pose2D& mount) {
  // M b against a M: the two ways round from the laser at the window's start.
  const Pose2D left = mount * w.b;
  const Pose2D right = w.a * mount;
  return std::hypot(left.x - right.x, left.y - right.y);
}

}  // namespace

LaserMountCheck CheckLaserMount(const std::vector<Pose2D>& robot_from_laser,
                                const std::vector<Pose2D>& odom_from_robot,
                                const LaserMountOptions& options) {
  LaserMountCheck check;
  if (robot_from_laser.empty() || robot_from_laser.size() != odom_from_robot.size()) return check;
  check.median = MedianMount(robot_from_laser);
  std::vector<double> distance, angle;
  for (const Pose2D& m : robot_from_laser) {
    distance.push_back(std::hypot(m.x - check.median.x, m.y - check.median.y));
    angle.push_back(std::abs(AngleDifference(m.theta, check.median.theta)));
  }
  check.spread_m = Percentile(distance, 0.95);
  check.spread_rad = Percentile(angle, 0.95);
  if (check.spread_m <= options.steady_m && check.spread_rad <= options.steady_rad) return check;

  // A mount sampled apart from the robot's pose jitters from line to line about the true
  // one; one written in a drifting frame moves smoothly (but for the frame's jumps), and
  // its median is no mount. Compared over a line's step and the whole spread, with
  // headings at 1 m.
  std::vector<double> steps, deviations;
  for (size_t n = 0; n < robot_from_laser.size(); ++n) {
    deviations.push_back(distance[n] + angle[n]);
    if (n == 0) continue;
    const Pose2D& a = robot_from_laser[n - 1];
    const Pose2D& b = robot_from_laser[n];
    steps.push_back(std::hypot(b.x - a.x, b.y - a.y) + std::abs(AngleDifference(b.theta, a.theta)));
  }
  const bool jitters = Percentile(steps, 0.5) > 0.1 * Percentile(deviations, 0.95);
  std::optional<Pose2D> fit;
  size_t windows_used = 0;
  if (!jitters) {
    std::vector<WindowMotion> windows;
    const size_t k = static_cast<size_t>(std::max(1, options.window_scans));
    for (size_t j = k; j < robot_from_laser.size(); ++j) {
      const size_t i = j - k;
      const Pose2D laser_i = odom_from_robot[i] * robot_from_laser[i];
      const Pose2D laser_j = odom_from_robot[j] * robot_from_laser[j];
      windows.push_back(
          {RelativePose(odom_from_robot[i], odom_from_robot[j]), RelativePose(laser_i, laser_j)});
    }
    fit = FitMount(windows);
    if (fit) {
      // Again without the windows it explains worst: where the laser poses' frame jumped
      // (a loop closed in the estimate that wrote them).
      std::vector<double> residuals;
      for (const WindowMotion& w : windows) residuals.push_back(Residual(w, *fit));
      const double limit = std::max(0.01, 3.0 * Percentile(residuals, 0.5));
      std::vector<WindowMotion> kept;
      for (size_t n = 0; n < windows.size(); ++n) {
        if (residuals[n] <= limit) kept.push_back(windows[n]);
      }
      windows_used = kept.size();
      fit = FitMount(kept);
    }
  }
  const char* why_not_motion = jitters ? "the lines' mounts jitter about it"
                               : fit   ? "the motion tells a mount too far from the robot"
                                       : "the motion has too few turns to tell";
  std::ostringstream how;
  how.precision(3);
  if (fit && std::hypot(fit->x, fit->y) <= options.max_mount_m) {
    check.fixed = fit;
    how << "from the two poses' motion over " << windows_used << " windows of "
        << std::max(1, options.window_scans) << " scans (the mounts drift smoothly)";
  } else if (std::hypot(check.median.x, check.median.y) <= options.max_mount_m) {
    check.fixed = check.median;
    how << "the median (" << why_not_motion << ")";
  } else {
    check.fixed = Pose2D();
    how << "the robot's centre (" << why_not_motion << "; the median is "
        << std::hypot(check.median.x, check.median.y) << " m away)";
  }
  check.how = how.str();
  return check;
}

}  // namespace mrslam
