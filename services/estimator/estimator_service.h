#ifndef MRSLAM_SERVICES_ESTIMATOR_ESTIMATOR_SERVICE_H_
#define MRSLAM_SERVICES_ESTIMATOR_ESTIMATOR_SERVICE_H_

#include <chrono>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <variant>
#include <vector>

#include "common/dds/participant.h"
#include "common/dds/reactor.h"
#include "common/dds/typed_entities.h"
#include "common/estimator/estimator_checkpoint.h"
#include "common/estimator/estimator_resume.h"
#include "common/estimator/slam_estimator.h"
#include "common/eval/trajectory.h"
#include "common/health/data_clock_guard.h"
#include "common/health/input_monitor.h"
#include "common/health/plausibility.h"
#include "common/health/latency_tracker.h"
#include "common/logging/logging.h"
#include "services/common/health_publisher.h"
#include "services/common/incompatible_qos.h"
#include "services/common/input_intake.h"
#include "services/estimator/estimator_service_options.pb.h"

namespace mrslam {

// The multirate estimator on DDS: woken by arrivals on a waitset and by data time (the
// clock topic, or the system clock), it feeds every valid sample to the SlamEstimator —
// the same class `mrslam slam` runs offline — and publishes what it produces: a pose at
// least every Ts (predicted, or updated at a scan's stamp), the best map after updates,
// and its health (per input: last stamp, deadline misses, late and dropped samples;
// n_eff, update time). MCL waits for mrslam/map before it starts. With a checkpoint file
// it saves its estimate as it goes and, restarted, resumes from it in the same map frame,
// on the map server's map (estimator_service_options.proto).
class EstimatorService {
 public:
  EstimatorService(const EstimatorServiceOptions& options, const dds::Participant& participant);
  ~EstimatorService();

  void Run();
  void Stop() { reactor_.Stop(); }
  void SpinOnce(Duration timeout);

  const InputMonitor& inputs() const { return monitor_; }
  const DataClockGuard& clock_guard() const { return clock_guard_; }
  uint64_t implausible_samples() const { return implausible_; }
  const SlamEstimator* estimator() const { return estimator_.get(); }
  uint64_t poses_published() const { return poses_published_; }

 private:
  bool AcceptStamp(const char* topic, Time stamp);
  // A sample beyond the plausibility limits: dropped, counted and named.
  bool Plausible(const char* topic, const Status& check);
  // Odometry and line scans refused as from the far past: a run of them starts again.
  void OnFarPast(const char* topic, Time stamp);
  void OnOdometry(const mrslam_WheelOdometry& msg);
  void OnGyro(const mrslam_YawRate& msg);
  void OnLines(const mrslam_LineScan& msg);
  void OnScan(const mrslam_LaserScan& msg);
  void FuseArrivals();
  void FuseOdometry(const OdometrySample& sample);
  void FuseGyro(const YawRateSample& sample);
  void FuseScan(LaserScan scan);
  void FuseLines(LineScan lines);
  // Runs a call on the estimator; when it fused a line scan, its duration is the scan's
  // compute (health: latency and update_time_ms_p50).
  Status Timed(const std::function<Status()>& call);
  void OnClock(const mrslam_Clock& msg);
  void OnMap(const mrslam_LineMap& msg);
  void OnPose(const PoseEstimate& pose);
  void PublishPose(PoseEstimate pose);
  // No pose for held_pose_after_s: the last one again, degraded (EstimatorServiceOptions).
  void MaybePublishHeldPose();
  void OnUpdate(const LineScan& scan, const slam::UpdateResult& result);
  void Advance(Time now);
  void PublishHealth(bool force);
  // The whole path (FastSlamOptions.path_estimate) to trajectory_out, atomically; MaybeWriteTrajectory every period.
  void WriteTrajectory(bool final);
  void MaybeWriteTrajectory();
  void StartEstimator(const LineMap* known_map);
  // Resuming: starts once the map server's map came, or its wait is over.
  void MaybeResume(const LineMap* served_map);
  void LoadCheckpoint();
  void SaveCheckpoint(const PoseEstimate& pose);

