// `mrslam slam --log IN [--filter fastslam1|fastslam2|mcl|odometry] [--particles M]
//   [--rate-mode multi|single] [--hold NAME] [--map KNOWN_MAP] [--seed S] [--config FILE]
//   --trajectory OUT [--map-out MAP] [--online]` (DESIGN.md contract), plus --period (Ts),
// --lines-config, --set field=value overrides of the FastSLAM options and --stats-out.
//
// The log is replayed through SlamEstimator (common/estimator), the class the
// mrslam-estimator service runs: odometry becomes (v, w) samples in a hold, the filter is
// predicted every Ts through it (multirate) or only at the scans with a ZOH (single-rate),
// and each scan's lines are fused at the scan's own stamp. --config takes the FastSLAM
// options or the whole EstimatorOptions (scheduler, holds, extraction); flags override it. `--filter odometry` writes the log's raw odometry at the scans instead (the
// dead-reckoning baseline any SLAM must beat).

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "common/config/options_loader.h"
#include "common/estimator/slam_estimator.h"
#include "common/eval/trajectory.h"
#include "common/holds/hold_factory.h"
#include "common/io/carmen_reader.h"
#include "common/io/map_file.h"
#include "services/cli/commands.h"

namespace mrslam::cli {
namespace {

struct SlamFlags {
  std::string log;
  std::string filter = "fastslam2";
  int particles = -1;  // -1: from the options
  std::string rate_mode;  // empty: from the options (multi)
  std::string hold;       // empty: from the options (lagrange1)
  std::string known_map;
  long long seed = -1;  // -1: from the options
  std::string config;
  std::string trajectory;
  std::string map_out;
  bool online = false;
  double period_s = -1;  // -1: from the options (0.1 s)
  std::string lines_config;
  std::vector<std::string> overrides;
  std::string stats_out;
  bool quiet = false;
  std::string odometry_input = "auto";
};

// Whether the odometry stamps are too bunched to difference into velocities: intel.clf's
// ODOM and FLASER stamps are logging times that come in bursts (a third of the steps are
// under 20 ms with the usual 3 cm of motion), so v = d / dt spikes to tens of m/s.
bool BurstyStamps(const std::vector<OdometrySample>& odometry) {
  if (odometry.size() < 10) return false;
  size_t short_steps = 0;
  for (size_t i = 1; i < odometry.size(); ++i) {
    if (odometry[i].stamp - odometry[i - 1].stamp < Duration::Milliseconds(20)) ++short_steps;
  }
  return short_steps * 10 > odometry.size();
}

// --config holds FastSlamOptions (deploy/config/fastslam.pbtxt) or the whole
// EstimatorOptions, as its "# proto-message:" header says (FastSlamOptions without one).
Status LoadSlamConfig(const std::string& path, EstimatorOptions* options) {
  const std::string message = ProtoMessageHeader(path);
  if (message == "mrslam.EstimatorOptions") return LoadOptionsFile(path, options);
  if (message.empty() || message == "mrslam.slam.FastSlamOptions") {
    return LoadOptionsFile(path, options->mutable_fastslam());
  }
  return Status::Error(path + " holds a " + message +
                       "; --config takes mrslam.slam.FastSlamOptions or mrslam.EstimatorOptions");
}

// The odometry pose of each laser line as a pose-only odometry sample at the scan's stamp.
std::vector<OdometrySample> ScanOdometry(const CarmenLog& log) {
  std::vector<OdometrySample> odometry(log.scans.size());
  for (size_t i = 0; i < log.scans.size(); ++i) {
    odometry[i].stamp = log.scans[i].stamp;
    odometry[i].seq = i;
    odometry[i].odom_from_robot = log.scan_odometry[i];
  }
  return odometry;
}

// "\rscans 1234/13631  412 scans/s  ETA 32 s" on a terminal, at most twice a second.
class Progress {
 public:
  Progress(size_t total, bool enabled) : total_(total), enabled_(enabled) {}
  void Show(size_t done, bool final = false) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (!final && now - last_ < std::chrono::milliseconds(500)) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = elapsed > 0 ? done / elapsed : 0.0;
    const double eta = rate > 0 ? (total_ - done) / rate : 0.0;
    std::fprintf(stderr, "\rscans %zu/%zu  %.0f scans/s  ETA %.0f s   ", done, total_, rate, eta);
    if (final) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }

 private:
  size_t total_;
  bool enabled_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_{};
};

int Fail(const std::string& message) {
  std::cerr << "mrslam slam: " << message << "\n";
  return 1;
}

int RunSlam(const SlamFlags& flags) {
  CarmenLog log;
  if (Status s = ReadCarmenLog(flags.log, CarmenReadOptions(), &log); !s.ok()) {
    return Fail(s.message());
  }
  if (log.scans.empty()) return Fail(flags.log + ": no laser scan");

  if (flags.filter == "odometry") {
    eval::Trajectory trajectory;
    for (size_t i = 0; i < log.scans.size(); ++i) {
      trajectory.push_back({log.scans[i].stamp, log.scan_odometry[i]});
    }
    if (Status s = eval::WriteTrajectoryFile(trajectory, flags.trajectory); !s.ok()) {
      return Fail(s.message());
    }
    return 0;
  }

  EstimatorOptions options;
  if (!flags.config.empty()) {
    if (Status s = LoadSlamConfig(flags.config, &options); !s.ok()) return Fail(s.message());
  }
  slam::FastSlamOptions& fastslam = *options.mutable_fastslam();
  for (const std::string& assignment : flags.overrides) {
    if (Status s = ApplyOptionOverride(assignment, &fastslam); !s.ok()) return Fail(s.message());
  }
  if (flags.filter == "fastslam1") {
    fastslam.set_filter(slam::FastSlamOptions::FASTSLAM1);
  } else if (flags.filter == "fastslam2") {
    fastslam.set_filter(slam::FastSlamOptions::FASTSLAM2);
  } else {
    fastslam.set_filter(slam::FastSlamOptions::MCL);
  }
  if (flags.particles > 0) fastslam.set_particles(flags.particles);
  if (flags.seed >= 0) fastslam.set_seed(static_cast<uint64_t>(flags.seed));
  SchedulerOptions& scheduler = *options.mutable_scheduler();
  if (!flags.rate_mode.empty()) {
    scheduler.set_rate_mode(flags.rate_mode == "single" ? SchedulerOptions::SINGLE_RATE
                                                        : SchedulerOptions::MULTI_RATE);
  }
  if (flags.period_s > 0) scheduler.set_prediction_period_s(flags.period_s);
  if (!flags.hold.empty()) {
    if (Status s = ApplyHoldName(flags.hold, scheduler.mutable_input_hold()); !s.ok()) {
      return Fail(s.message());
    }
  }
  if (!flags.lines_config.empty()) {
    if (Status s = LoadOptionsFile(flags.lines_config, options.mutable_extraction()); !s.ok()) {
      return Fail(s.message());
    }
  }
  // Offline the whole log is known: samples are fed in stamp order and a long lag window
  // only costs queue memory (the in-order rule releases them promptly), so nothing is ever
  // late, whatever the gaps in the log.
  scheduler.set_max_lag_s(3600);
  options.set_initial_pose_from_odometry(true);

  bool increments = flags.odometry_input == "increments";
  if (flags.odometry_input == "auto") {
    increments = BurstyStamps(log.odometry) || log.odometry_from_laser_lines;
  }
  if (increments) {
    // The odometry pose on each laser line, differenced between consecutive scans: each
    // velocity stamped at the start of its interval and held by a ZOH applies the exact
    // arc between the two scans over that interval, whatever the stamps say.
    options.mutable_odometry_velocity()->set_increment_stamp(OdometryVelocityOptions::START);
    options.mutable_odometry_velocity()->set_max_interval_s(3600);
    scheduler.mutable_input_hold()->set_primitive(HoldOptions::ZOH);
    scheduler.mutable_input_hold()->set_order(0);
    scheduler.mutable_input_hold()->set_max_horizon_s(3600);
  }

  LineMap known_map;
  if (fastslam.filter() == slam::FastSlamOptions::MCL) {
    if (flags.known_map.empty()) return Fail("--filter mcl needs --map KNOWN_MAP");
    if (Status s = LoadLineMapFile(flags.known_map, &known_map); !s.ok()) return Fail(s.message());
  }
  Status status;
  std::unique_ptr<SlamEstimator> estimator = SlamEstimator::Create(
      options, fastslam.filter() == slam::FastSlamOptions::MCL ? &known_map : nullptr, &status);
  if (!estimator) return Fail(status.message());

  eval::Trajectory online;
  FILE* stats = nullptr;
  if (!flags.stats_out.empty()) {
    stats = std::fopen(flags.stats_out.c_str(), "w");
    if (stats == nullptr) return Fail("cannot write " + flags.stats_out);
    std::fprintf(stats, "# stamp fused n_eff landmarks lines matched new removed resampled\n");
  }
  uint64_t scans_done = 0, fused = 0;
  // Where the particles' paths meet, sampled every 100 fused scans (a walk up the path tree).
  std::vector<double> paths_met_s;
  estimator->SetUpdateCallback([&](const LineScan& lines, const slam::UpdateResult& result) {
    ++scans_done;
    if (result.fused) ++fused;
    if (result.fused && fused % 100 == 0 && !flags.quiet) {
      paths_met_s.push_back(estimator->filter().SecondsSincePathsMet());
    }
    if (stats) {
      std::fprintf(stats, "%.6f %d %.2f %u %d %d %d %d %d\n", lines.stamp.seconds(),
                   result.fused ? 1 : 0, result.n_eff, result.landmarks, result.lines_used,
                   result.matched, result.new_landmarks, result.removed_landmarks,
                   result.resampled ? 1 : 0);
    }
  });
  if (flags.online) {
    estimator->SetPoseCallback([&](const PoseEstimate& pose) {
      if (pose.kind == PoseKind::kUpdated) online.push_back({pose.stamp, pose.map_from_robot});
    });
  }
  Progress progress(log.scans.size(), !flags.quiet && isatty(STDERR_FILENO));
  uint64_t refused = 0;
  auto count = [&](const Status& s) { refused += s.ok() ? 0 : 1; };  // each says why
  // In stamp order, odometry before a scan with the same stamp (as the live acquisition
  // publishes them).
  const std::vector<OdometrySample> scan_odometry =
      increments ? ScanOdometry(log) : std::vector<OdometrySample>();
  const std::vector<OdometrySample>& odometry = increments ? scan_odometry : log.odometry;
  size_t o = 0, k = 0;
  while (o < odometry.size() || k < log.scans.size()) {
    if (o < odometry.size() && (k >= log.scans.size() || odometry[o].stamp <= log.scans[k].stamp)) {
      count(estimator->AddOdometry(odometry[o++]));
    } else {
      count(estimator->AddScan(log.scans[k++]));
      progress.Show(scans_done);
    }
  }
  estimator->Flush();
  progress.Show(scans_done, true);
  if (stats) std::fclose(stats);

  eval::Trajectory trajectory;
  if (flags.online) {
    trajectory = online;
  } else {
    for (const slam::PathPose& p : estimator->filter().BestPath()) {
      trajectory.push_back({p.stamp, p.map_from_robot});
    }
  }
  if (Status st = eval::WriteTrajectoryFile(trajectory, flags.trajectory); !st.ok()) {
    return Fail(st.message());
  }
  if (!flags.map_out.empty()) {
    if (Status st = SaveLineMapFile(estimator->filter().BestMap(), flags.map_out); !st.ok()) {
      return Fail(st.message());
    }
  }
  if (!flags.quiet) {
    const std::string hold = HoldOptions::Primitive_Name(scheduler.input_hold().primitive()) +
                             std::to_string(scheduler.input_hold().order());
    std::fprintf(stderr,
                 "mrslam slam: %s, %d particles, %s-rate, %s: %llu scans (%llu fused, %llu "
                 "resamplings), %u landmarks in the best map, %llu samples not used (the first odometry "
                 "pose, late or bad samples)\n",
                 slam::FastSlamOptions::Filter_Name(fastslam.filter()).c_str(),
                 fastslam.particles(),
                 scheduler.rate_mode() == SchedulerOptions::SINGLE_RATE ? "single" : "multi",
                 increments ? "odometry increments per scan" : ("hold " + hold).c_str(),
                 static_cast<unsigned long long>(scans_done),
                 static_cast<unsigned long long>(fused),
                 static_cast<unsigned long long>(estimator->filter().resamples()),
                 estimator->filter().BestLandmarkCount(), static_cast<unsigned long long>(refused));
    if (fastslam.scan_match().enabled()) {
      const slam::FastSlam& filter = estimator->filter();
      std::fprintf(stderr,
                   "mrslam slam: scan matching refined %llu fused scans' motion (%llu of them "
                   "on a retry within the reference scan's view), refused %llu, took the "
                   "odometry for wrong %llu times\n",
                   static_cast<unsigned long long>(filter.scan_matches()),
                   static_cast<unsigned long long>(filter.scan_match_in_view_retries()),
                   static_cast<unsigned long long>(filter.scan_match_refusals()),
                   static_cast<unsigned long long>(filter.odometry_rejections()));
    }
    if (!paths_met_s.empty()) {
      std::sort(paths_met_s.begin(), paths_met_s.end());
      std::fprintf(stderr,
                   "mrslam slam: the particles' paths met %.1f s back (median of %zu samples, one "
                   "per 100 fused scans; max %.1f s)\n",
                   paths_met_s[paths_met_s.size() / 2], paths_met_s.size(), paths_met_s.back());
    }
    if (fastslam.map_match().enabled()) {
      std::fprintf(stderr,
                   "mrslam slam: beams-to-map matching refined %llu particle updates, refused "
                   "%llu\n",
                   static_cast<unsigned long long>(estimator->filter().map_matches()),
                   static_cast<unsigned long long>(estimator->filter().map_match_refusals()));
    }
  }
  return 0;
}

}  // namespace

