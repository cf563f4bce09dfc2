#include "services/acquisition/acquisition_service.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

#include "common/dds/conversions.h"
#include "common/eval/trajectory.h"
#include "common/sim/scenario.h"
#include "common/sim/simulator.h"
#include "services/acquisition/replay_clock.h"

namespace mrslam {
namespace {

std::string ScenarioPath(const AcquisitionOptions& options) {
  const std::string& s = options.scenario();
  if (s.find('/') != std::string::npos || (s.size() > 6 && s.substr(s.size() - 6) == ".pbtxt")) {
    return s;
  }
  return options.scenarios_dir() + "/" + s + ".pbtxt";
}

void WriteTruth(const std::string& path, const sim::SimulationResult& result) {
  eval::Trajectory truth;
  for (const sim::TruthSample& t : result.truth_at_scans) {
    truth.push_back({t.stamp, t.world_from_robot});
  }
  const Status status = eval::WriteTrajectoryFile(truth, path);
  if (!status.ok()) throw std::runtime_error(status.message());
}

SensorLog LoadSource(const AcquisitionOptions& options) {
  SensorLog log;
  const std::string& source = options.source();
  std::ostringstream summary;
  if (source == "sim") {
    sim::Scenario scenario;
    Status status = sim::LoadScenarioFile(ScenarioPath(options), &scenario);
    if (!status.ok()) throw std::runtime_error(status.message());
    std::mt19937_64 rng(options.seed());
    sim::SimulationResult result;
    status = sim::Simulate(scenario, rng, &result);
    if (!status.ok()) throw std::runtime_error(status.message());
    log.odometry = std::move(result.odometry);
    log.gyro = std::move(result.gyro);
    log.scans = std::move(result.scans);
    if (!options.truth_out().empty()) WriteTruth(options.truth_out(), result);
    spdlog::info("simulated scenario {}: {} odometry, {} gyro, {} scans over {:.1f} s",
                 ScenarioPath(options), log.odometry.size(), log.gyro.size(), log.scans.size(),
                 (result.end - result.start).seconds());
    return log;
  }
  std::string path;
  if (source.rfind("carmen:", 0) == 0) {
    path = source.substr(7);
  } else if (source.rfind("recording:", 0) == 0) {
    path = source.substr(10);
    if (path.size() < 4 || path.substr(path.size() - 4) != ".rec") {
      throw std::runtime_error("source " + source + ": a recording file ends in .rec");
    }
  } else {
    throw std::runtime_error("source: \"" + source +
                             "\" is not sim, carmen:FILE or recording:FILE");
  }
  Status status = LoadSensorLog(path, &log, &summary);
  if (!status.ok()) throw std::runtime_error(status.message());
  spdlog::info("{}", summary.str());
  return log;
}

}  // namespace

AcquisitionService::AcquisitionService(const AcquisitionOptions& options,
                                       const dds::Participant& participant)
    : options_(options),
      robot_id_(options.dds().robot_id()),
      log_(LoadSource(options)),
      odometry_topic_(participant, dds::topics::kOdometry, options.dds().topic_prefix()),
      gyro_topic_(participant, dds::topics::kGyro, options.dds().topic_prefix()),
      scan_topic_(participant, dds::topics::kScan, options.dds().topic_prefix()),
      clock_topic_(participant, dds::topics::kClock, options.dds().topic_prefix()),
      odometry_writer_(participant, odometry_topic_),
      scan_writer_(participant, scan_topic_),
      clock_writer_(participant, clock_topic_),
      health_(participant, options.dds().topic_prefix(), robot_id_, "mrslam-acquisition",
              Duration::Seconds(options.health_period_s())) {
  if (!log_.gyro.empty()) {
    gyro_writer_.emplace(participant, gyro_topic_);
  } else {
    spdlog::info("mrslam/gyro: the source has no gyro; not published");
  }
  PublishHealth(ServiceState::kStarting, "loaded " + options.source() + CorrectionsText(log_),
                true);
}

void AcquisitionService::Stop() {
  std::lock_guard<std::mutex> lock(mutex_);
  stop_ = true;
  wake_.notify_all();
}

bool AcquisitionService::WaitUntil(std::chrono::steady_clock::time_point t) {
  std::unique_lock<std::mutex> lock(mutex_);
  wake_.wait_until(lock, t, [this] { return stop_; });
  return !stop_;
}

void AcquisitionService::WaitForReaders() {
  const auto give_up = std::chrono::steady_clock::now() +
                       std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                           std::chrono::duration<double>(options_.wait_for_readers_s()));
  while (std::chrono::steady_clock::now() < give_up) {
    // Readers that take this robot's samples: on a domain with several wheelchairs,
    // another robot's line extractor is matched too, but filters all of these out.
    if (dds::MatchedReadersOfRobot(scan_writer_.handle(), robot_id_) >=
            static_cast<uint32_t>(options_.min_scan_readers()) &&
        dds::MatchedReadersOfRobot(odometry_writer_.handle(), robot_id_) > 0) {
      WaitUntil(std::chrono::steady_clock::now() +
                std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                    std::chrono::duration<double>(options_.settle_s())));
      return;
    }
    if (!WaitUntil(std::chrono::steady_clock::now() + std::chrono::milliseconds(20))) return;
  }
  spdlog::warn("starting with {} reader(s) of robot \"{}\"'s mrslam/scan and {} of its "
               "mrslam/odometry ({} and {} matched in all)",
               dds::MatchedReadersOfRobot(scan_writer_.handle(), robot_id_), robot_id_,
               dds::MatchedReadersOfRobot(odometry_writer_.handle(), robot_id_),
               scan_writer_.MatchedReaders(), odometry_writer_.MatchedReaders());
}

