#include "common/dds/conversions.h"

#include <cmath>
#include <cstring>

#include "common/dds/typed_entities.h"

namespace mrslam::dds {
namespace {

bool Finite(std::initializer_list<double> values) {
  for (double v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

template <size_t N>
std::string FixedString(const char (&field)[N]) {
  return std::string(field, strnlen(field, N));
}

void CovToArray3(const Eigen::Matrix2d& c, double out[3]) {
  out[0] = c(0, 0);
  out[1] = c(0, 1);
  out[2] = c(1, 1);
}

Eigen::Matrix2d CovFromArray3(const double in[3]) {
  Eigen::Matrix2d c;
  c << in[0], in[1], in[1], in[2];
  return c;
}

bool ValidCov3(const double c[3]) { return Finite({c[0], c[1], c[2]}) && c[0] >= 0 && c[2] >= 0; }

}  // namespace

void ToIdl(const ClockTick& in, const std::string& robot_id, mrslam_Clock* out) {
  CopyFixedString(robot_id, out->robot_id);
  out->stamp_ns = in.stamp.ns();
  out->seq = in.seq;
  out->rate = in.rate;
}

Status FromIdl(const mrslam_Clock& in, ClockTick* out) {
  if (!Finite({in.rate}) || in.rate < 0) return Status::Error("clock: rate is not a finite >= 0");
  out->stamp = Time::FromNanoseconds(in.stamp_ns);
  out->seq = in.seq;
  out->rate = in.rate;
  return Status::Ok();
}

void ToIdl(const OdometrySample& in, const std::string& robot_id, mrslam_WheelOdometry* out) {
  std::memset(out, 0, sizeof(*out));
  CopyFixedString(robot_id, out->robot_id);
  out->stamp_ns = in.stamp.ns();
  out->seq = in.seq;
  if (in.wheel_speeds) {
    out->has_wheel_speeds = true;
    out->left_wheel_speed = in.wheel_speeds->x();
    out->right_wheel_speed = in.wheel_speeds->y();
  }
  if (in.velocity) {
    out->has_velocity = true;
    out->v = in.velocity->x();
    out->w = in.velocity->y();
  }
  if (in.odom_from_robot) {
    out->has_pose = true;
    out->x = in.odom_from_robot->x;
    out->y = in.odom_from_robot->y;
    out->theta = in.odom_from_robot->theta;
  }
}

Status FromIdl(const mrslam_WheelOdometry& in, OdometrySample* out) {
  if (!in.has_wheel_speeds && !in.has_velocity && !in.has_pose) {
    return Status::Error("odometry: no field is valid (all has_* flags false)");
  }
  *out = OdometrySample{};
  out->stamp = Time::FromNanoseconds(in.stamp_ns);
  out->seq = in.seq;
  if (in.has_wheel_speeds) {
    if (!Finite({in.left_wheel_speed, in.right_wheel_speed})) {
      return Status::Error("odometry: wheel speed is not finite");
    }
    out->wheel_speeds = Eigen::Vector2d(in.left_wheel_speed, in.right_wheel_speed);
  }
  if (in.has_velocity) {
    if (!Finite({in.v, in.w})) return Status::Error("odometry: v or w is not finite");
    out->velocity = Eigen::Vector2d(in.v, in.w);
  }
  if (in.has_pose) {
    if (!Finite({in.x, in.y, in.theta})) return Status::Error("odometry: pose is not finite");
    out->odom_from_robot = Pose2D(in.x, in.y, in.theta);
  }
  return Status::Ok();
}

void ToIdl(const YawRateSample& in, const std::string& robot_id, mrslam_YawRate* out) {
  CopyFixedString(robot_id, out->robot_id);
  out->stamp_ns = in.stamp.ns();
  out->seq = in.seq;
  out->rate = in.yaw_rate;
}

Status FromIdl(const mrslam_YawRate& in, YawRateSample* out) {
  if (!Finite({in.rate})) return Status::Error("gyro: rate is not finite");
  out->stamp = Time::FromNanoseconds(in.stamp_ns);
  out->seq = in.seq;
  out->yaw_rate = in.rate;
  return Status::Ok();
}

void ToIdl(const LaserScan& in, const std::string& robot_id, mrslam_LaserScan* out) {
  CopyFixedString(robot_id, out->robot_id);
  out->stamp_ns = in.stamp.ns();
  out->seq = in.seq;
  out->angle_min = in.angle_min;
  out->angle_increment = in.angle_increment;
  out->range_min = in.range_min;
  out->range_max = in.range_max;
  out->laser_x = in.robot_from_laser.x;
  out->laser_y = in.robot_from_laser.y;
  out->laser_theta = in.robot_from_laser.theta;
  out->ranges._buffer = const_cast<float*>(in.ranges.data());
  out->ranges._length = out->ranges._maximum = static_cast<uint32_t>(in.ranges.size());
  out->ranges._release = false;
}

Status FromIdl(const mrslam_LaserScan& in, LaserScan* out) {
  if (!Finite({in.angle_min, in.angle_increment, in.range_min, in.range_max, in.laser_x, in.laser_y,
               in.laser_theta})) {
    return Status::Error("scan: geometry is not finite");
  }
  if (in.angle_increment == 0.0) return Status::Error("scan: angle_increment is 0");
  if (in.range_min < 0 || in.range_max <= in.range_min) {
    return Status::Error("scan: range limits are not 0 <= range_min < range_max");
  }
  if (in.ranges._length == 0 || in.ranges._length > kMaxBeams) {
    return Status::Error("scan: " + std::to_string(in.ranges._length) + " beams (1.." +
                         std::to_string(kMaxBeams) + " expected)");
  }
  out->stamp = Time::FromNanoseconds(in.stamp_ns);
  out->seq = in.seq;
  out->angle_min = in.angle_min;
  out->angle_increment = in.angle_increment;
  out->range_min = in.range_min;
  out->range_max = in.range_max;
  out->robot_from_laser = Pose2D(in.laser_x, in.laser_y, in.laser_theta);
  out->ranges.assign(in.ranges._buffer, in.ranges._buffer + in.ranges._length);
  PutBeamsInBearingOrder(out);
  return Status::Ok();
}

void ToIdl(const LineScan& in, const std::string& robot_id,
           std::vector<mrslam_LineSegment>* storage, mrslam_LineScan* out) {
  CopyFixedString(robot_id, out->robot_id);
  out->stamp_ns = in.stamp.ns();
  out->seq = in.seq;
  out->scan_seq = in.scan_seq;
  out->laser_x = in.robot_from_laser.x;
  out->laser_y = in.robot_from_laser.y;
  out->laser_theta = in.robot_from_laser.theta;
  storage->resize(in.lines.size());
  for (size_t i = 0; i < in.lines.size(); ++i) {
    const LineFeature& l = in.lines[i];
    mrslam_LineSegment& s = (*storage)[i];
    s.rho = l.rho;
    s.theta = l.theta;
    CovToArray3(l.covariance, s.cov);
    s.x1 = l.first_point.x();
    s.y1 = l.first_point.y();
    s.x2 = l.last_point.x();
    s.y2 = l.last_point.y();
    s.n_points = l.n_points;
  }
  out->lines._buffer = storage->data();
  out->lines._length = out->lines._maximum = static_cast<uint32_t>(storage->size());
  out->lines._release = false;
}

Status FromIdl(const mrslam_LineScan& in, LineScan* out) {
  if (in.lines._length > kMaxLinesPerScan) {
    return Status::Error("lines: " + std::to_string(in.lines._length) + " lines (at most " +
                         std::to_string(kMaxLinesPerScan) + ")");
  }
  if (!Finite({in.laser_x, in.laser_y, in.laser_theta})) {
    return Status::Error("lines: laser mounting is not finite");
  }
  out->stamp = Time::FromNanoseconds(in.stamp_ns);
  out->seq = in.seq;
  out->scan_seq = in.scan_seq;
  out->robot_from_laser = Pose2D(in.laser_x, in.laser_y, in.laser_theta);
  out->lines.resize(in.lines._length);
  for (uint32_t i = 0; i < in.lines._length; ++i) {
    const mrslam_LineSegment& s = in.lines._buffer[i];
    if (!Finite({s.rho, s.theta, s.x1, s.y1, s.x2, s.y2}) || !ValidCov3(s.cov)) {
      return Status::Error("lines: line " + std::to_string(i) + " has a non-finite value");
    }
    LineFeature& l = out->lines[i];
    l.rho = s.rho;
    l.theta = s.theta;
    l.covariance = CovFromArray3(s.cov);
    l.first_point = {s.x1, s.y1};
    l.last_point = {s.x2, s.y2};
    l.n_points = s.n_points;
  }
  return Status::Ok();
}

void ToIdl(const PoseEstimate& in, const std::string& robot_id, mrslam_PoseEstimate* out) {
  CopyFixedString(robot_id, out->robot_id);
  out->stamp_ns = in.stamp.ns();
  out->seq = in.seq;
  out->x = in.map_from_robot.x;
  out->y = in.map_from_robot.y;
  out->theta = in.map_from_robot.theta;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out->cov[3 * r + c] = in.covariance(r, c);
  }
  out->n_eff = in.n_eff;
  out->n_particles = in.n_particles;
  out->n_landmarks = in.n_landmarks;
  out->kind = in.kind == PoseKind::kUpdated ? mrslam_POSE_UPDATED : mrslam_POSE_PREDICTED;
  switch (in.status) {
    case EstimatorStatus::kOk:
      out->status = mrslam_ESTIMATOR_OK;
      break;
    case EstimatorStatus::kExtrapolating:
      out->status = mrslam_ESTIMATOR_EXTRAPOLATING;
      break;
    case EstimatorStatus::kDegraded:
      out->status = mrslam_ESTIMATOR_DEGRADED;
      break;
    case EstimatorStatus::kInitializing:
      out->status = mrslam_ESTIMATOR_INITIALIZING;
      break;
  }
}

Status FromIdl(const mrslam_PoseEstimate& in, PoseEstimate* out) {
  if (!Finite({in.x, in.y, in.theta, in.n_eff})) return Status::Error("pose: not finite");
  out->stamp = Time::FromNanoseconds(in.stamp_ns);
  out->seq = in.seq;
  out->map_from_robot = Pose2D(in.x, in.y, in.theta);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      if (!std::isfinite(in.cov[3 * r + c])) return Status::Error("pose: covariance not finite");
      out->covariance(r, c) = in.cov[3 * r + c];
    }
  }
  out->n_eff = in.n_eff;
  out->n_particles = in.n_particles;
  out->n_landmarks = in.n_landmarks;
  out->kind = in.kind == mrslam_POSE_UPDATED ? PoseKind::kUpdated : PoseKind::kPredicted;
  switch (in.status) {
    case mrslam_ESTIMATOR_OK:
      out->status = EstimatorStatus::kOk;
      break;
    case mrslam_ESTIMATOR_EXTRAPOLATING:
      out->status = EstimatorStatus::kExtrapolating;
      break;
    case mrslam_ESTIMATOR_DEGRADED:
      out->status = EstimatorStatus::kDegraded;
      break;
    case mrslam_ESTIMATOR_INITIALIZING:
      out->status = EstimatorStatus::kInitializing;
      break;
    default:
      return Status::Error("pose: unknown status " + std::to_string(in.status));
  }
  return Status::Ok();
}

