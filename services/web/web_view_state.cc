#include "services/web/web_view_state.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

namespace mrslam {
namespace {

using nlohmann::json;

// Millimetres are all a screen can show; fewer digits keep each update small.
double Mm(double v) { return std::round(v * 1000.0) / 1000.0; }

json Point(const Eigen::Vector2d& p) { return json::array({Mm(p.x()), Mm(p.y())}); }

json Segment(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return json::array({Mm(a.x()), Mm(a.y()), Mm(b.x()), Mm(b.y())});
}

// How a health entry is drawn: lost (not heard within the deadline) and error are red,
// degraded and starting amber, stopping grey.
std::string Level(const HealthReport& report, bool lost) {
  if (lost) return "lost";
  switch (report.state) {
    case ServiceState::kOk: return "ok";
    case ServiceState::kStarting:
    case ServiceState::kDegraded: return "warn";
    case ServiceState::kError: return "error";
    case ServiceState::kStopping: return "stopped";
  }
  return "error";
}

const char* EstimatorStatusName(EstimatorStatus status) {
  switch (status) {
    case EstimatorStatus::kOk: return "ok";
    case EstimatorStatus::kExtrapolating: return "extrapolating";
    case EstimatorStatus::kDegraded: return "degraded";
    case EstimatorStatus::kInitializing: return "initializing";
  }
  return "unknown";
}

}  // namespace

Ellipse PositionEllipse95(const Eigen::Matrix2d& covariance) {
  // chi-square with 2 degrees of freedom at 0.95.
  constexpr double kChi2 = 5.991;
  const Eigen::Matrix2d symmetric = 0.5 * (covariance + covariance.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(symmetric);
  if (solver.info() != Eigen::Success || !symmetric.allFinite()) return {};
  const Eigen::Vector2d values = solver.eigenvalues().cwiseMax(0.0);  // ascending
  const Eigen::Vector2d major_axis = solver.eigenvectors().col(1);
  return {std::sqrt(kChi2 * values(1)), std::sqrt(kChi2 * values(0)),
          std::atan2(major_axis.y(), major_axis.x())};
}

void WebViewState::OnMap(const std::string& robot, const LineMap& map) {
  Robot& r = robots_[robot];
  if (r.map && map.version < r.map->version) return;
  r.map = map;
}

void WebViewState::OnPose(const std::string& robot, const PoseEstimate& pose) {
  Robot& r = robots_[robot];
  if (r.pose && pose.stamp < r.pose->stamp) return;
  r.pose = pose;
  const Eigen::Vector2d p = pose.map_from_robot.translation();
  if (!p.allFinite()) return;
  if (!r.trajectory.empty() && (p - r.trajectory.back()).norm() < limits_.trajectory_step_m) {
    return;
  }
  r.trajectory.push_back(p);
  if (r.trajectory.size() > limits_.max_trajectory_points) {
    // Halve the resolution of the whole path, keeping the newest point: the view shows
    // where the robot has been, not every step of it.
    std::vector<Eigen::Vector2d> thinned;
    thinned.reserve(r.trajectory.size() / 2 + 1);
    for (size_t i = 0; i + 1 < r.trajectory.size(); i += 2) thinned.push_back(r.trajectory[i]);
    thinned.push_back(r.trajectory.back());
    r.trajectory = std::move(thinned);
  }
}

void WebViewState::OnScan(const std::string& robot, const LaserScan& scan) {
  Robot& r = robots_[robot];
  if (scan.stamp < r.scan_stamp) return;
  r.scan_stamp = scan.stamp;
  r.scan_points.clear();
  const size_t step = std::max<size_t>(
      1, (scan.ranges.size() + limits_.max_scan_points - 1) / limits_.max_scan_points);
  for (size_t i = 0; i < scan.ranges.size(); i += step) {
    const double range = scan.ranges[i];
    if (!std::isfinite(range) || range < scan.range_min || range >= scan.range_max) continue;
    const double bearing = scan.angle_min + static_cast<double>(i) * scan.angle_increment;
    r.scan_points.push_back(scan.robot_from_laser *
                            Eigen::Vector2d(range * std::cos(bearing), range * std::sin(bearing)));
  }
}

void WebViewState::OnLines(const std::string& robot, const LineScan& lines) {
  Robot& r = robots_[robot];
  if (lines.stamp < r.lines_stamp) return;
  r.lines_stamp = lines.stamp;
  r.scan_lines.clear();
  for (const LineFeature& line : lines.lines) {
    r.scan_lines.emplace_back(lines.robot_from_laser * line.first_point,
                              lines.robot_from_laser * line.last_point);
  }
}

void WebViewState::OnHealth(const std::string& robot, const HealthReport& report, Time heard_at) {
  services_[{robot, report.service}] = {report, heard_at};
}

size_t WebViewState::trajectory_size(const std::string& robot) const {
  const auto it = robots_.find(robot);
  return it == robots_.end() ? 0 : it->second.trajectory.size();
}

std::string WebViewState::ToJson(Time now) const {
  json robots = json::object();
  for (const auto& [id, r] : robots_) {
    json robot = json::object();
    if (r.map) {
      json lines = json::array();
      for (const MapLandmark& l : r.map->landmarks) lines.push_back(Segment(l.first_point, l.last_point));
      robot["map"] = {{"version", r.map->version}, {"lines", std::move(lines)}};
    }
    if (r.pose) {
      const Pose2D& p = r.pose->map_from_robot;
      const Ellipse e = PositionEllipse95(r.pose->covariance.topLeftCorner<2, 2>());
      robot["pose"] = {{"x", Mm(p.x)},
                       {"y", Mm(p.y)},
                       {"theta", std::round(p.theta * 1e4) / 1e4},
                       {"stamp", r.pose->stamp.seconds()},
                       {"seq", r.pose->seq},
                       {"status", EstimatorStatusName(r.pose->status)},
                       {"n_eff", std::round(r.pose->n_eff * 10.0) / 10.0},
                       {"landmarks", r.pose->n_landmarks},
                       {"ellipse", {{"major", Mm(e.major)}, {"minor", Mm(e.minor)},
                                    {"angle", std::round(e.angle * 1e4) / 1e4}}}};
      // Scan and lines in the map frame, at the newest pose.
      json points = json::array();
      for (const Eigen::Vector2d& q : r.scan_points) points.push_back(Point(p * q));
      json lines = json::array();
      for (const auto& [a, b] : r.scan_lines) lines.push_back(Segment(p * a, p * b));
      robot["scan"] = {{"points", std::move(points)}, {"lines", std::move(lines)}};
    }
    json trajectory = json::array();
    for (const Eigen::Vector2d& q : r.trajectory) trajectory.push_back(Point(q));
    robot["trajectory"] = std::move(trajectory);
    robots[id] = std::move(robot);
  }
  json services = json::array();
  for (const auto& [key, s] : services_) {
    const double age = SecondsBetween(s.heard_at, now);
    const bool lost = age > limits_.health_deadline.seconds();
    uint64_t deadline_misses = 0, late = 0, dropped = 0;
    json writers_lost = json::array();
    for (const InputHealth& in : s.report.inputs) {
      deadline_misses += in.deadline_misses;
      late += in.late_samples;
      dropped += in.dropped_samples;
      if (!in.writer_alive && in.received > 0) writers_lost.push_back(in.topic);
    }
    services.push_back({{"robot", key.first},
                        {"service", key.second},
                        {"state", ServiceStateName(s.report.state)},
                        {"level", Level(s.report, lost)},
                        {"message", s.report.message},
                        {"age_s", std::round(age * 10.0) / 10.0},
                        {"deadline_misses", deadline_misses},
                        {"late", late},
                        {"dropped", dropped},
                        {"writers_lost", std::move(writers_lost)},
                        {"latency_p99_ms", std::round(s.report.latency_p99_ms * 100.0) / 100.0}});
  }
  return json{{"now", now.seconds()}, {"robots", std::move(robots)}, {"services", std::move(services)}}
      .dump();
}

}  // namespace mrslam
