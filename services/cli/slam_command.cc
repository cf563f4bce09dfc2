// `mrslam slam --log IN [--filter fastslam1|fastslam2|mcl|odometry] [--particles M]
//   [--rate-mode multi|single] [--hold NAME] [--map KNOWN_MAP] [--seed S] [--config FILE]
//   --trajectory OUT [--map-out MAP] [--online]` (DESIGN.md contract), plus --period (Ts),
// --lines-config, --set field=value overrides of the FastSLAM options and --stats-out.
//
// The log (CARMEN or a .rec recording, read by LoadSensorLog, the loader the acquisition
// service replays from) is fed in MergeByStamp's order, the order the acquisition
// publishes, to SlamEstimator (common/estimator), the class the mrslam-estimator service
// runs: the odometry becomes motion by EstimatorOptions.odometry_input (velocities through
// the holds, or pose increments), the filter is predicted every Ts (multirate) or only at
// the scans with a ZOH (single-rate), and each scan's lines are fused at the scan's own
// stamp. --config takes the FastSLAM options (deploy/config/fastslam.pbtxt, which the
// estimator service's deploy/config/estimator.pbtxt names) or the whole EstimatorOptions;
// flags override it. `--filter odometry` writes the log's
// raw odometry at the scans instead (the dead-reckoning baseline any SLAM must beat).

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "common/config/options_loader.h"
#include "common/estimator/estimator_config.h"
#include "common/estimator/slam_estimator.h"
#include "common/eval/trajectory.h"
#include "common/holds/hold_factory.h"
#include "common/io/map_file.h"
#include "common/io/sensor_log.h"
#include "services/cli/commands.h"
#include "services/common/number_flag.h"