void ToIdl(const LineMap& in, const std::string& robot_id, std::vector<mrslam_Landmark>* storage,
           mrslam_LineMap* out) {
  CopyFixedString(robot_id, out->robot_id);
  out->stamp_ns = in.stamp.ns();
  out->seq = in.version;
  out->version = in.version;
  CopyFixedString(in.frame_id, out->frame_id);
  storage->resize(in.landmarks.size());
  for (size_t i = 0; i < in.landmarks.size(); ++i) {
    const MapLandmark& m = in.landmarks[i];
    mrslam_Landmark& l = (*storage)[i];
    l.id = m.id;
    l.rho = m.line.rho;
    l.theta = m.line.theta;
    CovToArray3(m.covariance, l.cov);
    l.x1 = m.first_point.x();
    l.y1 = m.first_point.y();
    l.x2 = m.last_point.x();
    l.y2 = m.last_point.y();
    l.hits = m.hits;
    l.misses = m.misses;
    l.existence = m.existence;
  }
  out->landmarks._buffer = storage->data();
  out->landmarks._length = out->landmarks._maximum = static_cast<uint32_t>(storage->size());
  out->landmarks._release = false;
}

Status FromIdl(const mrslam_LineMap& in, LineMap* out) {
  if (in.landmarks._length > kMaxLandmarks) return Status::Error("map: too many landmarks");
  out->stamp = Time::FromNanoseconds(in.stamp_ns);
  out->version = in.version;
  out->frame_id = FixedString(in.frame_id);
  out->landmarks.resize(in.landmarks._length);
  for (uint32_t i = 0; i < in.landmarks._length; ++i) {
    const mrslam_Landmark& l = in.landmarks._buffer[i];
    if (!Finite({l.rho, l.theta, l.x1, l.y1, l.x2, l.y2, l.existence}) || !ValidCov3(l.cov)) {
      return Status::Error("map: landmark " + std::to_string(l.id) + " has a non-finite value");
    }
    MapLandmark& m = out->landmarks[i];
    m.id = l.id;
    m.line = Line2D{l.rho, l.theta};
    m.covariance = CovFromArray3(l.cov);
    m.first_point = {l.x1, l.y1};
    m.last_point = {l.x2, l.y2};
    m.hits = l.hits;
    m.misses = l.misses;
    m.existence = l.existence;
  }
  return Status::Ok();
}

