// `mrslam slam --log IN [--filter fastslam1|fastslam2|mcl|odometry] [--particles M]
//   [--rate-mode multi|single] [--hold NAME] [--map KNOWN_MAP] [--seed S] [--config FILE]
//   --trajectory OUT [--map-out MAP] [--online]` (DESIGN.md contract), plus --period (Ts),
// --lines-config, --set field=value overrides of the FastSLAM options and --stats-out.
//
// The log is replayed through the multirate scheduler (common/fusion): odometry becomes
// (v, w) samples in a hold, the filter is predicted every Ts through it (multirate) or only
// at the scans with a ZOH (single-rate), and each scan's lines are fused at the scan's own
// stamp. `--filter odometry` writes the log's raw odometry at the scans instead (the
// dead-reckoning baseline any SLAM must beat).

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "common/config/options_loader.h"
#include "common/eval/trajectory.h"
#include "common/fusion/multirate_scheduler.h"
#include "common/holds/hold_factory.h"
#include "common/io/carmen_reader.h"
#include "common/io/map_file.h"
#include "common/lines/line_extractor.h"
#include "common/motion/arc_motion.h"
#include "common/motion/odometry_velocity.h"
#include "common/slam/fastslam.h"
#include "services/cli/commands.h"

namespace mrslam::cli {
namespace {

struct SlamFlags {
  std::string log;
  std::string filter = "fastslam2";
  int particles = -1;  // -1: from the options
  std::string rate_mode = "multi";
  std::string hold = "lagrange1";
  std::string known_map;
  long long seed = -1;  // -1: from the options
  std::string config;
  std::string trajectory;
  std::string map_out;
  bool online = false;
  double period_s = 0.1;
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

// Drives FastSlam from the scheduler's calls.
class SlamFilter : public MultirateFilter {
 public:
  SlamFilter(slam::FastSlam* slam, const CarmenLog* log) : slam_(slam), log_(log) {
    for (size_t i = 0; i < log->scans.size(); ++i) scan_index_[log->scans[i].seq] = i;
  }

  void Predict(Time /*from*/, Time to, const std::vector<HeldInput>& inputs) override {
    if (!slam_->initialized()) return;
    Eigen::Vector2d v_w = Eigen::Vector2d::Zero();
    if (!inputs.empty() && inputs[0].status != HoldStatus::kEmpty && inputs[0].value.size() >= 2) {
      v_w = inputs[0].value.head<2>();
    }
    slam_->Predict(to, v_w);
  }

  void Update(int /*stream*/, const LineScan& lines) override {
    const LaserScan* scan = nullptr;
    Pose2D initial;
    if (auto it = scan_index_.find(lines.scan_seq); it != scan_index_.end()) {
      scan = &log_->scans[it->second];
      initial = log_->scan_odometry[it->second];
    }
    if (!slam_->initialized()) {
      // The map frame is the odometry frame at the first scan.
      slam_->Initialize(lines.stamp, initial);
    }
    const slam::UpdateResult result = slam_->Update(lines, scan);
    ++scans_done_;
    if (result.fused) ++fused_;
    if (online_) online_->push_back({lines.stamp, slam_->Estimate().map_from_robot});
    if (stats_) {
      std::fprintf(stats_, "%.6f %d %.2f %u %d %d %d %d %d\n", lines.stamp.seconds(),
                   result.fused ? 1 : 0, result.n_eff, result.landmarks, result.lines_used,
                   result.matched, result.new_landmarks, result.removed_landmarks,
                   result.resampled ? 1 : 0);
    }
  }

  void set_online(eval::Trajectory* online) { online_ = online; }
  void set_stats(FILE* stats) { stats_ = stats; }
  uint64_t scans_done() const { return scans_done_; }
  uint64_t fused() const { return fused_; }

 private:
  slam::FastSlam* slam_;
  const CarmenLog* log_;
  std::unordered_map<uint64_t, size_t> scan_index_;
  eval::Trajectory* online_ = nullptr;
  FILE* stats_ = nullptr;
  uint64_t scans_done_ = 0;
  uint64_t fused_ = 0;
};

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

  slam::FastSlamOptions options;
  if (!flags.config.empty()) {
    if (Status s = LoadOptionsFile(flags.config, &options); !s.ok()) return Fail(s.message());
  }
  for (const std::string& assignment : flags.overrides) {
    if (Status s = ApplyOptionOverride(assignment, &options); !s.ok()) return Fail(s.message());
  }
  if (flags.filter == "fastslam1") {
    options.set_filter(slam::FastSlamOptions::FASTSLAM1);
  } else if (flags.filter == "fastslam2") {
    options.set_filter(slam::FastSlamOptions::FASTSLAM2);
  } else {
    options.set_filter(slam::FastSlamOptions::MCL);
  }
  if (flags.particles > 0) options.set_particles(flags.particles);
  if (flags.seed >= 0) options.set_seed(static_cast<uint64_t>(flags.seed));

  LineMap known_map;
  if (options.filter() == slam::FastSlamOptions::MCL) {
    if (flags.known_map.empty()) return Fail("--filter mcl needs --map KNOWN_MAP");
    if (Status s = LoadLineMapFile(flags.known_map, &known_map); !s.ok()) return Fail(s.message());
  }
  Status status;
  std::unique_ptr<slam::FastSlam> slam = slam::FastSlam::Create(
      options, options.filter() == slam::FastSlamOptions::MCL ? &known_map : nullptr, &status);
  if (!slam) return Fail(status.message());

