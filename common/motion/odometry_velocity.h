#ifndef MRSLAM_COMMON_MOTION_ODOMETRY_VELOCITY_H_
#define MRSLAM_COMMON_MOTION_ODOMETRY_VELOCITY_H_

// Turns encoder odometry into stamped (v, w) input samples for a hold. A sample gives,
// in this order of preference: wheel speeds (through the wheelbase), a body velocity, or
// an integrated pose (CARMEN ODOM), whose increment from the previous sample is turned
// into the arc that explains it (arc_motion.h: exact when the increment is an arc). When a
// gyro is present, its yaw rate replaces the encoder yaw rate (PAPER.md 5: the wheelchair's
// fibre-optic gyro), also in the shape of the arc.
//
// Samples must be added in stamp order. This class is thread-compatible.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "common/motion/motion_model_options.pb.h"
#include "common/sensor/sensor_data.h"
#include "common/status/status.h"
#include "common/time/time.h"

namespace mrslam {

struct VelocitySample {
  Time stamp;
  Eigen::Vector2d v_w = Eigen::Vector2d::Zero();  // m/s, rad/s
  bool yaw_from_gyro = false;
};

class OdometryVelocity {
 public:
  // Precondition: CheckOptions(options).ok() and wheelbase_m > 0 (checked).
  OdometryVelocity(const OdometryVelocityOptions& options, double wheelbase_m);

  // Keeps the newest gyro sample (an older one than the kept one is ignored).
  void AddGyro(const YawRateSample& gyro);

  // The velocity sample that `odometry` gives. nullopt, with the reason in `why` when
  // given, for the first pose-only sample (nothing to difference yet), a pose increment
  // over more than max_interval_s (a pause; the next sample starts afresh, unless
  // catch_up_s makes the pause's motion up) or larger than
  // motion can be (a jump of the odometry's frame, OdometryVelocityOptions.jump_m; the
  // next sample starts afresh too), a sample not newer than the previous one, or a sample
  // with no usable field.
  std::optional<VelocitySample> Add(const OdometrySample& odometry, Status* why = nullptr);

  void Reset();

  // Pose increments refused as jumps of the odometry's frame, since construction.
  uint64_t jumps() const { return jumps_; }
  // Pose increments across a pause made up in catch_up_s (OdometryVelocityOptions).
  uint64_t catch_ups() const { return catch_ups_; }
  // After an Add that made a pause's step up: the velocities that follow the one it
  // returned, in stamp order (the step is a turn, a line and a turn). Empty otherwise;
  // valid until the next Add.
  const std::vector<VelocitySample>& following() const { return following_; }

 private:
  std::optional<double> GyroRate(Time stamp) const;

  OdometryVelocityOptions options_;
  double wheelbase_m_;
  std::optional<Time> last_stamp_;
  std::optional<Pose2D> last_pose_;
  std::optional<YawRateSample> gyro_;
  std::vector<VelocitySample> following_;
  uint64_t jumps_ = 0;
  uint64_t catch_ups_ = 0;
};

}  // namespace mrslam

#endif  // MRSLAM_COMMON_MOTION_ODOMETRY_VELOCITY_H_