void ToIdl(const HealthReport& in, const std::string& robot_id, HealthStorage* storage,
           mrslam_Health* out) {
  CopyFixedString(robot_id, out->robot_id);
  CopyFixedString(in.service, out->service);
  out->stamp_ns = in.stamp.ns();
  out->seq = in.seq;
  out->state = static_cast<mrslam_ServiceState>(static_cast<int>(in.state));
  CopyFixedString(in.message, out->message);
  storage->inputs.resize(in.inputs.size());
  for (size_t i = 0; i < in.inputs.size(); ++i) {
    const InputHealth& h = in.inputs[i];
    mrslam_InputHealth& o = storage->inputs[i];
    CopyFixedString(h.topic, o.topic);
    o.last_stamp_ns = h.last_stamp.ns();
    o.received = h.received;
    o.deadline_misses = h.deadline_misses;
    o.late_samples = h.late_samples;
    o.dropped_samples = h.dropped_samples;
    o.writer_alive = h.writer_alive;
  }
  out->inputs._buffer = storage->inputs.data();
  out->inputs._length = out->inputs._maximum = static_cast<uint32_t>(storage->inputs.size());
  out->inputs._release = false;
  out->latency_p50_ms = in.latency_p50_ms;
  out->latency_p99_ms = in.latency_p99_ms;
  out->latency_max_ms = in.latency_max_ms;
  storage->metrics.resize(in.metrics.size());
  for (size_t i = 0; i < in.metrics.size(); ++i) {
    CopyFixedString(in.metrics[i].first, storage->metrics[i].name);
    storage->metrics[i].value = in.metrics[i].second;
  }
  out->metrics._buffer = storage->metrics.data();
  out->metrics._length = out->metrics._maximum = static_cast<uint32_t>(storage->metrics.size());
  out->metrics._release = false;
}