  lines::LineExtractionOptions line_options;
  if (!flags.lines_config.empty()) {
    if (Status s = LoadOptionsFile(flags.lines_config, &line_options); !s.ok()) {
      return Fail(s.message());
    }
  } else if (Status s = CheckOptions(line_options); !s.ok()) {
    return Fail(s.message());
  }
  LineExtractor extractor(line_options);

  eval::Trajectory online;
  FILE* stats = nullptr;
  if (!flags.stats_out.empty()) {
    stats = std::fopen(flags.stats_out.c_str(), "w");
    if (stats == nullptr) return Fail("cannot write " + flags.stats_out);
    std::fprintf(stats, "# stamp fused n_eff landmarks lines matched new removed resampled\n");
  }
  SlamFilter filter(slam.get(), &log);
  if (flags.online) filter.set_online(&online);
  filter.set_stats(stats);
  Progress progress(log.scans.size(), !flags.quiet && isatty(STDERR_FILENO));
  LineScan lines;
  uint64_t rejected = 0;

  bool increments = flags.odometry_input == "increments";
  if (flags.odometry_input == "auto") {
    increments = BurstyStamps(log.odometry) || log.odometry_from_laser_lines;
  }
  if (increments) {
    // Offline, from the odometry pose on each laser line: the arc between consecutive
    // scans (exact whatever their stamps), split into steps of at most Ts (multirate) or
    // one step (single-rate). The holds have nothing to extrapolate here: the increment
    // is known.
    const bool single = flags.rate_mode == "single";
    const Duration period = Duration::Seconds(flags.period_s);
    for (size_t k = 0; k < log.scans.size(); ++k) {
      if (k > 0 && slam->initialized()) {
        const Pose2D step = RelativePose(log.scan_odometry[k - 1], log.scan_odometry[k]);
        const Time from = slam->time();
        const Time to = log.scans[k].stamp;
        if (to > from) {
          const double dt = SecondsBetween(from, to);
          const double d = ArcLengthFromIncrement(step.x, step.y, step.theta);
          const Eigen::Vector2d v_w(d / dt, step.theta / dt);
          const int64_t n = single ? 1 : std::max<int64_t>(1, (to - from).ns() / period.ns() + 1);
          for (int64_t i = 1; i <= n; ++i) {
            slam->Predict(i == n ? to : from + Duration::Nanoseconds((to - from).ns() * i / n), v_w);
          }
        }
      }
      extractor.Extract(log.scans[k], &lines);
      filter.Update(0, lines);
      progress.Show(filter.scans_done());
    }
  } else {
  SchedulerOptions scheduler_options;
  scheduler_options.set_rate_mode(flags.rate_mode == "single" ? SchedulerOptions::SINGLE_RATE
                                                              : SchedulerOptions::MULTI_RATE);
  scheduler_options.set_prediction_period_s(flags.period_s);
  if (Status s = ApplyHoldName(flags.hold, scheduler_options.mutable_input_hold()); !s.ok()) {
    return Fail(s.message());
  }
  std::optional<MultirateScheduler> scheduler =
      MultirateScheduler::Create(scheduler_options, &filter, &status);
  if (!scheduler) return Fail(status.message());
  const std::optional<int> odometry_stream = scheduler->AddInputStream("odometry", 2, &status);
  if (!odometry_stream) return Fail(status.message());
  const std::optional<int> lines_stream = scheduler->AddMeasurementStream("lines", &status);
  if (!lines_stream) return Fail(status.message());

  OdometryVelocity velocity(OdometryVelocityOptions(), options.motion().wheelbase_m());
  size_t o = 0, s = 0;
  while (o < log.odometry.size() || s < log.scans.size()) {
    const bool take_odometry =
        o < log.odometry.size() &&
        (s >= log.scans.size() || log.odometry[o].stamp <= log.scans[s].stamp);
    if (take_odometry) {
      if (const std::optional<VelocitySample> v = velocity.Add(log.odometry[o])) {
        if (!scheduler->AddInput(*odometry_stream, v->stamp, o, v->v_w).ok()) ++rejected;
      }
      ++o;
    } else {
      extractor.Extract(log.scans[s], &lines);
      if (!scheduler->AddMeasurement(*lines_stream, lines).ok()) ++rejected;
      ++s;
      progress.Show(filter.scans_done());
    }
  }
  scheduler->Flush();
  }
  progress.Show(filter.scans_done(), true);
  if (stats) std::fclose(stats);

  eval::Trajectory trajectory;
  if (flags.online) {
    trajectory = online;
  } else {
    for (const slam::PathPose& p : slam->BestPath()) trajectory.push_back({p.stamp, p.map_from_robot});
  }
  if (Status st = eval::WriteTrajectoryFile(trajectory, flags.trajectory); !st.ok()) {
    return Fail(st.message());
  }
  if (!flags.map_out.empty()) {
    if (Status st = SaveLineMapFile(slam->BestMap(), flags.map_out); !st.ok()) {
      return Fail(st.message());
    }
  }
  if (!flags.quiet) {
    std::fprintf(stderr,
                 "mrslam slam: %s, %d particles, %s-rate, %s: %llu scans (%llu fused, %llu "
                 "resamplings), %u landmarks in the best map, %llu samples refused by the "
                 "scheduler\n",
                 slam::FastSlamOptions::Filter_Name(options.filter()).c_str(), options.particles(),
                 flags.rate_mode.c_str(),
                 increments ? "odometry increments per scan" : ("hold " + flags.hold).c_str(),
                 static_cast<unsigned long long>(filter.scans_done()),
                 static_cast<unsigned long long>(filter.fused()),
                 static_cast<unsigned long long>(slam->resamples()), slam->BestLandmarkCount(),
                 static_cast<unsigned long long>(rejected));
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
