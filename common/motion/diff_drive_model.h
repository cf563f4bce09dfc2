#ifndef MRSLAM_COMMON_MOTION_DIFF_DRIVE_MODEL_H_
#define MRSLAM_COMMON_MOTION_DIFF_DRIVE_MODEL_H_

// The differential-drive motion model of the wheelchair (PAPER.md 5): input u = (v, w),
// forward speed (m/s) and yaw rate (rad/s), held constant over a step of dt seconds and
// integrated exactly along the arc (arc_motion.h). Process noise on the step's increment
// (d, phi, l), with variances that grow linearly with distance, rotation and time
// (motion_model_options.proto says why). Jacobians for EKF users; sampling for FastSLAM
// from a caller-provided generator (no hidden global RNG, so a run is reproducible from
// its --seed).
//
// This class is immutable after construction and thread-compatible; SamplePredict is
// thread-safe as long as each thread passes its own generator.

#include <Eigen/Core>
#include <optional>
#include <random>

#include "common/geometry/pose2d.h"
#include "common/motion/motion_model_options.pb.h"
#include "common/status/status.h"

namespace mrslam {

class DiffDriveModel {
 public:
  // Precondition: CheckOptions(options).ok() (checked). Use Create to get a Status.
  explicit DiffDriveModel(const MotionModelOptions& options);
  static std::optional<DiffDriveModel> Create(const MotionModelOptions& options, Status* status);

  const MotionModelOptions& options() const { return options_; }

  // (v, w) from the left and right wheel contact-point speeds (m/s):
  // v = (l + r) / 2, w = (r - l) / wheelbase.
  Eigen::Vector2d VelocityFromWheelSpeeds(const Eigen::Vector2d& left_right) const;

  // The pose after dt seconds with input v_w = (v, w), exact on arcs and straight lines.
  // `world_from_robot` may be in any parent frame; the result is in the same one.
  Pose2D Predict(const Pose2D& world_from_robot, const Eigen::Vector2d& v_w, double dt) const;

  // d Predict / d (x, y, theta).
  Eigen::Matrix3d StateJacobian(const Pose2D& world_from_robot, const Eigen::Vector2d& v_w,
                                double dt) const;
  // d Predict / d (v, w).
  Eigen::Matrix<double, 3, 2> InputJacobian(const Pose2D& world_from_robot,
                                            const Eigen::Vector2d& v_w, double dt) const;

  // Covariance of the step's increment noise (d, phi, l): diagonal, m^2, rad^2, m^2.
  // `yaw_from_gyro`: w came from the gyro (MotionNoiseOptions.gyro_phi_var_scale).
  Eigen::Matrix3d IncrementNoiseCovariance(const Eigen::Vector2d& v_w, double dt,
                                           bool yaw_from_gyro = false) const;

  // Covariance (x, y, theta) that the process noise of one step adds to the predicted
  // pose, in the parent frame: J Q J^T with J = d Predict / d (d, phi, l) (an EKF adds
  // F P F^T + this).
  Eigen::Matrix3d ProcessNoiseCovariance(const Pose2D& world_from_robot, const Eigen::Vector2d& v_w,
                                         double dt, bool yaw_from_gyro = false) const;

  // One draw of the predicted pose: (d, phi, l) sampled around (v dt, w dt, 0) with
  // IncrementNoiseCovariance, then integrated exactly.
  Pose2D SamplePredict(const Pose2D& world_from_robot, const Eigen::Vector2d& v_w, double dt,
                       std::mt19937_64& rng, bool yaw_from_gyro = false) const;

 private:
  // d Predict / d (d, phi, l) at the noise-free increment.
  Eigen::Matrix3d IncrementJacobian(const Pose2D& world_from_robot, const Eigen::Vector2d& v_w,
                                    double dt) const;

  MotionModelOptions options_;
};

}  // namespace mrslam

#endif  // MRSLAM_COMMON_MOTION_DIFF_DRIVE_MODEL_H_