Status FromIdl(const mrslam_Health& in, HealthReport* out) {
  if (in.state < mrslam_SERVICE_STARTING || in.state > mrslam_SERVICE_STOPPING) {
    return Status::Error("health: unknown state " + std::to_string(in.state));
  }
  out->stamp = Time::FromNanoseconds(in.stamp_ns);
  out->seq = in.seq;
  out->service = FixedString(in.service);
  out->state = static_cast<ServiceState>(static_cast<int>(in.state));
  out->message = FixedString(in.message);
  out->inputs.resize(in.inputs._length);
  for (uint32_t i = 0; i < in.inputs._length; ++i) {
    const mrslam_InputHealth& h = in.inputs._buffer[i];
    InputHealth& o = out->inputs[i];
    o.topic = FixedString(h.topic);
    o.last_stamp = Time::FromNanoseconds(h.last_stamp_ns);
    o.received = h.received;
    o.deadline_misses = h.deadline_misses;
    o.late_samples = h.late_samples;
    o.dropped_samples = h.dropped_samples;
    o.writer_alive = h.writer_alive;
  }
  out->latency_p50_ms = in.latency_p50_ms;
  out->latency_p99_ms = in.latency_p99_ms;
  out->latency_max_ms = in.latency_max_ms;
  out->metrics.clear();
  for (uint32_t i = 0; i < in.metrics._length; ++i) {
    out->metrics.emplace_back(FixedString(in.metrics._buffer[i].name), in.metrics._buffer[i].value);
  }
  return Status::Ok();
}

}  // namespace mrslam::dds
