#include "common/estimator/slam_estimator.h"

#include <algorithm>
#include <sstream>

#include "common/config/options_loader.h"
#include "common/geometry/angle.h"
#include "common/slam/mcl.h"

namespace mrslam {

namespace {

// Raw scans kept for lines still to come or waiting in the scheduler: many laser periods
// of extraction delay, and the scheduler's wait for the odometry, which, silent, holds the
// lines for the lag (5 s live; offline until it comes back). A scan whose lines never come
// is dropped from the front. Lines fused without their scan get no scan match: with 32
// kept, fr079.clf's lines after 6 s of silent odometry were. 4096 scans of 1081 beams are
// about 18 MB.
constexpr size_t kMaxKeptScans = 4096;
// Lines kept while no odometry pose has come to start from.
constexpr size_t kMaxLinesBeforeOdometry = 32;
// Lines waiting for their scan: more than this and the scans have stopped coming here.
constexpr size_t kMaxWaitingLines = 8;

std::string StampText(Time t) {
  std::ostringstream os;
  os << t;
  return os.str();
}

bool CarriesSpeeds(const OdometrySample& odometry) {
  return (odometry.wheel_speeds && odometry.wheel_speeds->allFinite()) ||
         (odometry.velocity && odometry.velocity->allFinite());
}

}  // namespace

std::unique_ptr<SlamEstimator> SlamEstimator::Create(const EstimatorOptions& options,
                                                     const LineMap* known_map, Status* status) {
  *status = CheckOptions(options);
  if (!status->ok()) return nullptr;
  std::unique_ptr<SlamEstimator> e(new SlamEstimator(options));
  // MCL localises on the known map; SLAM starts from it when there is one (a resumed run).
  e->filter_ = options.fastslam().filter() == slam::FastSlamOptions::MCL && known_map != nullptr
                   ? slam::CreateMcl(options.fastslam(), *known_map, status)
                   : slam::FastSlam::Create(options.fastslam(), known_map, status);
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
  if (options.odometry_input() != EstimatorOptions::AUTO) {
    *status = e->UseIncrements(options.odometry_input() == EstimatorOptions::INCREMENTS);
    if (!status->ok()) return nullptr;
  }
  *status = Status::Ok();
  return e;
}

SlamEstimator::SlamEstimator(const EstimatorOptions& options)
    : options_(options),
      odometry_velocity_(options.odometry_velocity(), options.fastslam().motion().wheelbase_m()),
      extractor_(options.extraction()) {}

Status SlamEstimator::UseIncrements(bool increments) {
  increments_ = increments;
  if (!increments) return Status::Ok();
  // Each velocity stamped at the start of its interval and held by a ZOH applies the exact
  // arc between the two poses over that interval.
  OdometryVelocityOptions velocity = options_.odometry_velocity();
  velocity.set_increment_stamp(OdometryVelocityOptions::START);
  velocity.set_max_interval_s(options_.increments_max_interval_s());
  if (options_.increments_after_pause()) {
    velocity.set_catch_up_s(0.5 * options_.increments_max_interval_s());
  }
  odometry_velocity_ = OdometryVelocity(velocity, options_.fastslam().motion().wheelbase_m());
  HoldOptions zoh = options_.scheduler().input_hold();
  zoh.set_primitive(HoldOptions::ZOH);
  zoh.set_order(0);
  zoh.set_max_horizon_s(options_.increments_max_interval_s());
  // An interval's motion is known at its end: the lag covers the longest interval taken,
  // so that live (the data clock advancing meanwhile) the filter is not predicted past an
  // interval's start before its arc came, and makes the same calls as offline.
  scheduler_->RaiseMaxLag(Duration::Seconds(options_.increments_max_interval_s()));
  return scheduler_->SetInputHold(odometry_stream_, zoh);
}

Status SlamEstimator::AddOdometry(const OdometrySample& odometry) {
  NoteDataTime(odometry.stamp);
  ReleaseLinesAboutToBeLate();
  if (!first_odometry_pose_ && odometry.odom_from_robot) {
    first_odometry_pose_ = odometry.odom_from_robot;
    ReleaseLinesBeforeOdometry();
  }
  if (!increments_) {
    // AUTO settles at the first sample that says how the robot moved: its speeds, or the
    // increment from the pose before it (an encoder's first sample often has a pose only).
    const bool speeds = CarriesSpeeds(odometry);
    if (!speeds && !odometry.odom_from_robot) {
      ++refused_odometry_;
      return Status::Error("odometry sample has no usable field");
    }
    if (!speeds && !first_pose_sample_) {
      first_pose_sample_ = odometry;
      newest_odometry_stamp_ = odometry.stamp;
      ++refused_odometry_;
      return Status::Error("first odometry pose: no increment yet");
    }
    const Status set = UseIncrements(!speeds);
    if (!set.ok()) return set;
    // The pose that the first increment starts from.
    if (first_pose_sample_) {
      (void)odometry_velocity_.Add(*first_pose_sample_);
      if (*increments_) scheduler_->SetWatermark(odometry_stream_, first_pose_sample_->stamp);
    }
  }
  OdometrySample sample = odometry;
  if (*increments_) {
    if (!odometry.odom_from_robot) {
      ++refused_odometry_;
      return Status::Error("odometry sample at " + StampText(odometry.stamp) +
                           " has no pose: odometry_input INCREMENTS needs one");
    }
    sample.wheel_speeds.reset();  // the increment of the poses, not the speeds
    sample.velocity.reset();
  }
  const bool newer = !newest_odometry_stamp_ || odometry.stamp > *newest_odometry_stamp_;
  Status why;
  const std::optional<VelocitySample> v = odometry_velocity_.Add(sample, &why);
  if (!v) {
    ++refused_odometry_;
    if (newer && *increments_) StartIncrementsAt(odometry.stamp);
    return why;
  }
  if (!odometry_velocity_.following().empty()) {
    const slam::FastSlamOptions& fastslam = options_.fastslam();
    const bool scans_carry = fastslam.unknown_motion_speed_mps() > 0.0 ||
                             fastslam.unknown_motion_yaw_rate_deg_s() > 0.0;
    Time checked = newest_odometry_stamp_.value_or(Time());
    if (scans_carry && newest_odometry_stamp_ &&
        LinesCover(*newest_odometry_stamp_, odometry.stamp, &checked)) {
      // The scans go on carrying the pose through the pause (fused under unknown motion,
      // see Update): its increment would count the motion twice. The next increment
      // starts here.
      ++odometry_pauses_tracked_;
      if (newer) StartIncrementsAt(odometry.stamp);
      return Status::Ok();
    }
    pause_bridged_until_ = odometry.stamp;
  }
  // What the velocity tells: an increment its interval, up to this pose; a speed the
  // hold's horizon.
  const Time known_until =
      *increments_ ? odometry.stamp
                   : v->stamp + Duration::Seconds(options_.scheduler().input_hold().max_horizon_s());
  Status added = AddOdometryInput(*v, known_until, odometry.seq);
  // A pause's step made up (increments_after_pause): the rest of it, after the first.
  for (const VelocitySample& part : odometry_velocity_.following()) {
    if (!added.ok()) break;
    added = AddOdometryInput(part, known_until, odometry.seq);
  }
  if (added.ok() && newer) {
    newest_odometry_stamp_ = odometry.stamp;
    // A velocity from poses is stamped before its sample came (at its interval's start or
    // middle): the next one is stamped after this sample's own stamp. An ON_ARRIVAL line
    // scan waits for that, so that it is fused with the motion up to its stamp, as in the
    // ordered (offline) run, not with the last interval's motion extrapolated.
    if (v->stamp < odometry.stamp) scheduler_->SetWatermark(odometry_stream_, odometry.stamp);
  }
  return added;
}

void SlamEstimator::StartIncrementsAt(Time stamp) {
  newest_odometry_stamp_ = stamp;
  scheduler_->SetWatermark(odometry_stream_, stamp);
}

Status SlamEstimator::AddOdometryInput(const VelocitySample& v, Time known_until,
                                       uint64_t seq) {
  const Status added = scheduler_->AddInput(odometry_stream_, v.stamp, seq, v.v_w);
  if (added.ok()) {
    // A bound for a scheduler that was never advanced (Predict drops what it passed).
    constexpr size_t kMaxKnownIntervals = 1024;
    known_motion_.push_back({v.stamp, known_until});
    if (known_motion_.size() > kMaxKnownIntervals) known_motion_.pop_front();
  }
  return added;
}

bool SlamEstimator::LinesCover(Time after, Time until, Time* checked) const {
  const Duration gap = Duration::Seconds(options_.unknown_motion_max_line_gap_s());
  Time previous = std::max(after, *checked);
  auto it = std::upper_bound(line_stamps_.begin(), line_stamps_.end(), previous);
  for (; it != line_stamps_.end() && *it <= until; ++it) {
    if (*it - previous > gap) return false;
    previous = *it;
  }
  *checked = previous;
  return until - previous <= gap;
}

std::optional<Time> SlamEstimator::HeldMotionKnownUntil(Time t) {
  // The inputs come to the hold in stamp order: the one held at t is the newest up to t.
  while (known_motion_.size() >= 2 && known_motion_[1].stamp <= t) known_motion_.pop_front();
  if (known_motion_.empty() || known_motion_.front().stamp > t) return std::nullopt;
  return known_motion_.front().known_until;
}

Status SlamEstimator::AddGyro(const YawRateSample& gyro) {
  NoteDataTime(gyro.stamp);
  ReleaseLinesAboutToBeLate();
  Eigen::VectorXd rate(1);
  rate << gyro.yaw_rate;
  return scheduler_->AddInput(gyro_stream_, gyro.stamp, gyro.seq, rate);
}

Status SlamEstimator::AddLaserScan(LaserScan scan) {
  if (!scans_.empty() && scan.stamp <= scans_.back().stamp) {
    return Status::Error("scan at " + StampText(scan.stamp) +
                         " is not newer than the previous one: not kept");
  }
  ++scans_added_;
  NoteDataTime(scan.stamp);
  scans_.push_back(std::move(scan));
  if (scans_.size() > kMaxKeptScans) scans_.pop_front();
  // Lines waiting for a scan: theirs has come, or a newer one and theirs was lost (scans
  // come in order: reliable, one writer).
  const Time newest = scans_.back().stamp;
  while (!waiting_lines_.empty() && waiting_lines_.front().stamp <= newest) ReleaseWaitingLines();
  ReleaseLinesAboutToBeLate();
  return Status::Ok();
}

Status SlamEstimator::AddLines(LineScan lines) {
  // An hour of a 20 Hz laser (1 MB): the longest odometry pause the scans can be found
  // to have covered.
  constexpr size_t kMaxLineStamps = 1 << 16;
  line_stamps_.insert(std::upper_bound(line_stamps_.begin(), line_stamps_.end(), lines.stamp),
                      lines.stamp);
  if (line_stamps_.size() > kMaxLineStamps) line_stamps_.pop_front();
  if (options_.initial_pose_from_odometry() && !first_odometry_pose_ && !filter_->initialized()) {
    // The map frame is the odometry frame, which no sample has given yet: the lines wait
    // for the first odometry pose, so that live (lines fused on arrival) and offline
    // (lines waiting for the odometry to pass them) start in the same frame whichever
    // comes first. fr079.clf's first scan comes 10 ms before its first ODOM line.
    ++join_stats_.waited_for_odometry;
    before_odometry_.push_back(std::move(lines));
    if (before_odometry_.size() > kMaxLinesBeforeOdometry) {
      before_odometry_.pop_front();
      ++join_stats_.dropped_before_odometry;
    }
    return Status::Ok();
  }
  const bool scan_may_come =
      scans_added_ > 0 && (scans_.empty() || scans_.back().stamp < lines.stamp);
  if (scan_may_come) {
    // Its scan is on its way (it goes to the line extractor and here; a repaired packet
    // can hold it back longer than the extraction takes): wait in data order for it.
    ++join_stats_.waited;
    waiting_lines_.push_back(std::move(lines));
    if (waiting_lines_.size() > kMaxWaitingLines) ReleaseWaitingLines();  // scans stopped
    return Status::Ok();
  }
  return AdmitLines(std::move(lines));
}

Status SlamEstimator::AdmitLines(LineScan lines) {
  return scheduler_->AddMeasurement(lines_stream_, std::move(lines));
}

void SlamEstimator::ReleaseLinesBeforeOdometry() {
  std::deque<LineScan> lines;
  lines.swap(before_odometry_);
  for (LineScan& l : lines) (void)AddLines(std::move(l));
}

void SlamEstimator::ReleaseWaitingLines() {
  LineScan lines = std::move(waiting_lines_.front());
  waiting_lines_.pop_front();
  (void)AdmitLines(std::move(lines));  // a refusal is in the scheduler's stats
}

void SlamEstimator::NoteDataTime(Time stamp) {
  if (!newest_data_time_ || stamp > *newest_data_time_) newest_data_time_ = stamp;
}

void SlamEstimator::ReleaseLinesAboutToBeLate() {
  // Past the scheduler's lag the lines would be refused as late: better fused without
  // their scan (no scan match, occlusion or view edge from its beams) than lost.
  if (waiting_lines_.empty() || !newest_data_time_) return;
  const Duration lag = scheduler_->max_lag();
  const Duration wait = lag - lag / 10;
  while (!waiting_lines_.empty() && *newest_data_time_ - waiting_lines_.front().stamp >= wait) {
    ReleaseWaitingLines();
  }
}

Status SlamEstimator::AddScan(const LaserScan& scan) {
  const Status kept = AddLaserScan(scan);
  if (!kept.ok()) return kept;
  extractor_.Extract(scan, &extracted_);
  return AddLines(extracted_);
}

void SlamEstimator::AdvanceTo(Time now) {
  NoteDataTime(now);
  ReleaseLinesAboutToBeLate();
  scheduler_->AdvanceTo(now);
}

void SlamEstimator::Flush() {
  if (!before_odometry_.empty()) {
    first_odometry_pose_.reset();  // none came: they start at the initial pose
    std::deque<LineScan> lines;
    lines.swap(before_odometry_);
    for (LineScan& l : lines) (void)AdmitLines(std::move(l));
  }
  while (!waiting_lines_.empty()) ReleaseWaitingLines();
  scheduler_->Flush();
}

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
    // The newest sample's own stamp: a velocity from increments is stamped earlier, at the
    // middle or the start of its interval.
    const bool late = newest_odometry_stamp_ &&
                      to - *newest_odometry_stamp_ > Duration::Seconds(options_.odometry_late_s());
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
  // Past what the odometry told (its newest pose, a speed's horizon) the robot is not
  // predicted to keep moving: the motion is unknown, which the next fused scan's prior
  // says (in Update), so that the scans carry the pose; unless a pause's increment came
  // that makes this stretch up. The odometry up to this step has come both live and
  // offline (the lag covers an increment's interval), so the calls are the same. A step
  // has one input held over it (the scheduler steps to each input's stamp).
  // Single rate holds the input taken at the step's start over the whole laser period
  // (the article's baseline): the step is past what the odometry told only if its start
  // already was.
  const bool single_rate = options_.scheduler().rate_mode() == SchedulerOptions::SINGLE_RATE;
  const std::optional<Time> known_until =
      HeldMotionKnownUntil(single_rate ? from : from + (to - from) / 2);
  if (!known_until || *known_until >= (single_rate ? from : to)) {
    motion_unknown_since_.reset();
    scans_lost_pose_ = false;
    filter_->Predict(to, v_w, yaw_from_gyro);
    Emit(PoseKind::kPredicted);
    return;
  }
  if (*known_until > from) filter_->Predict(*known_until, v_w, yaw_from_gyro);
  status_ = EstimatorStatus::kDegraded;
  const bool bridged = pause_bridged_until_ && to <= *pause_bridged_until_;
  if (!motion_unknown_since_) coverage_checked_ = *known_until;
  if (bridged || scans_lost_pose_ || !LinesCover(*known_until, to, &coverage_checked_)) {
    scans_lost_pose_ = !bridged;
    motion_unknown_since_.reset();
  } else if (!motion_unknown_since_) {
    motion_unknown_since_ = known_until;
  }
  filter_->Predict(to, Eigen::Vector2d::Zero());
  Emit(PoseKind::kPredicted);
}

void SlamEstimator::Update(int /*stream*/, const LineScan& scan) {
  EnsureInitialized(scan.stamp);
  // The raw scan of these lines, if it came (scans and lines are fused in stamp order).
  const LaserScan* raw = FindScanOfLines(&scans_, scan);
  ++(raw ? join_stats_.with_scan : join_stats_.without_scan);
  // The odometry silent while the laser goes on: the scans carry the pose
  // (FastSlamOptions.unknown_motion_*).
  if (motion_unknown_since_) filter_->MarkMotionUnknown(*motion_unknown_since_);
  const slam::UpdateResult result = filter_->Update(scan, raw);
  if (raw) scans_.pop_front();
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
