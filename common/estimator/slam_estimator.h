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
// Live and offline differ only in where the lines come from: the line extractor service
// (AddLaserScan and AddLines, joined here by stamp and seq) or this class's own extractor
// (AddScan).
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

  // How each line scan met its raw scan (the join of AddLaserScan and AddLines).
  struct JoinStats {
    uint64_t with_scan = 0;     // fused with the scan they were extracted from
    uint64_t without_scan = 0;  // fused without: no scan came, or it came too late
    uint64_t waited = 0;        // came before their scan and waited for it (data order)
    // Came before the first odometry pose (initial_pose_from_odometry) and waited for it;
    // of those, dropped because too many waited.
    uint64_t waited_for_odometry = 0;
    uint64_t dropped_before_odometry = 0;
  };

  // `known_map` is required for MCL; for FastSLAM it is the map to start from (a resumed
  // run), or nullptr. nullptr with `status` set when the options are invalid.
  static std::unique_ptr<SlamEstimator> Create(const EstimatorOptions& options,
                                               const LineMap* known_map, Status* status);

  void SetPoseCallback(PoseCallback callback) { on_pose_ = std::move(callback); }
  void SetUpdateCallback(UpdateCallback callback) { on_update_ = std::move(callback); }

  // Samples, in any interleaving within the scheduler's lag window. A refused sample
  // (late, duplicate, not finite, no usable field) returns why and changes nothing.
  // The first odometry sample that tells a motion (its speeds, or an increment from the
  // pose before it) settles EstimatorOptions.odometry_input AUTO.
  Status AddOdometry(const OdometrySample& odometry);
  Status AddGyro(const YawRateSample& gyro);
  // A raw laser scan whose lines come by AddLines (live: mrslam/scan, the lines from the
  // line extractor). Kept until its lines are fused: its beams are scan matched, tell which
  // landmarks were occluded (the miss count) and where the view ends (a curve's chord cut
  // there gets more heading noise; FastSlam::Update). A scan not newer than the previous
  // one is refused.
  Status AddLaserScan(LaserScan scan);
  // Lines of a scan. Once raw scans come (AddLaserScan), lines whose scan has not come
  // yet wait for it: this is the one place a scan and its lines are joined, by stamp and
  // seq. They wait in data order, never wall time, until their scan or a newer one comes
  // (scans come in order), or data time is about to make them late (0.9 of the
  // scheduler's lag). Without raw scans every landmark in range and in front counts as in
  // view. The Status is that of the lines' admission now; lines that waited are admitted
  // later (a refusal then is counted in the scheduler's stats).
  Status AddLines(LineScan lines);
  // Offline: the scan, and the lines EstimatorOptions.extraction extracts from it.
  Status AddScan(const LaserScan& scan);
  // Data time has reached `now` (mrslam/clock, or the system clock live).
  void AdvanceTo(Time now);
  // End of the data: fuse everything queued.
  void Flush();

  const slam::FastSlam& filter() const { return *filter_; }
  const MultirateScheduler& scheduler() const { return *scheduler_; }
  EstimatorStatus status() const { return status_; }
  uint64_t refused_odometry() const { return refused_odometry_; }
  // Of those, pose increments taken for a jump of the odometry's frame (a reset), not
  // motion (OdometryVelocityOptions.jump_m).
  uint64_t odometry_jumps() const { return odometry_velocity_.jumps(); }
  // Pose increments across a pause of the odometry, applied (increments_after_pause).
  uint64_t odometry_pauses_bridged() const {
    return odometry_velocity_.catch_ups() - odometry_pauses_tracked_;
  }
  // Pauses of the odometry that the scans carried the pose through (fused under unknown
  // motion, FastSlamOptions.unknown_motion_*): their increment is not applied again.
  uint64_t odometry_pauses_tracked() const { return odometry_pauses_tracked_; }
  // Scans fused while the odometry gave no motion (past what it told), since the start.
  uint64_t unknown_motion_updates() const { return filter_->stats().unknown_motion_updates; }
  // Whether the filter is now past what the odometry told, with the scans to carry it.
  bool motion_unknown() const { return motion_unknown_since_.has_value(); }
  const JoinStats& join_stats() const { return join_stats_; }
  // Whether the odometry is applied as pose increments (odometry_input INCREMENTS, or
  // AUTO with pose-only samples); nullopt while AUTO has seen no odometry sample.
  std::optional<bool> odometry_as_increments() const { return increments_; }

 private:
  SlamEstimator(const EstimatorOptions& options);

  void Predict(Time from, Time to, const std::vector<HeldInput>& inputs) override;
  void Update(int stream, const LineScan& scan) override;
  void EnsureInitialized(Time stamp);
  void Emit(PoseKind kind);
  Status UseIncrements(bool increments);
  // A pose no increment ends at (the first, one after a pause or jump, one whose pause
  // the scans covered): the next increment starts there, stamped there (INCREMENTS), so
  // nothing before it will come on the odometry stream.
  void StartIncrementsAt(Time stamp);
  // Adds a velocity to the odometry stream (its hold), which tells the motion up to
  // `known_until`.
  Status AddOdometryInput(const VelocitySample& v, Time known_until, uint64_t seq);
  // Whether the lines taken cover (after, until]: none of their stamps, nor `after` or
  // `until`, further apart than unknown_motion_max_line_gap_s. From `*checked` (a line's
  // stamp, or `after`) on, which it moves up to the newest line checked.
  bool LinesCover(Time after, Time until, Time* checked) const;
  // Up to when the odometry input held at `t` tells the motion; nullopt before any input.
  // Calls must come in time order.
  std::optional<Time> HeldMotionKnownUntil(Time t);
  Status AdmitLines(LineScan lines);
  // Admits the oldest lines waiting for their scan.
  void ReleaseWaitingLines();
  void NoteDataTime(Time stamp);
  // Admits the waiting lines that data time is about to make late (0.9 of the lag).
  void ReleaseLinesAboutToBeLate();
  // The lines that came before the first odometry pose, now that it came.
  void ReleaseLinesBeforeOdometry();

  EstimatorOptions options_;
  std::unique_ptr<slam::FastSlam> filter_;
  std::optional<MultirateScheduler> scheduler_;
  OdometryVelocity odometry_velocity_;
  std::optional<bool> increments_;
  std::optional<OdometrySample> first_pose_sample_;  // AUTO: a pose-only first sample
  std::optional<Time> newest_odometry_stamp_;        // of the newest sample taken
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
  uint64_t odometry_pauses_tracked_ = 0;
  // The inputs of the odometry stream not yet passed by the filter, in stamp order, and
  // up to when each tells the motion.
  struct KnownMotion {
    Time stamp;
    Time known_until;
  };
  std::deque<KnownMotion> known_motion_;
  // The stamps of the lines taken, in order, the newest kMaxLineStamps: did the laser go
  // on in a pause?
  std::deque<Time> line_stamps_;
  // While the prediction steps go past what the odometry told, with the scans covering
  // it (LinesCover): where that ended, and the newest line checked.
  std::optional<Time> motion_unknown_since_;
  Time coverage_checked_;
  // Past what the odometry told, the scans stopped covering: until the odometry is back,
  // the motion is left to the pause's increment.
  bool scans_lost_pose_ = false;
  // The end of the newest pause whose increment was applied: up to it the motion past
  // what the odometry told is none, not unknown, as the increment makes up all of it.
  std::optional<Time> pause_bridged_until_;
  std::deque<LineScan> before_odometry_;  // lines before the first odometry pose
  std::optional<Pose2D> first_odometry_pose_;
  // Raw scans (AddLaserScan), oldest first, until their lines are fused.
  std::deque<LaserScan> scans_;
  uint64_t scans_added_ = 0;
  std::deque<LineScan> waiting_lines_;    // lines that came before their scan, oldest first
  std::optional<Time> newest_data_time_;  // the newest stamp of any sample, or the clock
  JoinStats join_stats_;
};

// Whether `lines` were extracted from `scan` (same stamp, and the scan's seq).
bool IsScanOfLines(const LaserScan& scan, const LineScan& lines);

// Drops from `scans` (oldest first) the scans older than `lines`, and returns the one the
// lines were extracted from if it is next, else nullptr. The pointer is valid until
// `scans` changes.
const LaserScan* FindScanOfLines(std::deque<LaserScan>* scans, const LineScan& lines);

}  // namespace mrslam

#endif  // MRSLAM_COMMON_ESTIMATOR_SLAM_ESTIMATOR_H_