Command AddSlamCommand(CLI::App& tool) {
  auto flags = std::make_shared<SlamFlags>();
  Command command;
  command.app = tool.add_subcommand("slam", "Multirate FastSLAM 1.0/2.0 or MCL over a log");
  CLI::App* app = command.app;
  app->add_option("--log", flags->log, "CARMEN log (.clf, .log)")->required()->check(CLI::ExistingFile);
  app->add_option("--filter", flags->filter, "fastslam1 | fastslam2 | mcl | odometry")
      ->check(CLI::IsMember({"fastslam1", "fastslam2", "mcl", "odometry"}));
  app->add_option("--particles", flags->particles, "Number of particles")->check(CLI::Range(1, 100000));
  app->add_option("--rate-mode", flags->rate_mode, "multi | single")
      ->check(CLI::IsMember({"multi", "single"}));
  app->add_option("--hold", flags->hold, "Input hold: zoh, lagrange1, lagrange2, spline2, bezier2, taylor2, ...");
  app->add_option("--map", flags->known_map, "Known line map (MCL)")->check(CLI::ExistingFile);
  app->add_option("--seed", flags->seed, "Random seed")->check(CLI::NonNegativeNumber);
  app->add_option("--config", flags->config, "FastSlamOptions text file (deploy/config/fastslam.pbtxt)")
      ->check(CLI::ExistingFile);
  app->add_option("--trajectory", flags->trajectory, "Output trajectory, rows `stamp x y theta`")->required();
  app->add_option("--map-out", flags->map_out, "Output line map file (best particle)");
  app->add_flag("--online", flags->online, "Write the estimate as published at each scan, not the best path");
  app->add_option("--period", flags->period_s, "Prediction period Ts, s (multirate)")
      ->check(CLI::PositiveNumber);
  app->add_option("--lines-config", flags->lines_config, "LineExtractionOptions text file")
      ->check(CLI::ExistingFile);
  app->add_option("--set", flags->overrides, "Override a FastSlamOptions field: name=value (repeatable)");
  app->add_option("--stats-out", flags->stats_out, "Per-scan rows: stamp fused n_eff landmarks lines matched new removed resampled");
  app->add_flag("--quiet", flags->quiet, "No progress line or summary");
  app->add_option("--odometry-input", flags->odometry_input,
                  "velocity: (v, w) from the odometry through the scheduler and its holds; "
                  "increments: the odometry arc between scans (for logs whose stamps cannot be "
                  "differenced); auto (default): increments when the stamps are bursty or the "
                  "log has no ODOM lines")
      ->check(CLI::IsMember({"auto", "velocity", "increments"}));
  command.run = [flags] { return RunSlam(*flags); };
  return command;
}

}  // namespace mrslam::cli