namespace mrslam::cli {
namespace {

struct SlamFlags {
  std::string log;
  std::string filter = "fastslam2";
  int particles = -1;     // -1: from the options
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
  std::string odometry_input;  // empty: from the options (AUTO)
};

// --config holds FastSlamOptions (deploy/config/fastslam.pbtxt) or the whole
// EstimatorOptions, as its "# proto-message:" header says (FastSlamOptions without one).
// An EstimatorOptions' fastslam_file is read relative to the file.
Status LoadSlamConfig(const std::string& path, EstimatorOptions* options) {
  const std::string message = ProtoMessageHeader(path);
  Status status;
  if (message == "mrslam.EstimatorOptions") {
    status = LoadOptionsFile(path, options);
  } else if (message.empty() || message == "mrslam.slam.FastSlamOptions") {
    return LoadOptionsFile(path, options->mutable_fastslam());
  } else {
    return Status::Error(path + " holds a " + message +
                         "; --config takes mrslam.slam.FastSlamOptions or mrslam.EstimatorOptions");
  }
  if (!status.ok()) return status;
  return ResolveFastSlamFile(ConfigDirectory(path), options);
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

// --filter odometry: the odometry pose at each scan (the pose the log wrote with the scan,
// else interpolated between the odometry poses around it).
int WriteOdometryTrajectory(const SensorLog& log, const std::string& path) {
  eval::Trajectory odometry, trajectory;
  for (const OdometrySample& o : log.odometry) {
    if (o.odom_from_robot) odometry.push_back({o.stamp, *o.odom_from_robot});
  }
  for (size_t i = 0; i < log.scans.size(); ++i) {
    std::optional<Pose2D> pose;
    if (log.scan_odometry.size() == log.scans.size()) {
      pose = log.scan_odometry[i];
    } else {
      pose = eval::PoseAt(odometry, log.scans[i].stamp, Duration::Seconds(1));
    }
    if (pose) trajectory.push_back({log.scans[i].stamp, *pose});
  }
  if (trajectory.empty()) return Fail(path + ": the log has no odometry pose at its scans");
  if (Status s = eval::WriteTrajectoryFile(trajectory, path); !s.ok()) return Fail(s.message());
  return 0;
}

// The estimator's options: --config, then the flags over it.
Status BuildOptions(const SlamFlags& flags, EstimatorOptions* options) {
  if (!flags.config.empty()) {
    if (Status s = LoadSlamConfig(flags.config, options); !s.ok()) return s;
  }
  slam::FastSlamOptions& fastslam = *options->mutable_fastslam();
  for (const std::string& assignment : flags.overrides) {
    if (Status s = ApplyOptionOverride(assignment, &fastslam); !s.ok()) return s;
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
  SchedulerOptions& scheduler = *options->mutable_scheduler();
  if (!flags.rate_mode.empty()) {
    scheduler.set_rate_mode(flags.rate_mode == "single" ? SchedulerOptions::SINGLE_RATE
                                                        : SchedulerOptions::MULTI_RATE);
  }
  if (flags.period_s > 0) scheduler.set_prediction_period_s(flags.period_s);
  if (!flags.hold.empty()) {
    if (Status s = ApplyHoldName(flags.hold, scheduler.mutable_input_hold()); !s.ok()) return s;
  }
  if (!flags.lines_config.empty()) {
    if (Status s = LoadOptionsFile(flags.lines_config, options->mutable_extraction()); !s.ok()) {
      return s;
    }
  }
  if (flags.odometry_input == "velocity") {
    options->set_odometry_input(EstimatorOptions::VELOCITY);
  } else if (flags.odometry_input == "increments") {
    options->set_odometry_input(EstimatorOptions::INCREMENTS);
  } else if (flags.odometry_input == "auto") {
    options->set_odometry_input(EstimatorOptions::AUTO);
  }
  // Offline the whole log is known: samples are fed in stamp order and a long lag window
  // only costs queue memory (the in-order rule releases them promptly), so nothing is ever
  // late, whatever the gaps in the log. The lag changes when samples are released, never
  // the calls on the filter.
  scheduler.set_max_lag_s(3600);
  options->set_initial_pose_from_odometry(true);
  return CheckOptions(*options);
}

struct SlamRun {
  uint64_t scans_done = 0;
  uint64_t fused = 0;
  uint64_t refused = 0;             // samples the estimator did not take (each says why)
  std::vector<double> paths_met_s;  // sampled every 100 fused scans
  eval::Trajectory online;          // --online: the updated poses as published
};

// Feeds the whole log to the estimator in MergeByStamp's order (the acquisition's).
Status Feed(const SensorLog& log, const SlamFlags& flags, SlamEstimator* estimator, SlamRun* run) {
  FILE* stats = nullptr;
  if (!flags.stats_out.empty()) {
    stats = std::fopen(flags.stats_out.c_str(), "w");
    if (stats == nullptr) return Status::Error("cannot write " + flags.stats_out);
    std::fprintf(stats,
                 "# stamp fused n_eff landmarks lines matched new removed resampled "
                 "line_sigma_rho_m line_sigma_theta_deg line_constraint_xy_m "
                 "line_constraint_theta_deg\n");
  }
  estimator->SetUpdateCallback([&](const LineScan& lines, const slam::UpdateResult& result) {
    ++run->scans_done;
    if (result.fused) ++run->fused;
    if (result.fused && run->fused % 100 == 0 && !flags.quiet) {
      run->paths_met_s.push_back(estimator->filter().SecondsSincePathsMet());
    }
    if (stats) {
      std::fprintf(stats, "%.6f %d %.2f %u %d %d %d %d %d %.4f %.3f %.4f %.3f\n",
                   lines.stamp.seconds(), result.fused ? 1 : 0, result.n_eff, result.landmarks,
                   result.lines_used, result.matched, result.new_landmarks,
                   result.removed_landmarks, result.resampled ? 1 : 0, result.line_sigma_rho,
                   RadToDeg(result.line_sigma_theta), result.line_constraint_xy,
                   result.line_constraint_theta_deg());
    }
  });
  if (flags.online) {
    estimator->SetPoseCallback([&](const PoseEstimate& pose) {
      if (pose.kind == PoseKind::kUpdated) run->online.push_back({pose.stamp, pose.map_from_robot});
    });
  }
  Progress progress(log.scans.size(), !flags.quiet && isatty(STDERR_FILENO));
  auto count = [&](const Status& s) { run->refused += s.ok() ? 0 : 1; };
  for (const SensorEvent& event : MergeByStamp(log)) {
    switch (event.kind) {
      case SensorEvent::Kind::kOdometry:
        count(estimator->AddOdometry(log.odometry[event.index]));
        break;
      case SensorEvent::Kind::kGyro:
        count(estimator->AddGyro(log.gyro[event.index]));
        break;
      case SensorEvent::Kind::kScan:
        count(estimator->AddScan(log.scans[event.index]));
        progress.Show(run->scans_done);
        break;
    }
  }
  estimator->Flush();
  progress.Show(run->scans_done, true);
  if (stats) std::fclose(stats);
  return Status::Ok();
}

void PrintSummary(const EstimatorOptions& options, const SlamEstimator& estimator,
                  const SlamRun& run) {
  const slam::FastSlamOptions& fastslam = options.fastslam();
  const SchedulerOptions& scheduler = options.scheduler();
  const slam::FastSlam& filter = estimator.filter();
  const std::string hold = HoldOptions::Primitive_Name(scheduler.input_hold().primitive()) +
                           std::to_string(scheduler.input_hold().order());
  const bool increments = estimator.odometry_as_increments().value_or(false);
  std::fprintf(
      stderr,
      "mrslam slam: %s, %d particles, %s-rate, %s: %llu scans (%llu fused, %llu "
      "resamplings), %u landmarks in the best map, %llu samples not used (the first "
      "odometry pose, late or bad samples)\n",
      slam::FastSlamOptions::Filter_Name(fastslam.filter()).c_str(), fastslam.particles(),
      scheduler.rate_mode() == SchedulerOptions::SINGLE_RATE ? "single" : "multi",
      increments ? "odometry as pose increments" : ("odometry velocities, hold " + hold).c_str(),
      static_cast<unsigned long long>(run.scans_done), static_cast<unsigned long long>(run.fused),
      static_cast<unsigned long long>(filter.stats().resamples), filter.BestLandmarkCount(),
      static_cast<unsigned long long>(run.refused));
  if (estimator.odometry_jumps() > 0) {
    std::fprintf(stderr,
                 "mrslam slam: warning: %llu odometry increments were jumps of its frame (a "
                 "reset), not motion, and were left out (OdometryVelocityOptions.jump_m)\n",
                 static_cast<unsigned long long>(estimator.odometry_jumps()));
  }
  if (estimator.odometry_pauses_bridged() > 0) {
    std::fprintf(stderr,
                 "mrslam slam: %llu odometry increments across a pause (over "
                 "increments_max_interval_s) applied (increments_after_pause)\n",
                 static_cast<unsigned long long>(estimator.odometry_pauses_bridged()));
  }
  if (estimator.unknown_motion_updates() > 0) {
    std::fprintf(stderr,
                 "mrslam slam: warning: %llu scans fused with the odometry silent past its "
                 "newest sample (motion unknown, FastSlamOptions.unknown_motion_*); %llu "
                 "odometry pauses carried through by the scans, their increments not applied\n",
                 static_cast<unsigned long long>(estimator.unknown_motion_updates()),
                 static_cast<unsigned long long>(estimator.odometry_pauses_tracked()));
  }
  if (fastslam.scan_match().enabled()) {
    std::fprintf(stderr,
                 "mrslam slam: scan matching refined %llu fused scans' motion (%llu of them "
                 "on a retry within the reference scan's view), refused %llu, took the "
                 "odometry for wrong %llu times\n",
                 static_cast<unsigned long long>(filter.stats().scan_match.matches),
                 static_cast<unsigned long long>(filter.stats().scan_match.in_view_retries),
                 static_cast<unsigned long long>(filter.stats().scan_match.refusals),
                 static_cast<unsigned long long>(filter.stats().scan_match.odometry_rejections));
    if (fastslam.scan_match().submap_scans() > 1) {
      const char* taken = "the previous scan's match stood";
      switch (fastslam.scan_match().submap_disagreement()) {
        case ScanMatchOptions::PREVIOUS_SCAN:
          break;
        case ScanMatchOptions::PREVIOUS_SCAN_WIDENED:
          taken = "the previous scan's match stood, widened to hold the submap's";
          break;
        case ScanMatchOptions::EVEN_MIXTURE:
          taken = "the two matches' even mixture was taken";
          break;
      }
      std::fprintf(stderr,
                   "mrslam slam: the local submap refined %llu of those matches; %llu times "
                   "it disagreed with the previous scan, and %s\n",
                   static_cast<unsigned long long>(filter.stats().scan_match.submap_matches),
                   static_cast<unsigned long long>(filter.stats().scan_match.submap_disagreements),
                   taken);
    }
  }
  if (fastslam.line_noise_adaptation().enabled()) {
    std::fprintf(stderr, "mrslam slam: line model noise estimated at the end: %.4f m, %.3f deg\n",
                 filter.line_sigma_rho(), RadToDeg(filter.line_sigma_theta()));
  }
  if (!run.paths_met_s.empty()) {
    std::vector<double> met = run.paths_met_s;
    std::sort(met.begin(), met.end());
    std::fprintf(stderr,
                 "mrslam slam: the particles' paths met %.1f s back (median of %zu samples, one "
                 "per 100 fused scans; max %.1f s)\n",
                 met[met.size() / 2], met.size(), met.back());
  }
  if (fastslam.map_match().enabled()) {
    std::fprintf(stderr,
                 "mrslam slam: beams-to-map matching refined %llu particle updates, refused "
                 "%llu\n",
                 static_cast<unsigned long long>(filter.stats().map_matches),
                 static_cast<unsigned long long>(filter.stats().map_match_refusals));
  }
}

int RunSlam(const SlamFlags& flags) {
  SensorLog log;
  std::ostringstream summary;
  const Status loaded = LoadSensorLog(flags.log, &log, &summary);
  if (!flags.quiet) std::cerr << summary.str();
  if (!loaded.ok()) return Fail(loaded.message());
  if (log.scans.empty()) return Fail(flags.log + ": no laser scan");
  if (flags.filter == "odometry") return WriteOdometryTrajectory(log, flags.trajectory);

  EstimatorOptions options;
  if (Status s = BuildOptions(flags, &options); !s.ok()) return Fail(s.message());
  const bool mcl = options.fastslam().filter() == slam::FastSlamOptions::MCL;
  LineMap known_map;
  if (mcl) {
    if (flags.known_map.empty()) return Fail("--filter mcl needs --map KNOWN_MAP");
    if (Status s = LoadLineMapFile(flags.known_map, &known_map); !s.ok()) return Fail(s.message());
  }
  Status status;
  std::unique_ptr<SlamEstimator> estimator =
      SlamEstimator::Create(options, mcl ? &known_map : nullptr, &status);
  if (!estimator) return Fail(status.message());

  SlamRun run;
  if (Status s = Feed(log, flags, estimator.get(), &run); !s.ok()) return Fail(s.message());

  eval::Trajectory trajectory = run.online;
  slam::LoopClosureStats loops;
  double loops_s = 0.0;
  if (!flags.online) {
    const auto started = std::chrono::steady_clock::now();
    for (const slam::PathPose& p : estimator->filter().EstimatedPath(&loops)) {
      trajectory.push_back({p.stamp, p.map_from_robot});
    }
    loops_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  }
  if (Status st = eval::WriteTrajectoryFile(trajectory, flags.trajectory); !st.ok()) {
    return Fail(st.message());
  }
  if (!flags.map_out.empty()) {
    if (Status st = SaveLineMapFile(estimator->filter().BestMap(), flags.map_out); !st.ok()) {
      return Fail(st.message());
    }
  }
  if (!flags.quiet) PrintSummary(options, *estimator, run);
  if (!flags.quiet && !flags.online && options.fastslam().loop_closure().enabled()) {
    std::fprintf(stderr,
                 "mrslam slam: loop closure: %d keyframes, %d matched against an earlier pass "
                 "of %d tried, %d of those kept by the pose graph (%d steps); the path in %.2f s\n",
                 loops.keyframes, loops.matched, loops.tried, loops.kept, loops.iterations, loops_s);
  }
  return 0;
}

}  // namespace

Command AddSlamCommand(CLI::App& tool) {
  auto flags = std::make_shared<SlamFlags>();
  Command command;
  command.app = tool.add_subcommand("slam", "Multirate FastSLAM 1.0/2.0 or MCL over a log");
  CLI::App* app = command.app;
  app->add_option("--log", flags->log, "CARMEN log (.clf, .log) or recording (.rec)")
      ->required()
      ->check(CLI::ExistingFile);
  app->add_option("--filter", flags->filter, "fastslam1 | fastslam2 | mcl | odometry")
      ->check(CLI::IsMember({"fastslam1", "fastslam2", "mcl", "odometry"}));
  app->add_option("--particles", flags->particles, "Number of particles")
      ->check(CLI::Range(1, 100000));
  app->add_option("--rate-mode", flags->rate_mode, "multi | single")
      ->check(CLI::IsMember({"multi", "single"}));
  app->add_option("--hold", flags->hold,
                  "Input hold: zoh, lagrange1, lagrange2, spline2, bezier2, taylor2, ...");
  app->add_option("--map", flags->known_map, "Known line map (MCL)")->check(CLI::ExistingFile);
  app->add_option("--seed", flags->seed, "Random seed")->check(CLI::NonNegativeNumber);
  app->add_option("--config", flags->config,
                  "FastSlamOptions (deploy/config/fastslam.pbtxt) or EstimatorOptions text file")
      ->check(CLI::ExistingFile);
  app->add_option("--trajectory", flags->trajectory, "Output trajectory, rows `stamp x y theta`")
      ->required();
  app->add_option("--map-out", flags->map_out, "Output line map file (best particle)");
  app->add_flag("--online", flags->online,
                "Write the estimate as published at each scan, not the whole path at the end");
  app->add_option("--period", flags->period_s, "Prediction period Ts, s (multirate)")
      ->check(NumberLikeField<SchedulerOptions>("prediction_period_s"));
  app->add_option("--lines-config", flags->lines_config, "LineExtractionOptions text file")
      ->check(CLI::ExistingFile);
  app->add_option("--set", flags->overrides,
                  "Override a FastSlamOptions field: name=value (repeatable)");
  app->add_option("--stats-out", flags->stats_out,
                  "Per-scan rows: stamp fused n_eff landmarks lines matched new removed resampled "
                  "line_sigma_rho_m line_sigma_theta_deg line_constraint_xy_m "
                  "line_constraint_theta_deg");
  app->add_flag("--quiet", flags->quiet, "No progress line or summary");
  app->add_option("--odometry-input", flags->odometry_input,
                  "EstimatorOptions.odometry_input: velocity: (v, w) through the scheduler's "
                  "holds; increments: the exact arc between consecutive odometry poses; auto "
                  "(the default): increments for a pose-only odometry (CARMEN), velocity for "
                  "one with speeds")
      ->check(CLI::IsMember({"auto", "velocity", "increments"}));
  command.run = [flags] { return RunSlam(*flags); };
  return command;
}

}  // namespace mrslam::cli
