#ifndef MRSLAM_SERVICES_WEB_WEB_VIEW_STATE_H_
#define MRSLAM_SERVICES_WEB_WEB_VIEW_STATE_H_

// What the live view shows, per robot and per service, kept from the samples the web
// service takes and turned into the JSON the page draws. Pure: no DDS, no HTTP, no clock
// of its own (times are passed in), so it is tested on its own.

#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/health/health_report.h"
#include "common/map/line_map.h"
#include "common/sensor/pose_estimate.h"
#include "common/sensor/sensor_data.h"
#include "common/time/time.h"

namespace mrslam {

struct WebViewLimits {
  Duration health_deadline = Duration::Seconds(3);  // unheard this long: lost
  size_t max_trajectory_points = 2000;
  double trajectory_step_m = 0.05;
  size_t max_scan_points = 400;  // beams drawn per scan (every k-th)
};

// The 95 % uncertainty ellipse of a position covariance: semi-axes (m) and the angle of
// the major axis (rad, map frame).
struct Ellipse {
  double major = 0.0;
  double minor = 0.0;
  double angle = 0.0;
};
Ellipse PositionEllipse95(const Eigen::Matrix2d& covariance);

class WebViewState {
 public:
  explicit WebViewState(WebViewLimits limits = {}) : limits_(limits) {}

  void OnMap(const std::string& robot, const LineMap& map);
  void OnPose(const std::string& robot, const PoseEstimate& pose);
  void OnScan(const std::string& robot, const LaserScan& scan);
  void OnLines(const std::string& robot, const LineScan& lines);
  // `heard_at`: wall-clock time the report arrived.
  void OnHealth(const std::string& robot, const HealthReport& report, Time heard_at);

  // The whole view as JSON, at wall-clock time `now` (which decides which services are
  // lost). Scan points and lines are drawn at the robot's newest pose.
  std::string ToJson(Time now) const;

  size_t trajectory_size(const std::string& robot) const;

 private:
  struct Robot {
    std::optional<LineMap> map;
    std::optional<PoseEstimate> pose;
    std::vector<Eigen::Vector2d> trajectory;  // map frame
    std::vector<Eigen::Vector2d> scan_points;  // robot frame
    Time scan_stamp = Time::Min();
    std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> scan_lines;  // robot frame
    Time lines_stamp = Time::Min();
  };
  struct Service {
    HealthReport report;
    Time heard_at;
  };

  WebViewLimits limits_;
  std::map<std::string, Robot> robots_;
  std::map<std::pair<std::string, std::string>, Service> services_;  // (robot, service)
};

}  // namespace mrslam

#endif  // MRSLAM_SERVICES_WEB_WEB_VIEW_STATE_H_
