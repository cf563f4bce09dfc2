#include "common/estimator/slam_estimator.h"

#include "common/config/options_loader.h"
#include "common/geometry/angle.h"

namespace mrslam {

std::unique_ptr<SlamEstimator> SlamEstimator::Create(const EstimatorOptions& options,
                                                     const LineMap* known_map, Status* status) {
  *status = CheckOptions(options);
  if (!status->ok()) return nullptr;
  std::unique_ptr<SlamEstimator> e(new SlamEstimator(options));
  e->filter_ = slam::FastSlam::Create(options.fastslam(), known_map, status);
  if (!e->filter_) return nullptr;
  e->scheduler_ = MultirateScheduler::Create(options.scheduler(), e.get(), status);
  if (!e->scheduler_) return nullptr;
  auto odometry = e->scheduler_->AddInputStream("odometry", 2, status);
  if (!odometry) return nullptr;
  auto gyro = e->scheduler_->AddInputStream("gyro", 1, status);
  if (!gyro) return nullptr;
  auto lines = e->scheduler_->AddMeasurementStream("lines", status);
  if (!lines) return nullptr;
  e->odometry_stream_ = *odometry;
  e->gyro_stream_ = *gyro;
  e->lines_stream_ = *lines;
  *status = Status::Ok();
  return e;
}

SlamEstimator::SlamEstimator(const EstimatorOptions& options)
    : options_(options),
      odometry_velocity_(options.odometry_velocity(), options.fastslam().motion().wheelbase_m()),
      extractor_(options.extraction()) {}

Status SlamEstimator::AddOdometry(const OdometrySample& odometry) {
  if (!first_odometry_pose_ && odometry.odom_from_robot) {
    first_odometry_pose_ = odometry.odom_from_robot;
  }
  Status why;
  const std::optional<VelocitySample> v = odometry_velocity_.Add(odometry, &why);
  if (!v) {
    // The first pose-only sample is not a refusal: it is the start of the differences.
    if (!why.ok()) ++refused_odometry_;
    return why;
  }
  return scheduler_->AddInput(odometry_stream_, v->stamp, odometry.seq, v->v_w);
}

Status SlamEstimator::AddGyro(const YawRateSample& gyro) {
  Eigen::VectorXd rate(1);
  rate << gyro.yaw_rate;
  return scheduler_->AddInput(gyro_stream_, gyro.stamp, gyro.seq, rate);
}

Status SlamEstimator::AddLines(LineScan lines, const LaserScan* scan) {
  // Queued first: the measurement may be fused (ON_ARRIVAL) inside AddMeasurement.
  if (scan) scans_awaiting_fusion_.push_back(*scan);
  Status status = scheduler_->AddMeasurement(lines_stream_, std::move(lines));
  if (!status.ok() && scan) scans_awaiting_fusion_.pop_back();
  return status;
}

Status SlamEstimator::AddScan(const LaserScan& scan) {
  extractor_.Extract(scan, &extracted_);
  return AddLines(extracted_, &scan);
}

void SlamEstimator::AdvanceTo(Time now) { scheduler_->AdvanceTo(now); }
void SlamEstimator::Flush() { scheduler_->Flush(); }

void SlamEstimator::EnsureInitialized(Time stamp) {
  if (filter_->initialized()) return;
  if (options_.initial_pose_from_odometry() && first_odometry_pose_) {
    filter_->Initialize(stamp, *first_odometry_pose_);
    return;
  }
  filter_->Initialize(stamp, Pose2D(options_.initial_x_m(), options_.initial_y_m(),
                                    DegToRad(options_.initial_theta_deg())));
}

void SlamEstimator::Predict(Time from, Time to, const std::vector<HeldInput>& inputs) {
  EnsureInitialized(from);
  const HeldInput& odometry = inputs[0];
  const HeldInput& gyro = inputs[1];
  Eigen::Vector2d v_w = Eigen::Vector2d::Zero();
  bool yaw_from_gyro = false;
  // Past the hold's horizon (or before any odometry) the wheelchair is not predicted to
  // keep moving: the pose is held and the status says so.
  if (odometry.status == HoldStatus::kFresh || odometry.status == HoldStatus::kExtrapolated) {
    v_w = odometry.value.head<2>();
    // Between two samples on time every hold extrapolates a little: that is the normal
    // state. "Extrapolating" means the odometry is late, older than odometry_late_s.
    const Hold& hold = scheduler_->hold(odometry_stream_);
    const bool late =
        !hold.empty() && to - hold.newest_stamp() > Duration::Seconds(options_.odometry_late_s());
    status_ = late ? EstimatorStatus::kExtrapolating : EstimatorStatus::kOk;
    if (options_.use_gyro() &&
        (gyro.status == HoldStatus::kFresh || gyro.status == HoldStatus::kExtrapolated)) {
      v_w.y() = gyro.value(0);
      yaw_from_gyro = true;
    }
  } else {
    status_ = odometry.status == HoldStatus::kEmpty ? EstimatorStatus::kInitializing
                                                     : EstimatorStatus::kDegraded;
  }
  filter_->Predict(to, v_w, yaw_from_gyro);
  Emit(PoseKind::kPredicted);
}

void SlamEstimator::Update(int /*stream*/, const LineScan& scan) {
  EnsureInitialized(scan.stamp);
  // The raw scan of these lines, if AddLines was given it (scans are fused in order).
  const LaserScan* raw = FindScanOfLines(&scans_awaiting_fusion_, scan);
  const slam::UpdateResult result = filter_->Update(scan, raw);
  if (raw) scans_awaiting_fusion_.pop_front();
  if (on_update_) on_update_(scan, result);
  Emit(PoseKind::kUpdated);
}

void SlamEstimator::Emit(PoseKind kind) {
  if (!on_pose_) return;
  PoseEstimate pose = filter_->Estimate();
  pose.seq = pose_seq_++;
  pose.kind = kind;
  pose.status = status_;
  on_pose_(pose);
}

bool IsScanOfLines(const LaserScan& scan, const LineScan& lines) {
  return scan.stamp == lines.stamp && scan.seq == lines.scan_seq;
}

const LaserScan* FindScanOfLines(std::deque<LaserScan>* scans, const LineScan& lines) {
  while (!scans->empty() && scans->front().stamp < lines.stamp) scans->pop_front();
  return !scans->empty() && IsScanOfLines(scans->front(), lines) ? &scans->front() : nullptr;
}

}  // namespace mrslam
