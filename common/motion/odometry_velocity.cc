#include "common/motion/odometry_velocity.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/check/check.h"
#include "common/config/options_loader.h"
#include "common/geometry/angle.h"
#include "common/motion/arc_motion.h"

namespace mrslam {
namespace {

std::optional<VelocitySample> Fail(Status* why, const std::string& message) {
  if (why) *why = Status::Error(message);
  return std::nullopt;
}

}  // namespace

OdometryVelocity::OdometryVelocity(const OdometryVelocityOptions& options, double wheelbase_m)
    : options_(options), wheelbase_m_(wheelbase_m) {
  MRSLAM_CHECK(CheckOptions(options).ok());
  MRSLAM_CHECK(options.catch_up_s() < options.max_interval_s());
  MRSLAM_CHECK(wheelbase_m > 0.0);
}

void OdometryVelocity::AddGyro(const YawRateSample& gyro) {
  if (!std::isfinite(gyro.yaw_rate)) return;
  if (!gyro_ || gyro.stamp >= gyro_->stamp) gyro_ = gyro;
}

std::optional<double> OdometryVelocity::GyroRate(Time stamp) const {
  if (!gyro_) return std::nullopt;
  const double age = std::abs(SecondsBetween(gyro_->stamp, stamp));
  if (age > options_.max_gyro_age_s()) return std::nullopt;
  return gyro_->yaw_rate;
}

void OdometryVelocity::Reset() {
  last_stamp_.reset();
  last_pose_.reset();
  gyro_.reset();
}

std::optional<VelocitySample> OdometryVelocity::Add(const OdometrySample& odometry, Status* why) {
  if (why) *why = Status::Ok();
  following_.clear();
  if (last_stamp_ && odometry.stamp <= *last_stamp_) {
    std::ostringstream os;
    os << "odometry sample at " << odometry.stamp << " is not newer than the previous one at "
       << *last_stamp_;
    return Fail(why, os.str());
  }
  const std::optional<Time> previous_stamp = last_stamp_;
  const std::optional<Pose2D> previous_pose = last_pose_;
  last_stamp_ = odometry.stamp;
  last_pose_ = odometry.odom_from_robot;
  const std::optional<double> gyro = GyroRate(odometry.stamp);

  VelocitySample out;
  out.stamp = odometry.stamp;
  out.yaw_from_gyro = gyro.has_value();
  if (odometry.wheel_speeds && odometry.wheel_speeds->allFinite()) {
    const Eigen::Vector2d& lr = *odometry.wheel_speeds;
    out.v_w = {0.5 * (lr.x() + lr.y()), gyro ? *gyro : (lr.y() - lr.x()) / wheelbase_m_};
    return out;
  }
  if (odometry.velocity && odometry.velocity->allFinite()) {
    out.v_w = {odometry.velocity->x(), gyro ? *gyro : odometry.velocity->y()};
    return out;
  }
  if (!odometry.odom_from_robot) return Fail(why, "odometry sample has no usable field");
  if (!previous_pose || !previous_stamp) {
    return Fail(why, "first odometry pose: no increment yet");
  }
  const double dt = SecondsBetween(*previous_stamp, odometry.stamp);
  const bool pause = dt > options_.max_interval_s();
  const bool catch_up = pause && options_.catch_up_s() > 0.0 &&
                        options_.increment_stamp() == OdometryVelocityOptions::START;
  if (pause && !catch_up) {
    std::ostringstream os;
    os << "odometry gap of " << dt << " s (over max_interval_s " << options_.max_interval_s()
       << "): no velocity across it";
    return Fail(why, os.str());
  }
  const Pose2D step = RelativePose(*previous_pose, *odometry.odom_from_robot);
  if (options_.jump_m() > 0.0) {
    const double distance = std::hypot(step.x, step.y);
    const double turn = std::abs(step.theta);
    const double max_distance = options_.jump_m() + options_.jump_speed_mps() * dt;
    const double max_turn =
        DegToRad(options_.jump_deg() + options_.jump_yaw_rate_deg_s() * dt);
    if (!(distance <= max_distance) || !(turn <= max_turn)) {
      ++jumps_;
      std::ostringstream os;
      os << "odometry jump of " << distance << " m and " << RadToDeg(step.theta) << " deg in "
         << dt << " s (over " << max_distance << " m or " << RadToDeg(max_turn)
         << " deg): taken for a reset of its frame, not motion; the next increment starts "
            "from the new pose";
      return Fail(why, os.str());
    }
  }
  if (catch_up) {
    // The step made up from the pose before the pause, whose velocity's hold the caller
    // does not extrapolate past that pose's stamp (SlamEstimator). The encoders' turn, not
    // a gyro's: a rate says nothing of a whole pause.
    out.stamp = odometry.stamp - Duration::Seconds(options_.catch_up_s());
    // Not one arc (a pause's step can turn by any angle and end anywhere): a turn on the
    // spot to face the new position (or to back up to it), a straight line to it, and a
    // turn to the new heading, each over a third of catch_up_s.
    double distance = std::hypot(step.x, step.y);
    double face = distance > 0.0 ? std::atan2(step.y, step.x) : 0.0;
    if (std::abs(face) > kPi / 2) {
      face = WrapAngle(face + kPi);
      distance = -distance;
    }
    const double third = options_.catch_up_s() / 3.0;
    const Eigen::Vector2d parts[3] = {{0.0, face / third},
                                      {distance / third, 0.0},
                                      {0.0, WrapAngle(step.theta - face) / third}};
    for (int k = 0; k < 3; ++k) {
      VelocitySample part;
      part.stamp = out.stamp + Duration::Seconds(k * third);
      part.v_w = parts[k];
      if (k == 0) {
        out = part;
      } else {
        following_.push_back(part);
      }
    }
    ++catch_ups_;
    return out;
  }
  // The rotation of the arc: the gyro's when present, else the encoders'.
  const double phi = gyro ? *gyro * dt : step.theta;
  const double d = ArcLengthFromIncrement(step.x, step.y, phi);
  out.v_w = {d / dt, phi / dt};
  if (options_.increment_stamp() == OdometryVelocityOptions::MIDPOINT) {
    out.stamp = *previous_stamp + (odometry.stamp - *previous_stamp) / 2;
  } else if (options_.increment_stamp() == OdometryVelocityOptions::START) {
    out.stamp = *previous_stamp;
  }
  return out;
}

}  // namespace mrslam