void AcquisitionService::PublishClock(Time stamp) {
  ClockTick tick;
  tick.stamp = stamp;
  tick.seq = clock_seq_++;
  tick.rate = options_.rate();
  mrslam_Clock msg;
  dds::ToIdl(tick, robot_id_, &msg);
  (void)clock_writer_.Write(msg);  // best effort by contract
}

void AcquisitionService::PublishEvent(const SensorEvent& event) {
  Status status;
  switch (event.kind) {
    case SensorEvent::Kind::kOdometry: {
      mrslam_WheelOdometry msg;
      dds::ToIdl(log_.odometry[event.index], robot_id_, &msg);
      status = odometry_writer_.Write(msg);
      break;
    }
    case SensorEvent::Kind::kGyro: {
      mrslam_YawRate msg;
      dds::ToIdl(log_.gyro[event.index], robot_id_, &msg);
      status = gyro_writer_->Write(msg);
      break;
    }
    case SensorEvent::Kind::kScan: {
      mrslam_LaserScan msg;
      dds::ToIdl(log_.scans[event.index], robot_id_, &msg);
      status = scan_writer_.Write(msg);
      break;
    }
  }
  if (status.ok()) {
    ++published_;
  } else if (write_failures_++ < 10) {
    spdlog::warn("{}", status.message());
  }
}

void AcquisitionService::PublishHealth(ServiceState state, const std::string& message, bool force) {
  HealthReport report;
  report.state = state;
  report.message = message;
  report.metrics = {{"published", static_cast<double>(published_)},
                    {"write_failures", static_cast<double>(write_failures_)},
                    {"data_time_s", data_time_.seconds()}};
  health_.MaybePublish(report, WallClockNow(), force);
}

void AcquisitionService::Run() {
  std::vector<SensorEvent> events = MergeByStamp(log_);
  if (!events.empty() && options_.start_offset_s() > 0) {
    const Time start = events.front().stamp + Duration::Seconds(options_.start_offset_s());
    events.erase(events.begin(),
                 std::find_if(events.begin(), events.end(),
                              [&](const SensorEvent& e) { return e.stamp >= start; }));
    if (events.empty()) {
      spdlog::warn("--start-offset {} s is past the end of the source: nothing to publish",
                   options_.start_offset_s());
    }
  }
  if (events.empty()) return;
  WaitForReaders();
  const Time first = events.front().stamp;
  spdlog::info("replaying {} samples from data time {:.3f} s at {}x", events.size(),
               first.seconds(), options_.rate());
  const ReplayClock clock(first, std::chrono::steady_clock::now(), options_.rate());
  const Duration tick = Duration::Seconds(options_.clock_period_s());
  Time next_tick = first;
  const std::string replaying = "replaying " + options_.source() + CorrectionsText(log_);
  PublishHealth(ServiceState::kOk, replaying, true);
  for (const SensorEvent& event : events) {
    while (next_tick <= event.stamp) {
      if (!WaitUntil(clock.DueAt(next_tick))) break;
      PublishClock(next_tick);
      next_tick += tick;
    }
    if (!WaitUntil(clock.DueAt(event.stamp))) break;
    data_time_ = event.stamp;
    PublishEvent(event);
    PublishHealth(ServiceState::kOk, replaying, false);
  }
  const bool completed = !stop_;
  spdlog::info("{} after {} samples (data time {:.3f} s)",
               completed ? "end of the source" : "stopped", published_,
               (data_time_ - first).seconds());
  PublishHealth(ServiceState::kStopping, completed ? "end of the source" : "stopped", true);
  if (completed) {
    WaitUntil(std::chrono::steady_clock::now() +
              std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                  std::chrono::duration<double>(options_.linger_s())));
  }
}

}  // namespace mrslam
