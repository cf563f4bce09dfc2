#include "services/estimator/estimator_service.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <sstream>

#include "common/dds/conversions.h"
#include "common/eval/trajectory.h"
#include "common/geometry/angle.h"
#include "common/io/atomic_file.h"

namespace mrslam {
namespace {

const char* kOdometry = dds::topics::kOdometry.name;
const char* kGyro = dds::topics::kGyro.name;
const char* kLines = dds::topics::kLines.name;
const char* kScan = dds::topics::kScan.name;
const char* kClock = dds::topics::kClock.name;

uint64_t LateHeldInputs(const MultirateScheduler::Stats& stats) {
  uint64_t n = 0;
  for (const MultirateScheduler::StreamStats& s : stats.streams) n += s.late_held;
  return n;
}

}  // namespace

EstimatorService::EstimatorService(const EstimatorServiceOptions& options,
                                   const dds::Participant& participant)
    : options_(options),
      robot_id_(options.dds().robot_id()),
      mcl_(options.estimator().fastslam().filter() == slam::FastSlamOptions::MCL),
      odometry_topic_(participant, dds::topics::kOdometry, options.dds().topic_prefix()),
      gyro_topic_(participant, dds::topics::kGyro, options.dds().topic_prefix()),
      lines_topic_(participant, dds::topics::kLines, options.dds().topic_prefix()),
      scan_topic_(participant, dds::topics::kScan, options.dds().topic_prefix()),
      clock_topic_(participant, dds::topics::kClock, options.dds().topic_prefix()),
      map_topic_(participant, dds::topics::kMap, options.dds().topic_prefix()),
      pose_topic_(participant, dds::topics::kPose, options.dds().topic_prefix()),
      map_update_topic_(participant, dds::topics::kMapUpdate, options.dds().topic_prefix()),
      input_reader_qos_(dds::CatchUpReader(dds::topics::kOdometry.qos)),
      scan_reader_qos_(dds::CatchUpReader(dds::topics::kScan.qos)),
      odometry_reader_(participant, odometry_topic_, robot_id_, &input_reader_qos_),
      gyro_reader_(participant, gyro_topic_, robot_id_, &input_reader_qos_),
      lines_reader_(participant, lines_topic_, robot_id_, &scan_reader_qos_),
      scan_reader_(participant, scan_topic_, robot_id_, &scan_reader_qos_),
      clock_reader_(participant, clock_topic_, robot_id_),
      pose_writer_(participant, pose_topic_),
      map_update_writer_(participant, map_update_topic_),
      reactor_(participant),
      health_(participant, options.dds().topic_prefix(), robot_id_, "mrslam-estimator",
              Duration::Seconds(options.health_period_s())),
      warnings_(spdlog::default_logger(), std::chrono::milliseconds(static_cast<int64_t>(
                                              options.logging().warn_interval_s() * 1000))) {
  limits_.max_future = Duration::Seconds(options.max_future_s());
  limits_.max_age = Duration::Seconds(options.max_age_s());
  plausible_.max_speed_mps = options.max_speed_mps();
  plausible_.max_yaw_rate_rps = options.max_yaw_rate_rps();
  plausible_.max_line_range_m = options.max_line_range_m();
  monitor_.AddInput(kOdometry, /*required=*/true);
  monitor_.AddInput(kGyro, /*required=*/false);
  monitor_.AddInput(kLines, /*required=*/true);
  monitor_.AddInput(kScan, /*required=*/false);
  monitor_.AddInput(kClock, /*required=*/false);
  for (auto [reader, topic] :
       {std::pair{odometry_reader_.handle(), kOdometry}, std::pair{gyro_reader_.handle(), kGyro},
        std::pair{lines_reader_.handle(), kLines}, std::pair{scan_reader_.handle(), kScan},
        std::pair{clock_reader_.handle(), kClock}}) {
    intake_.WatchHealth(reader, topic, [this] { PublishHealth(false); });
  }
  // Of two writers of one input, one is taken (InputIntake::FromChosenWriter).
  reactor_.OnData(odometry_reader_, [this](const mrslam_WheelOdometry& m,
                                           const dds_sample_info_t& i) {
    if (intake_.FromChosenWriter(kOdometry, *dds::topics::kOdometry.qos.deadline, odometry_reader_.handle(), i)) OnOdometry(m);
  });
  reactor_.OnData(gyro_reader_, [this](const mrslam_YawRate& m, const dds_sample_info_t& i) {
    if (intake_.FromChosenWriter(kGyro, *dds::topics::kGyro.qos.deadline, gyro_reader_.handle(), i)) OnGyro(m);
  });
  reactor_.OnData(lines_reader_, [this](const mrslam_LineScan& m, const dds_sample_info_t& i) {
    if (intake_.FromChosenWriter(kLines, *dds::topics::kLines.qos.deadline, lines_reader_.handle(), i)) OnLines(m);
  });
  reactor_.OnData(scan_reader_, [this](const mrslam_LaserScan& m, const dds_sample_info_t& i) {
    if (intake_.FromChosenWriter(kScan, *dds::topics::kScan.qos.deadline, scan_reader_.handle(), i)) OnScan(m);
  });
  // The clock has no deadline; a clock silent for a second has stopped ticking.
  reactor_.OnData(clock_reader_, [this](const mrslam_Clock& m, const dds_sample_info_t& i) {
    if (intake_.FromChosenWriter(kClock, Duration::Seconds(1), clock_reader_.handle(), i)) OnClock(m);
  });
  if (!options.online_trajectory_out().empty()) {
    online_trajectory_.open(options.online_trajectory_out(), std::ios::app);
    if (!online_trajectory_) {
      throw std::runtime_error(options.online_trajectory_out() + ": cannot write");
    }
  }
  LoadCheckpoint();
  if (mcl_ || resume_.resuming()) {
    map_reader_.emplace(participant, map_topic_, robot_id_);
    reactor_.OnData(*map_reader_,
                    [this](const mrslam_LineMap& m, const dds_sample_info_t&) { OnMap(m); });
    if (mcl_) spdlog::info("MCL: waiting for the known map on {}", map_topic_.name());
  } else {
    StartEstimator(nullptr);
  }
  incompatible_qos_.WatchWriter(pose_writer_.handle(), pose_topic_.name());
  incompatible_qos_.WatchWriter(map_update_writer_.handle(), map_update_topic_.name());
  PublishHealth(true);
}

EstimatorService::~EstimatorService() = default;

void EstimatorService::StartEstimator(const LineMap* known_map) {
  EstimatorOptions options = options_.estimator();
  if (resume_.resuming()) {
    Pose2D start;
    bool bridged = false;
    options = resume_.ResumeOptions(options, &start, &bridged);
    map_version_ = resume_.MapVersion(known_map);
    spdlog::info("resumed at ({:.3f}, {:.3f}, {:.1f} deg){} on {}", start.x, start.y,
                 RadToDeg(start.theta), bridged ? ", the odometry since the checkpoint added" : "",
                 known_map ? "map version " + std::to_string(known_map->version) + " (" +
                                 std::to_string(known_map->landmarks.size()) + " landmarks)"
                           : std::string("an empty map"));
  }
  Status status;
  estimator_ = SlamEstimator::Create(options, known_map, &status);
  if (!estimator_) throw std::runtime_error("estimator: " + status.message());
  estimator_->SetPoseCallback([this](const PoseEstimate& pose) { OnPose(pose); });
  estimator_->SetUpdateCallback(
      [this](const LineScan& scan, const slam::UpdateResult& r) { OnUpdate(scan, r); });
  // The odometry sample the resumed pose was bridged to starts the increments.
  if (resume_.resuming()) {
    if (const std::optional<OdometrySample> bridge = resume_.Finish()) {
      (void)estimator_->AddOdometry(*bridge);
    }
  }
}

void EstimatorService::MaybeResume(const LineMap* served_map) {
  if (estimator_) return;
  switch (resume_.Decide(served_map != nullptr, mcl_, std::chrono::steady_clock::now())) {
    case EstimatorResume::Decision::kWait:
      return;
    case EstimatorResume::Decision::kOnMap:
      StartEstimator(served_map);
      return;
    case EstimatorResume::Decision::kOnEmptyMap:
      spdlog::warn("no map on {} within {} s: resuming on an empty map", map_topic_.name(),
                   options_.resume_map_wait_s());
      StartEstimator(nullptr);
      return;
  }
}

void EstimatorService::LoadCheckpoint() {
  const std::string& path = options_.checkpoint_file();
  if (path.empty() || !std::filesystem::exists(path)) return;
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  EstimatorCheckpoint checkpoint;
  const Status status =
      in ? DecodeEstimatorCheckpoint(text.str(), &checkpoint) : Status::Error("cannot read it");
  if (!status.ok()) {
    std::error_code ignored;
    std::filesystem::rename(path, path + ".corrupt", ignored);
    spdlog::error("checkpoint {}: {}: kept as {}.corrupt; starting afresh", path, status.message(),
                  path);
    return;
  }
  resume_.Begin(checkpoint, std::chrono::steady_clock::now());
  spdlog::info(
      "resuming from checkpoint {} (data time {:.3f} s, map version {}): waiting for "
      "the odometry and up to {} s for the map on {}",
      path, checkpoint.stamp.seconds(), checkpoint.map_version, options_.resume_map_wait_s(),
      map_topic_.name());
}

void EstimatorService::SaveCheckpoint(const PoseEstimate& pose) {
  const EstimatorCheckpoint checkpoint =
      resume_.Checkpoint(pose, map_version_, std::chrono::steady_clock::now());
  const Status status =
      WriteFileAtomically(options_.checkpoint_file(), EncodeEstimatorCheckpoint(checkpoint));
  if (!status.ok()) warnings_.Warn("checkpoint", "checkpoint: " + status.message());
}

bool EstimatorService::AcceptStamp(const char* topic, Time stamp) {
  // Against the newest clock tick that has come, even one still queued behind these
  // samples in this wake: the clock is best effort, keep last 1, so a starved estimator
  // gets the newest tick and a backlog of samples; the data time it has reached would
  // call samples a few seconds ahead of it "from the future" (intel at 10x on a loaded
  // machine: 24 dropped).
  std::optional<Time> reference = data_time_;
  if (clock_in_batch_ && (!reference || *clock_in_batch_ > *reference)) reference = clock_in_batch_;
  if (reference) {
    const StampVerdict verdict = CheckStamp(stamp, *reference, limits_);
    if (verdict != StampVerdict::kOk) {
      intake_.Dropped(topic, Status::Error(StampVerdictName(verdict)));
      if (verdict == StampVerdict::kFromTheFarPast) OnFarPast(topic, stamp);
      return false;
    }
  }
  if (!estimator_) {  // MCL before its map, or resuming
    intake_.Dropped(topic,
                    Status::Error(resume_.resuming() ? "waiting to resume" : "no known map yet"));
    return false;
  }
  return true;
}

bool EstimatorService::Plausible(const char* topic, const Status& check) {
  if (check.ok()) return true;
  ++implausible_;
  intake_.Dropped(topic, check);
  return false;
}

void EstimatorService::OnFarPast(const char* topic, Time stamp) {
  if (std::string_view(topic) != kOdometry && std::string_view(topic) != kLines) return;
  if (!clock_guard_.OnFarPastSample(stamp)) return;
  spdlog::warn("{}: the sensors' time jumped back to {:.3f} s from {:.3f} s: the estimator starts "
               "again there (as robot_localization resets on a jump back in time)",
               topic, stamp.seconds(), data_time_ ? data_time_->seconds() : 0.0);
  clock_guard_.Rebase(stamp);
  last_clock_jump_ = std::chrono::steady_clock::now();
  data_time_.reset();
  clock_in_batch_.reset();
  if (!mcl_) {
    StartEstimator(nullptr);
  } else if (known_map_) {
    StartEstimator(&*known_map_);
  }
}

void EstimatorService::Advance(Time now) {
  if (data_time_ && now <= *data_time_) return;
  if (!clock_guard_.AcceptTick(now)) {  // a jump: AcceptTick measured its lead
    last_clock_jump_ = std::chrono::steady_clock::now();
    monitor_.OnDropped(kClock);
    warnings_.Warn("clock jump", std::string(kClock) + ": a tick " +
                                     std::to_string(clock_guard_.last_jump_lead()->seconds()) +
                                     " s ahead of the sensors: not applied (clock jump)");
    return;
  }
  data_time_ = now;
  if (estimator_ && options_.time_source() == EstimatorServiceOptions::DATA_CLOCK) {
    (void)Timed([&] {
      estimator_->AdvanceTo(now);
      return Status::Ok();
    });
  }
}

void EstimatorService::OnOdometry(const mrslam_WheelOdometry& msg) {
  OdometrySample sample;
  if (!intake_.Convert(kOdometry, msg, &sample)) return;
  arrived_.push_back({sample.stamp, Arrival::kOdometry, std::move(sample)});
}

void EstimatorService::FuseOdometry(const OdometrySample& sample) {
  intake_.CountLost(kOdometry, sample.seq);
  Status status;
  if (!estimator_ && resume_.resuming()) {
    monitor_.OnSample(kOdometry, sample.stamp);
    resume_.AddOdometryWhileResuming(sample);
    MaybeResume(nullptr);
    return;
  }
  if (!Plausible(kOdometry, CheckOdometry(sample, plausible_))) return;
  if (!AcceptStamp(kOdometry, sample.stamp)) return;
  clock_guard_.OnSensorSample(sample.stamp);
  monitor_.OnSample(kOdometry, sample.stamp);
  if (!options_.checkpoint_file().empty()) resume_.AddOdometry(sample);
  status = Timed([&] { return estimator_->AddOdometry(sample); });
  if (!status.ok()) intake_.Refused(kOdometry, status);
}

void EstimatorService::OnGyro(const mrslam_YawRate& msg) {
  YawRateSample sample;
  if (!intake_.Convert(kGyro, msg, &sample)) return;
  arrived_.push_back({sample.stamp, Arrival::kGyro, sample});
}

void EstimatorService::FuseGyro(const YawRateSample& sample) {
  intake_.CountLost(kGyro, sample.seq);
  if (!Plausible(kGyro, CheckYawRate(sample, plausible_))) return;
  if (!AcceptStamp(kGyro, sample.stamp)) return;
  clock_guard_.OnSensorSample(sample.stamp);
  monitor_.OnSample(kGyro, sample.stamp);
  const Status status = Timed([&] { return estimator_->AddGyro(sample); });
  if (!status.ok()) intake_.Refused(kGyro, status);
}

void EstimatorService::OnLines(const mrslam_LineScan& msg) {
  LineScan lines;
  if (!intake_.Convert(kLines, msg, &lines)) return;
  arrived_.push_back({lines.stamp, Arrival::kLines, std::move(lines)});
}

void EstimatorService::FuseLines(LineScan lines) {
  intake_.CountLost(kLines, lines.seq);
  if (!Plausible(kLines, CheckLines(lines, plausible_))) return;
  if (!AcceptStamp(kLines, lines.stamp)) return;
  clock_guard_.OnSensorSample(lines.stamp);
  monitor_.OnSample(kLines, lines.stamp);
  const Status status = Timed([&] { return estimator_->AddLines(std::move(lines)); });
  if (!status.ok()) intake_.Refused(kLines, status);
}

Status EstimatorService::Timed(const std::function<Status()>& call) {
  const uint64_t updates_before = updates_;
  const auto start = std::chrono::steady_clock::now();
  const Status status = call();
  // The compute of what a line scan released: the predictions up to its stamp and the
  // update, in whichever call released it.
  if (updates_ > updates_before) {
    update_time_.Add(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
            .count());
  }
  return status;
}

void EstimatorService::OnScan(const mrslam_LaserScan& msg) {
  LaserScan scan;
  if (!intake_.Convert(kScan, msg, &scan)) return;  // the lines go without it
  arrived_.push_back({scan.stamp, Arrival::kScan, std::move(scan)});
}

void EstimatorService::FuseScan(LaserScan scan) {
  intake_.CountLost(kScan, scan.seq);
  monitor_.OnSample(kScan, scan.stamp);
  if (!estimator_) return;
  // Kept for its lines (SlamEstimator joins them); a repeated scan is not kept twice.
  (void)Timed([&] { return estimator_->AddLaserScan(std::move(scan)); });
}

void EstimatorService::FuseArrivals() {
  // What arrived in one wake of the waitset, in stamp order, inputs before measurements
  // and the clock first at a tie: the order the acquisition publishes in and `mrslam
  // slam` feeds in. The waitset hands the readers over in no set order, so a scan's lines
  // would otherwise, once in a while, be fused before the odometry sample that came with
  // them, and the run would part from the offline one.
  std::stable_sort(arrived_.begin(), arrived_.end(), [](const Arrival& a, const Arrival& b) {
    return a.stamp != b.stamp ? a.stamp < b.stamp : a.kind < b.kind;
  });
  std::vector<Arrival> batch;
  batch.swap(arrived_);
  clock_in_batch_.reset();
  // Only a tick the clock guard would take: a forged one far ahead must not make this
  // wake's samples "from the far past".
  std::optional<Time> newest_sensor;
  for (const Arrival& a : batch) {
    if (a.kind != Arrival::kClock && (!newest_sensor || a.stamp > *newest_sensor)) {
      newest_sensor = a.stamp;
    }
  }
  for (const Arrival& a : batch) {
    if (a.kind == Arrival::kClock && (!clock_in_batch_ || a.stamp > *clock_in_batch_) &&
        clock_guard_.WithinLead(a.stamp, newest_sensor)) {
      clock_in_batch_ = a.stamp;
    }
  }
  for (Arrival& a : batch) {
    switch (a.kind) {
      case Arrival::kClock:
        Advance(a.stamp);
        break;
      case Arrival::kOdometry:
        FuseOdometry(std::get<OdometrySample>(a.sample));
        break;
      case Arrival::kGyro:
        FuseGyro(std::get<YawRateSample>(a.sample));
        break;
      case Arrival::kScan:
        FuseScan(std::move(std::get<LaserScan>(a.sample)));
        break;
      case Arrival::kLines:
        FuseLines(std::move(std::get<LineScan>(a.sample)));
        break;
    }
  }
}

void EstimatorService::OnClock(const mrslam_Clock& msg) {
  ClockTick tick;
  if (!dds::FromIdl(msg, &tick).ok()) {
    monitor_.OnDropped(kClock);
    return;
  }
  monitor_.OnSample(kClock, tick.stamp);
  arrived_.push_back({tick.stamp, Arrival::kClock, tick});
}

void EstimatorService::OnMap(const mrslam_LineMap& msg) {
  if (estimator_) return;  // MCL keeps the first map it localizes on; a resume, the first
  LineMap map;
  const Status status = dds::FromIdl(msg, &map);
  if (!status.ok()) {
    spdlog::error("mrslam/map: {}", status.message());
    return;
  }
  if (resume_.resuming()) {
    served_map_ = std::move(map);
    MaybeResume(&*served_map_);
    return;
  }
  spdlog::info("MCL: known map version {} with {} landmarks", map.version, map.landmarks.size());
  known_map_ = map;
  StartEstimator(&*known_map_);
}

void EstimatorService::PublishPose(PoseEstimate pose) {
  pose.seq = poses_published_;  // this writer's own sequence, held poses included
  mrslam_PoseEstimate msg;
  dds::ToIdl(pose, robot_id_, &msg);
  const Status status = pose_writer_.Write(msg);
  if (!status.ok()) warnings_.Warn("pose write", status.message());
  ++poses_published_;
  last_pose_published_ = std::chrono::steady_clock::now();
}

void EstimatorService::MaybePublishHeldPose() {
  if (!last_pose_) return;
  const auto now = std::chrono::steady_clock::now();
  const auto since = now - last_pose_published_;
  if (since < std::chrono::duration<double>(options_.held_pose_after_s())) return;
  if (held_poses_ > 0 &&
      now - last_held_pose_ < std::chrono::duration<double>(options_.held_pose_period_s())) {
    return;
  }
  if (held_poses_ == 0) {
    spdlog::warn("no pose for {:.1f} s (no data): publishing the last one, held, as degraded",
                 std::chrono::duration<double>(since).count());
  }
  PoseEstimate held = *last_pose_;
  held.kind = PoseKind::kPredicted;
  held.status = EstimatorStatus::kDegraded;
  ++held_poses_;
  ++held_poses_total_;
  last_held_pose_ = now;
  const auto published_at = last_pose_published_;
  PublishPose(held);
  last_pose_published_ = published_at;  // held poses do not count as the estimate moving
}

void EstimatorService::OnPose(const PoseEstimate& pose) {
  PublishPose(pose);
  if (held_poses_ > 0) {
    spdlog::info("the estimate moves again after {} held pose(s)", held_poses_);
    held_poses_ = 0;
  }
  last_pose_ = pose;
  if (pose.kind == PoseKind::kUpdated && online_trajectory_.is_open()) {
    eval::WriteTrajectory({{pose.stamp, pose.map_from_robot}}, online_trajectory_);
    online_trajectory_.flush();
  }
  if (pose.kind == PoseKind::kUpdated && !options_.checkpoint_file().empty() &&
      resume_.SaveDue(std::chrono::steady_clock::now())) {
    SaveCheckpoint(pose);
  }
}

void EstimatorService::OnUpdate(const LineScan& /*scan*/, const slam::UpdateResult& result) {
  ++updates_;
  if (result.fused) {
    ++fused_updates_;
    last_fused_ = result;
    if (result.line_constraint_xy > options_.line_poor_sigma_m()) ++line_poor_updates_;
  }
  if (mcl_ || !result.fused || updates_ % options_.map_update_every() != 0) return;
  LineMap map = estimator_->filter().BestMap();
  map.version = ++map_version_;
  map.stamp = estimator_->filter().time();
  mrslam_LineMap msg;
  dds::ToIdl(map, robot_id_, &landmark_storage_, &msg);
  const Status status = map_update_writer_.Write(msg);
  if (!status.ok()) warnings_.Warn("map write", status.message());
}

void EstimatorService::PublishHealth(bool force) {
  HealthReport report;
  report.state = monitor_.State(&report.message);
  if (estimator_ && estimator_->status() == EstimatorStatus::kDegraded) {
    report.state = ServiceState::kDegraded;
    report.message += std::string(report.message.empty() ? "" : "; ") +
                      (estimator_->motion_unknown()
                           ? "no odometry past its newest sample: the scans carry the pose (" +
                                 std::to_string(estimator_->unknown_motion_updates()) +
                                 " fused so)"
                           : std::string("no odometry past its newest sample: pose held"));
  } else if (held_poses_ > 0) {
    report.state = ServiceState::kDegraded;
    report.message += std::string(report.message.empty() ? "" : "; ") +
                      "no new estimate (no data): the last pose is held";
  } else if (!estimator_) {
    report.state = ServiceState::kDegraded;
    report.message += std::string(report.message.empty() ? "" : "; ") +
                      (resume_.resuming() ? "resuming from the checkpoint" : "waiting for the map");
  }
  if (estimator_ && estimator_->odometry_jumps() > 0) {
    // Not degraded: the estimate goes on from the new frame; but a reset is worth a look.
    report.message += std::string(report.message.empty() ? "" : "; ") +
                      std::to_string(estimator_->odometry_jumps()) +
                      " odometry jumps (its frame reset) not taken as motion";
  }
  if (std::chrono::steady_clock::now() - last_clock_jump_ < std::chrono::seconds(5)) {
    report.state = ServiceState::kDegraded;
    report.message += std::string(report.message.empty() ? "" : "; ") +
                      std::to_string(clock_guard_.clock_jumps()) + " clock jumps refused, " +
                      std::to_string(clock_guard_.rebases()) + " jumps back in time";
  }
  report.inputs = monitor_.Inputs();
  // The compute a line scan costs here (predictions to its stamp and the update).
  report.latency_p50_ms = update_time_.Percentile(0.5);
  report.latency_p99_ms = update_time_.Percentile(0.99);
  if (estimator_) {
    const auto& stats = estimator_->scheduler().stats();
    report.metrics = {
        {"n_eff", last_pose_ ? last_pose_->n_eff : 0.0},
        {"particles", static_cast<double>(estimator_->filter().num_particles())},
        {"landmarks", static_cast<double>(estimator_->filter().BestLandmarkCount())},
        {"predictions", static_cast<double>(stats.predictions)},
        {"updates", static_cast<double>(stats.updates)},
        {"update_time_ms_p50", update_time_.Percentile(0.5)},
        {"inputs_late_held", static_cast<double>(LateHeldInputs(stats))},
        {"scan_matches", static_cast<double>(estimator_->filter().stats().scan_match.matches)},
        {"scan_match_refusals",
         static_cast<double>(estimator_->filter().stats().scan_match.refusals)},
        {"odometry_rejections",
         static_cast<double>(estimator_->filter().stats().scan_match.odometry_rejections)},
        {"scan_match_in_view_retries",
         static_cast<double>(estimator_->filter().stats().scan_match.in_view_retries)},
        {"scan_match_submap_matches",
         static_cast<double>(estimator_->filter().stats().scan_match.submap_matches)},
        {"scan_match_submap_disagreements",
         static_cast<double>(estimator_->filter().stats().scan_match.submap_disagreements)},
        {"map_matches", static_cast<double>(estimator_->filter().stats().map_matches)},
        {"line_constraint_xy_m", last_fused_.line_constraint_xy},
        {"line_constraint_theta_deg", last_fused_.line_constraint_theta_deg()},
        {"line_poor_updates", static_cast<double>(line_poor_updates_)},
        {"line_sigma_rho_m", estimator_->filter().line_sigma_rho()},
        {"line_sigma_theta_deg", RadToDeg(estimator_->filter().line_sigma_theta())},
        {"map_match_refusals",
         static_cast<double>(estimator_->filter().stats().map_match_refusals)},
        {"lines_with_scan", static_cast<double>(estimator_->join_stats().with_scan)},
        {"lines_without_scan", static_cast<double>(estimator_->join_stats().without_scan)},
        {"lines_waited_for_odometry",
         static_cast<double>(estimator_->join_stats().waited_for_odometry)},
        {"odometry_jumps", static_cast<double>(estimator_->odometry_jumps())},
        {"odometry_pauses_bridged", static_cast<double>(estimator_->odometry_pauses_bridged())},
        {"odometry_pauses_tracked", static_cast<double>(estimator_->odometry_pauses_tracked())},
        {"unknown_motion_updates", static_cast<double>(estimator_->unknown_motion_updates())},
        {"odometry_as_increments",
         estimator_->odometry_as_increments().value_or(false) ? 1.0 : 0.0},
        {"lost_odometry", static_cast<double>(monitor_.lost(kOdometry))},
        {"lost_gyro", static_cast<double>(monitor_.lost(kGyro))},
        {"lost_scan", static_cast<double>(monitor_.lost(kScan))},
        {"lost_lines", static_cast<double>(monitor_.lost(kLines))},
        {"poses_published", static_cast<double>(poses_published_)},
        {"held_poses", static_cast<double>(held_poses_total_)},
        {"implausible_samples", static_cast<double>(implausible_)},
        {"clock_jumps", static_cast<double>(clock_guard_.clock_jumps())},
        {"time_rebases", static_cast<double>(clock_guard_.rebases())}};
    for (const auto& m : incompatible_qos_.Metrics()) report.metrics.push_back(m);
  }
  health_.MaybePublish(report, WallClockNow(), force);
}

void EstimatorService::SpinOnce(Duration timeout) {
  reactor_.WaitAndDispatch(timeout);
  FuseArrivals();
  if (options_.time_source() == EstimatorServiceOptions::SYSTEM_CLOCK && estimator_) {
    const Time now = WallClockNow();
    data_time_ = now;
    (void)Timed([&] {
      estimator_->AdvanceTo(now);
      return Status::Ok();
    });
  }
  MaybeResume(served_map_ ? &*served_map_ : nullptr);
  MaybeWriteTrajectory();
  MaybePublishHeldPose();
  PublishHealth(false);
}

void EstimatorService::WriteTrajectory(bool final) {
  if (options_.trajectory_out().empty() || !estimator_) return;
  const auto started = std::chrono::steady_clock::now();
  updates_at_trajectory_write_ = updates_;
  eval::Trajectory trajectory;
  slam::LoopClosureStats loops;
  for (const slam::PathPose& p : estimator_->filter().EstimatedPath(&loops)) {
    trajectory.push_back({p.stamp, p.map_from_robot});
  }
  std::ostringstream text;
  eval::WriteTrajectory(trajectory, text);
  const Status status = WriteFileAtomically(options_.trajectory_out(), text.str());
  // A failed write waits as long as a good one: the path's loops cost the same either way.
  last_trajectory_write_ = std::chrono::steady_clock::now();
  last_trajectory_write_took_ = last_trajectory_write_ - started;
  if (!status.ok()) {
    warnings_.Warn("trajectory", "trajectory: " + status.message());
    return;
  }
  if (final) {
    spdlog::info("wrote the estimated path ({} poses) to {}", trajectory.size(),
                 options_.trajectory_out());
    if (estimator_->filter().options().loop_closure().enabled()) {
      spdlog::info(
          "loop closure: {} keyframes, {} matched against an earlier pass of {} tried, {} of "
          "those kept by the pose graph",
          loops.keyframes, loops.matched, loops.tried, loops.kept);
    }
  }
}

void EstimatorService::MaybeWriteTrajectory() {
  if (options_.trajectory_out().empty() || updates_ == updates_at_trajectory_write_) return;
  if (std::chrono::steady_clock::now() - last_trajectory_write_ <
      std::max(std::chrono::duration<double>(options_.trajectory_period_s()),
               10.0 * last_trajectory_write_took_)) {
    return;
  }
  WriteTrajectory(/*final=*/false);
}

void EstimatorService::Run() {
  while (!reactor_.stopped()) SpinOnce(Duration::Milliseconds(50));
  if (estimator_)
    (void)Timed([&] {
      estimator_->Flush();
      return Status::Ok();
    });
  WriteTrajectory(/*final=*/true);
  if (!options_.checkpoint_file().empty() && last_pose_) SaveCheckpoint(*last_pose_);
  if (estimator_) {
    const SlamEstimator::JoinStats& join = estimator_->join_stats();
    uint64_t late = 0;
    for (const MultirateScheduler::StreamStats& st : estimator_->scheduler().stats().streams) {
      late += st.late;
    }
    spdlog::info(
        "published {} poses and map version {}; {} line scans fused with their raw "
        "scan, {} without ({} waited for it); inputs_late_held {}, late {}; lost "
        "(seq gaps) odometry {}, gyro {}, scan {}, lines {}; line_poor_updates {} of {} "
        "fused (position free by more than {} m from the lines alone)",
        poses_published_, map_version_, join.with_scan, join.without_scan, join.waited,
        LateHeldInputs(estimator_->scheduler().stats()), late, monitor_.lost(kOdometry),
        monitor_.lost(kGyro), monitor_.lost(kScan), monitor_.lost(kLines), line_poor_updates_,
        fused_updates_, options_.line_poor_sigma_m());
  }
  HealthReport report;
  report.state = ServiceState::kStopping;
  report.inputs = monitor_.Inputs();
  health_.MaybePublish(report, WallClockNow(), true);
}

}  // namespace mrslam