  EstimatorServiceOptions options_;
  std::string robot_id_;
  bool mcl_;
  dds::Topic<mrslam_WheelOdometry> odometry_topic_;
  dds::Topic<mrslam_YawRate> gyro_topic_;
  dds::Topic<mrslam_LineScan> lines_topic_;
  dds::Topic<mrslam_LaserScan> scan_topic_;
  dds::Topic<mrslam_Clock> clock_topic_;
  dds::Topic<mrslam_LineMap> map_topic_;
  dds::Topic<mrslam_PoseEstimate> pose_topic_;
  dds::Topic<mrslam_LineMap> map_update_topic_;
  // Deeper than the topics' own history, so that a burst waits while a scan is fused
  // (declared before the readers they make).
  dds::QosProfile input_reader_qos_;
  dds::QosProfile scan_reader_qos_;
  dds::Reader<mrslam_WheelOdometry> odometry_reader_;
  dds::Reader<mrslam_YawRate> gyro_reader_;
  dds::Reader<mrslam_LineScan> lines_reader_;
  dds::Reader<mrslam_LaserScan> scan_reader_;
  dds::Reader<mrslam_Clock> clock_reader_;
  std::optional<dds::Reader<mrslam_LineMap>> map_reader_;
  dds::Writer<mrslam_PoseEstimate> pose_writer_;
  dds::Writer<mrslam_LineMap> map_update_writer_;
  dds::Reactor reactor_;
  HealthPublisher health_;
  IncompatibleQosWatch incompatible_qos_{&reactor_};
  RateLimitedLog warnings_;
  InputIntake intake_{&reactor_, &monitor_, &incompatible_qos_, &warnings_};

  // The samples of one wake of the waitset, converted, until FuseArrivals.
  struct Arrival {
    enum Kind { kClock, kOdometry, kGyro, kScan, kLines };  // the order at equal stamps
    Time stamp;
    Kind kind;
    std::variant<ClockTick, OdometrySample, YawRateSample, LaserScan, LineScan> sample;
  };
  std::vector<Arrival> arrived_;
  std::optional<Time> clock_in_batch_;  // the newest clock tick of the wake being fused

  std::unique_ptr<SlamEstimator> estimator_;
  InputMonitor monitor_;
  LatencyTracker update_time_;
  StampLimits limits_;
  PlausibilityLimits plausible_;
  DataClockGuard clock_guard_{Duration::Seconds(options_.max_future_s()),
                              options_.rebase_after_samples()};
  std::chrono::steady_clock::time_point last_clock_jump_{};
  uint64_t implausible_ = 0;
  std::optional<LineMap> known_map_;  // MCL's map, kept to start again on a jump back
  std::optional<Time> data_time_;
  std::optional<PoseEstimate> last_pose_;
  std::ofstream online_trajectory_;
  uint64_t poses_published_ = 0;
  std::chrono::steady_clock::time_point last_pose_published_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_held_pose_;
  uint64_t held_poses_ = 0;  // since the estimate last moved
  uint64_t held_poses_total_ = 0;
  uint64_t updates_ = 0;
  slam::UpdateResult last_fused_;    // the last fused scan's, for the health
  uint64_t line_poor_updates_ = 0;
  uint64_t fused_updates_ = 0;  // fused scans that left the position free (line_poor_sigma_m)
  uint64_t map_version_ = 0;
  std::vector<mrslam_Landmark> landmark_storage_;
  // Checkpoint and resume (common/estimator/estimator_resume.h).
  EstimatorResume resume_{options_.checkpoint_period_s(), options_.resume_map_wait_s()};
  std::optional<LineMap> served_map_;
  std::chrono::steady_clock::time_point last_trajectory_write_ = std::chrono::steady_clock::now();
  uint64_t updates_at_trajectory_write_ = 0;
  std::chrono::duration<double> last_trajectory_write_took_{0.0};
};

}  // namespace mrslam

#endif  // MRSLAM_SERVICES_ESTIMATOR_ESTIMATOR_SERVICE_H_
