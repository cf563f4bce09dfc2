#ifndef MRSLAM_COMMON_ESTIMATOR_SLAM_ESTIMATOR_H_
#define MRSLAM_COMMON_ESTIMATOR_SLAM_ESTIMATOR_H_

// The multirate estimator as one pure class, shared by `mrslam slam` (offline) and the
// mrslam-estimator service (live), so that the same samples in the same order give the
// same poses in both.
//
//   odometry ──OdometryVelocity──▶ (v, w) ─┐
//   gyro ─────────────────────────▶ rate ──┼─▶ MultirateScheduler ──▶ FastSlam
//   lines (or scans → LineExtractor) ──────┘     (holds, Ts, order)    (1.0, 2.0, MCL)
//
// Every prediction step (at least every Ts of data time) and every update produces a
// PoseEstimate through the callback: kPredicted or kUpdated, with the status telling
// whether the odometry is fresh, extrapolated by its hold, or past the hold's horizon
// (degraded: the pose is held, no motion is invented).
// No I/O, no clock; thread-compatible.

#include <deque>
#include <functional>
#include <memory>
#include <optional>

#include "common/estimator/estimator_options.pb.h"
#include "common/fusion/multirate_filter.h"
#include "common/fusion/multirate_scheduler.h"
#include "common/lines/line_extractor.h"
#include "common/map/line_map.h"
#include "common/motion/odometry_velocity.h"
#include "common/sensor/pose_estimate.h"
#include "common/slam/fastslam.h"
#include "common/status/status.h"

namespace mrslam {

class SlamEstimator : private MultirateFilter {
 public:
  using PoseCallback = std::function<void(const PoseEstimate&)>;
  using UpdateCallback = std::function<void(const LineScan&, const slam::UpdateResult&)>;

  // `known_map` is required for MCL; for FastSLAM it is the map to start from (a resumed
  // run), or nullptr. nullptr with `status` set when the options are invalid.
  static std::unique_ptr<SlamEstimator> Create(const EstimatorOptions& options,
                                               const LineMap* known_map, Status* status);

  void SetPoseCallback(PoseCallback callback) { on_pose_ = std::move(callback); }
  void SetUpdateCallback(UpdateCallback callback) { on_update_ = std::move(callback); }

  // Samples, in any interleaving within the scheduler's lag window. A refused sample
  // (late, duplicate, not finite, no usable field) returns why and changes nothing.
  Status AddOdometry(const OdometrySample& odometry);
  Status AddGyro(const YawRateSample& gyro);
  // `scan`, when given, is the raw scan the lines come from: kept until they are fused, its
  // beams tell which landmarks were occluded (the miss count, FastSlam::Update). Without
  // it every landmark in range and in front counts as in view.
  Status AddLines(LineScan lines, const LaserScan* scan = nullptr);
  // Extracts the lines of `scan` (EstimatorOptions.extraction) and adds them with it.
  Status AddScan(const LaserScan& scan);
  // Data time has reached `now` (mrslam/clock, or the system clock live).
  void AdvanceTo(Time now);
  // End of the data: fuse everything queued.
  void Flush();

  const slam::FastSlam& filter() const { return *filter_; }
  const MultirateScheduler& scheduler() const { return *scheduler_; }
  EstimatorStatus status() const { return status_; }
  uint64_t refused_odometry() const { return refused_odometry_; }

 private:
  SlamEstimator(const EstimatorOptions& options);

  void Predict(Time from, Time to, const std::vector<HeldInput>& inputs) override;
  void Update(int stream, const LineScan& scan) override;
  void EnsureInitialized(Time stamp);
  void Emit(PoseKind kind);

  EstimatorOptions options_;
  std::unique_ptr<slam::FastSlam> filter_;
  std::optional<MultirateScheduler> scheduler_;
  OdometryVelocity odometry_velocity_;
  LineExtractor extractor_;
  LineScan extracted_;
  int odometry_stream_ = -1;
  int gyro_stream_ = -1;
  int lines_stream_ = -1;
  EstimatorStatus status_ = EstimatorStatus::kInitializing;
  PoseCallback on_pose_;
  UpdateCallback on_update_;
  uint64_t pose_seq_ = 0;
  uint64_t refused_odometry_ = 0;
  std::optional<Pose2D> first_odometry_pose_;
  std::deque<LaserScan> scans_awaiting_fusion_;  // given with their lines, oldest first
};

// Whether `lines` were extracted from `scan` (same stamp, and the scan's seq).
bool IsScanOfLines(const LaserScan& scan, const LineScan& lines);

// Drops from `scans` (oldest first) the scans older than `lines`, and returns the one the
// lines were extracted from if it is next, else nullptr. The pointer is valid until
// `scans` changes.
const LaserScan* FindScanOfLines(std::deque<LaserScan>* scans, const LineScan& lines);

}  // namespace mrslam

#endif  // MRSLAM_COMMON_ESTIMATOR_SLAM_ESTIMATOR_H_
