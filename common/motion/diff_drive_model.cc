#include "common/motion/diff_drive_model.h"

#include <cmath>

#include "common/check/check.h"
#include "common/config/options_loader.h"
#include "common/motion/arc_motion.h"

namespace mrslam {

DiffDriveModel::DiffDriveModel(const MotionModelOptions& options) : options_(options) {
  const Status valid = CheckOptions(options);
  MRSLAM_CHECK_MSG(valid.ok(), valid.message().c_str());
}

std::optional<DiffDriveModel> DiffDriveModel::Create(const MotionModelOptions& options,
                                                     Status* status) {
  Status valid = CheckOptions(options);
  if (status) *status = valid;
  if (!valid.ok()) return std::nullopt;
  return DiffDriveModel(options);
}

Eigen::Vector2d DiffDriveModel::VelocityFromWheelSpeeds(const Eigen::Vector2d& left_right) const {
  return {0.5 * (left_right.x() + left_right.y()),
          (left_right.y() - left_right.x()) / options_.wheelbase_m()};
}

Pose2D DiffDriveModel::Predict(const Pose2D& world_from_robot, const Eigen::Vector2d& v_w,
                               double dt) const {
  return IntegrateArc(world_from_robot, v_w.x(), v_w.y(), dt);
}

Eigen::Matrix3d DiffDriveModel::StateJacobian(const Pose2D& world_from_robot,
                                              const Eigen::Vector2d& v_w, double dt) const {
  // x' = x + c dx - s dy, y' = y + s dx + c dy, theta' = theta + phi.
  const Pose2D step = ArcIncrement(v_w.x() * dt, v_w.y() * dt);
  const double c = std::cos(world_from_robot.theta), s = std::sin(world_from_robot.theta);
  Eigen::Matrix3d f = Eigen::Matrix3d::Identity();
  f(0, 2) = -s * step.x - c * step.y;
  f(1, 2) = c * step.x - s * step.y;
  return f;
}

Eigen::Matrix3d DiffDriveModel::IncrementJacobian(const Pose2D& world_from_robot,
                                                  const Eigen::Vector2d& v_w, double dt) const {
  const double d = v_w.x() * dt, phi = v_w.y() * dt;
  const double c = std::cos(world_from_robot.theta), s = std::sin(world_from_robot.theta);
  // Start frame: d (dx, dy, dtheta) / d (d, phi, l).
  Eigen::Matrix3d local;
  local << ArcA(phi), d * ArcADerivative(phi), 0.0,  //
      ArcB(phi), d * ArcBDerivative(phi), 1.0,       //
      0.0, 1.0, 0.0;
  Eigen::Matrix3d rotate = Eigen::Matrix3d::Identity();
  rotate.topLeftCorner<2, 2>() << c, -s, s, c;
  return rotate * local;
}

Eigen::Matrix<double, 3, 2> DiffDriveModel::InputJacobian(const Pose2D& world_from_robot,
                                                          const Eigen::Vector2d& v_w,
                                                          double dt) const {
  // (d, phi) = (v, w) dt.
  return IncrementJacobian(world_from_robot, v_w, dt).leftCols<2>() * dt;
}

Eigen::Matrix3d DiffDriveModel::IncrementNoiseCovariance(const Eigen::Vector2d& v_w, double dt,
                                                         bool yaw_from_gyro) const {
  const MotionNoiseOptions& n = options_.noise();
  const double dist = std::abs(v_w.x() * dt), turn = std::abs(v_w.y() * dt), time = std::abs(dt);
  const double phi_scale = yaw_from_gyro ? n.gyro_phi_var_scale() : 1.0;
  Eigen::Matrix3d q = Eigen::Matrix3d::Zero();
  q(0, 0) = n.d_var_per_m() * dist + n.d_var_per_rad() * turn + n.d_var_per_s() * time;
  q(1, 1) = phi_scale * (n.phi_var_per_m() * dist + n.phi_var_per_rad() * turn) +
            n.phi_var_per_s() * time;
  q(2, 2) = n.lateral_var_per_m() * dist;
  return q;
}

Eigen::Matrix3d DiffDriveModel::ProcessNoiseCovariance(const Pose2D& world_from_robot,
                                                       const Eigen::Vector2d& v_w, double dt,
                                                       bool yaw_from_gyro) const {
  const Eigen::Matrix3d j = IncrementJacobian(world_from_robot, v_w, dt);
  return j * IncrementNoiseCovariance(v_w, dt, yaw_from_gyro) * j.transpose();
}

Pose2D DiffDriveModel::SamplePredict(const Pose2D& world_from_robot, const Eigen::Vector2d& v_w,
                                     double dt, std::mt19937_64& rng, bool yaw_from_gyro) const {
  const Eigen::Matrix3d q = IncrementNoiseCovariance(v_w, dt, yaw_from_gyro);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double d = v_w.x() * dt + std::sqrt(q(0, 0)) * normal(rng);
  const double phi = v_w.y() * dt + std::sqrt(q(1, 1)) * normal(rng);
  const double lateral = std::sqrt(q(2, 2)) * normal(rng);
  const Pose2D step = ArcIncrement(d, phi);
  return world_from_robot * Pose2D(step.x, step.y + lateral, step.theta);
}

}  // namespace mrslam
