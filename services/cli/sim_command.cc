// `mrslam sim --scenario NAME|FILE|generated:N --out LOG [--truth GT] [--seed S]
// [--map-out MAP] [--scenario-out FILE]`: a simulated wheelchair run (common/sim/) written
// as a CARMEN log (.clf, .log) or a recording (.rec), by the extension of LOG; the ground
// truth in trajectory format (`stamp x y theta`, one row per laser scan, same stamps).
// CARMEN has no gyro message: a CARMEN LOG leaves the simulated gyro out (a .rec keeps it).
// `generated:N` is world N of the evaluation suite (common/sim/generated_world.h);
// `--set field=value` overrides a scenario field (sensors.laser.timing.period_s=1.6).

#include <google/protobuf/text_format.h>
#include <sys/stat.h>

#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "common/config/options_loader.h"
#include "common/eval/trajectory.h"
#include "common/io/carmen_writer.h"
#include "common/io/map_file.h"
#include "common/io/recording.h"
#include "common/plot/svg_plot.h"
#include "common/sim/generated_world.h"
#include "common/sim/scenario.h"
#include "common/sim/simulator.h"
#include "services/cli/commands.h"

namespace mrslam::cli {
namespace {

// Known-map uncertainty of the simulated floor: a surveyed plan, to about a centimetre.
constexpr double kKnownMapSigmaRho = 0.01;     // m
constexpr double kKnownMapSigmaTheta = 0.005;  // rad

struct SimFlags {
  std::string scenario;
  std::string out;
  std::string truth;
  std::string map_out;
  std::string svg;
  std::string scenario_out;
  std::vector<std::string> svg_with;
  std::vector<std::string> overrides;
  uint64_t seed = 1;
  bool dense_truth = false;
};

bool IsFile(const std::string& path) {
  struct stat info {};
  return ::stat(path.c_str(), &info) == 0 && S_ISREG(info.st_mode);
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// A scenario file, or a bundled scenario's name looked up in $MRSLAM_SCENARIOS_DIR, the
// source tree's deploy/scenarios and the installed share/mrslam/scenarios.
std::string ResolveScenario(const std::string& name, std::vector<std::string>* tried) {
  if (IsFile(name)) return name;
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("MRSLAM_SCENARIOS_DIR")) dirs.push_back(env);
#ifdef MRSLAM_SCENARIOS_DIR
  dirs.push_back(MRSLAM_SCENARIOS_DIR);
#endif
#ifdef MRSLAM_SCENARIOS_INSTALL_DIR
  dirs.push_back(MRSLAM_SCENARIOS_INSTALL_DIR);
#endif
  for (const std::string& dir : dirs) {
    const std::string path = dir + "/" + name + (EndsWith(name, ".pbtxt") ? "" : ".pbtxt");
    tried->push_back(path);
    if (IsFile(path)) return path;
  }
  return "";
}

constexpr char kGeneratedPrefix[] = "generated:";

std::string FormatNumber(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

Status LoadNamedScenario(const std::string& name, sim::Scenario* scenario) {
  if (name.rfind(kGeneratedPrefix, 0) == 0) {
    const std::string number = name.substr(sizeof(kGeneratedPrefix) - 1);
    if (number.empty() || number.size() > 18 ||
        number.find_first_not_of("0123456789") != std::string::npos) {
      return Status::Error("--scenario generated:N takes a whole number N, got \"" + name +
                           "\"");
    }
    Status s = sim::ScenarioFromProto(sim::GenerateScenario(std::stoull(number)), scenario);
    return s.ok() ? s : Status::Error(name + ": " + s.message());
  }
  std::vector<std::string> tried;
  const std::string path = ResolveScenario(name, &tried);
  if (path.empty()) {
    std::string message = "no scenario file or bundled scenario named \"" + name + "\" (tried";
    for (const std::string& t : tried) message += " " + t;
    return Status::Error(message + ")");
  }
  return sim::LoadScenarioFile(path, scenario);
}

Status WriteRecording(const std::string& path, const sim::SimulationResult& run,
                      const std::string& source) {
  io::RecordingHeader header;
  header.set_created_by(std::string("mrslam sim ") + MRSLAM_VERSION);
  header.set_source(source);
  header.set_robot_id("wheelchair");
  std::unique_ptr<RecordingWriter> writer;
  Status status = RecordingWriter::Open(path, header, &writer);
  if (!status.ok()) return status;
  // Merge the three streams by stamp; at equal stamps odometry, gyro, then the scan, so a
  // consumer has the inputs of an instant before its measurement.
  size_t i = 0, j = 0, k = 0;
  while (status.ok() && (i < run.odometry.size() || j < run.gyro.size() || k < run.scans.size())) {
    const Time ti = i < run.odometry.size() ? run.odometry[i].stamp : Time::Max();
    const Time tj = j < run.gyro.size() ? run.gyro[j].stamp : Time::Max();
    const Time tk = k < run.scans.size() ? run.scans[k].stamp : Time::Max();
    if (ti <= tj && ti <= tk) {
      status = writer->Write(MakeRecordedSample(run.odometry[i++]));
    } else if (tj <= tk) {
      status = writer->Write(MakeRecordedSample(run.gyro[j++]));
    } else {
      status = writer->Write(MakeRecordedSample(run.scans[k++]));
    }
  }
  if (!status.ok()) return status;
  return writer->Close();
}

// The floor plan through the one SVG writer (common/plot): the world's segments by kind
// and the true paths, world frame, y up, with a scale bar and a legend.
Status WriteFloorSvg(const std::string& path, const sim::LineWorld& world,
                     const std::vector<std::pair<std::string, std::vector<Pose2D>>>& paths) {
  constexpr double kPathStep = 0.2;  // m: one point every 20 cm keeps the file small
  struct KindStyle {
    sim::SegmentKind kind;
    const char* label;
    const char* color;
    double width_px;
  };
  static const KindStyle kStyles[] = {{sim::SegmentKind::kWall, "walls", "#000000", 2.0},
                                      {sim::SegmentKind::kDoor, "doors", "#c08000", 1.5},
                                      {sim::SegmentKind::kShelf, "shelves", "#2060c0", 1.5},
                                      {sim::SegmentKind::kPillar, "pillars", "#808080", 2.0},
                                      {sim::SegmentKind::kClutter, "clutter", "#d04040", 1.0},
                                      {sim::SegmentKind::kGlass, "glass", "#40a0d0", 2.0}};
  plot::SvgPlotOptions options;
  options.title = "simulated floor and true paths";
  plot::SvgPlot svg(options);
  for (const KindStyle& style : kStyles) {
    std::vector<plot::Segment> segments;
    for (const sim::WorldSegment& s : world.segments()) {
      if (s.kind == style.kind) segments.push_back({s.a, s.b});
    }
    if (!segments.empty()) svg.AddSegments(segments, style.label, style.color, style.width_px);
  }
  static const char* kPathColour[] = {"#00a050", "#a000c0", "#0090d0", "#e07000"};
  for (size_t p = 0; p < paths.size(); ++p) {
    std::vector<Eigen::Vector2d> points;
    for (size_t i = 0; i < paths[p].second.size(); ++i) {
      const Eigen::Vector2d at = paths[p].second[i].translation();
      if (points.empty() || (at - points.back()).norm() >= kPathStep ||
          i + 1 == paths[p].second.size()) {
        points.push_back(at);
      }
    }
    svg.AddPolyline(points, paths[p].first, kPathColour[p % 4], 2.0);
  }
  std::ofstream out(path);
  if (!out) return Status::Error("cannot create " + path);
  out << svg.Render();
  return out ? Status::Ok() : Status::Error("cannot write " + path);
}

int RunSim(const SimFlags& flags) {
  const bool carmen = EndsWith(flags.out, ".clf") || EndsWith(flags.out, ".log");
  const bool recording = EndsWith(flags.out, ".rec");
  if (!carmen && !recording) {
    std::cerr << "mrslam sim: --out must end in .clf or .log (CARMEN) or .rec (recording): "
              << flags.out << "\n";
    return 2;
  }
  sim::Scenario scenario;
  if (Status s = LoadNamedScenario(flags.scenario, &scenario); !s.ok()) {
    std::cerr << "mrslam sim: " << s.message() << "\n";
    return 1;
  }
  if (!flags.overrides.empty()) {
    sim::ScenarioProto proto = scenario.proto;
    for (const std::string& assignment : flags.overrides) {
      if (Status s = ApplyOptionOverride(assignment, &proto); !s.ok()) {
        std::cerr << "mrslam sim: --set " << assignment << ": " << s.message() << "\n";
        return 2;
      }
    }
    if (Status s = sim::ScenarioFromProto(proto, &scenario); !s.ok()) {
      std::cerr << "mrslam sim: " << s.message() << "\n";
      return 2;
    }
  }
  if (!flags.scenario_out.empty()) {
    std::string text;
    if (!google::protobuf::TextFormat::PrintToString(scenario.proto, &text)) {
      std::cerr << "mrslam sim: cannot print the scenario\n";
      return 1;
    }
    std::ofstream out(flags.scenario_out);
    out << "# " << scenario.proto.description() << "\n" << text;
    if (!out) {
      std::cerr << "mrslam sim: cannot write " << flags.scenario_out << "\n";
      return 1;
    }
  }
  std::mt19937_64 rng(flags.seed);
  sim::SimulationResult run;
  if (Status s = sim::Simulate(scenario, rng, &run); !s.ok()) {
    std::cerr << "mrslam sim: " << scenario.proto.name() << ": " << s.message() << "\n";
    return 1;
  }
  const std::string source =
      "scenario " + scenario.proto.name() + " seed " + std::to_string(flags.seed);
  if (recording) {
    if (Status s = WriteRecording(flags.out, run, source); !s.ok()) {
      std::cerr << "mrslam sim: " << s.message() << "\n";
      return 1;
    }
  } else {
    CarmenWriteSummary summary;
    const std::vector<std::string> comments = {
        "mrslam sim " + source + " (" + scenario.proto.description() + ")",
        "gyro: " + std::to_string(run.gyro.size()) +
            " simulated yaw-rate samples left out (CARMEN has no gyro message; use .rec)",
        "laser: " + std::to_string(scenario.proto.sensors().laser().num_beams()) +
            " beams from " + FormatNumber(scenario.proto.sensors().laser().angle_min_deg()) +
            " deg in " + FormatNumber(scenario.proto.sensors().laser().angle_increment_deg()) +
            " deg steps, no return = 81.91; stamps = sampling time"};
    if (Status s = WriteCarmenLog(flags.out, run.odometry, run.scans, comments, {}, &summary);
        !s.ok()) {
      std::cerr << "mrslam sim: " << s.message() << "\n";
      return 1;
    }
    if (summary.skipped_scans > 0) {
      std::cerr << "mrslam sim: " << summary.skipped_scans
                << " scans before the first odometry sample were left out of the CARMEN log\n";
    }
  }
  if (!flags.truth.empty()) {
    eval::Trajectory truth;
    for (const sim::TruthSample& t : flags.dense_truth ? run.truth : run.truth_at_scans) {
      truth.push_back({t.stamp, t.world_from_robot});
    }
    if (Status s = eval::WriteTrajectoryFile(truth, flags.truth); !s.ok()) {
      std::cerr << "mrslam sim: " << s.message() << "\n";
      return 1;
    }
  }
  if (!flags.map_out.empty()) {
    LineMap map = scenario.world.KnownMap(kKnownMapSigmaRho, kKnownMapSigmaTheta);
    map.stamp = run.start;
    if (Status s = SaveLineMapFile(map, flags.map_out); !s.ok()) {
      std::cerr << "mrslam sim: " << s.message() << "\n";
      return 1;
    }
  }
  if (!flags.svg.empty()) {
    std::vector<std::pair<std::string, std::vector<Pose2D>>> paths;
    auto add_path = [&paths](const std::string& name, const sim::SimulationResult& r) {
      std::vector<Pose2D> poses;
      for (const sim::TruthSample& t : r.truth) poses.push_back(t.world_from_robot);
      paths.emplace_back(name, std::move(poses));
    };
    add_path(scenario.proto.name(), run);
    for (const std::string& other_name : flags.svg_with) {
      sim::Scenario other;
      sim::SimulationResult other_run;
      std::mt19937_64 other_rng(flags.seed);
      Status s = LoadNamedScenario(other_name, &other);
      if (s.ok()) s = sim::Simulate(other, other_rng, &other_run);
      if (!s.ok()) {
        std::cerr << "mrslam sim: --svg-with " << other_name << ": " << s.message() << "\n";
        return 1;
      }
      add_path(other.proto.name(), other_run);
    }
    if (Status s = WriteFloorSvg(flags.svg, scenario.world, paths); !s.ok()) {
      std::cerr << "mrslam sim: " << s.message() << "\n";
      return 1;
    }
  }
  double length = 0.0;
  for (size_t i = 1; i < run.truth.size(); ++i) {
    length += (run.truth[i].world_from_robot.translation() -
               run.truth[i - 1].world_from_robot.translation())
                  .norm();
  }
  std::cerr << "mrslam sim: " << source << ": " << SecondsBetween(run.start, run.end) << " s, "
            << length << " m, "
            << (run.path_completed ? "path completed" : "stopped at max_duration_s")
            << "; odometry " << run.odometry.size() << " (lost " << run.encoder_counts.dropped
            << ", silent " << run.encoder_counts.silenced << "), gyro " << run.gyro.size()
            << (carmen ? " (not in CARMEN)" : "") << " (lost " << run.gyro_counts.dropped
            << ", silent " << run.gyro_counts.silenced << "), scans " << run.scans.size()
            << " (lost " << run.laser_counts.dropped << ", silent " << run.laser_counts.silenced
            << ") -> " << flags.out << "\n";
  if (!run.path_completed) {
    std::cerr << "mrslam sim: warning: the path was not finished within max_duration_s\n";
  }
  return 0;
}

}  // namespace

Command AddSimCommand(CLI::App& tool) {
  auto flags = std::make_shared<SimFlags>();
  Command command;
  command.app = tool.add_subcommand(
      "sim", "Simulated wheelchair run (encoders, gyro, SICK LMS200) as a CARMEN log or recording");
  CLI::App* app = command.app;
  app->add_option("--scenario", flags->scenario,
                  "Scenario file (.pbtxt), bundled name (loop, lshape) or generated:N, world N "
                  "of the evaluation suite")
      ->required();
  app->add_option("--out", flags->out, "Output log: .clf or .log (CARMEN, no gyro) or .rec")
      ->required();
  app->add_option("--truth", flags->truth,
                  "Ground truth, rows `stamp x y theta`, one per laser scan (same stamps)");
  app->add_flag("--dense-truth", flags->dense_truth,
                "Ground truth every truth_period_s and at every sensor sample instead");
  app->add_option("--seed", flags->seed, "Seed of the run (std::mt19937_64); default 1");
  app->add_option("--map-out", flags->map_out,
                  "Also write the floor's known map (walls, shelves, pillars) as a map file");
  app->add_option("--svg", flags->svg, "Also draw the floor and the true path as SVG");
  app->add_option("--set", flags->overrides,
                  "Override a scenario field: name=value, e.g. sensors.laser.timing.period_s=1.6 "
                  "(repeatable)");
  app->add_option("--scenario-out", flags->scenario_out,
                  "Also write the scenario (world, path, sensors) as Protobuf text");
  app->add_option("--svg-with", flags->svg_with,
                  "More scenarios (same floor) whose true paths the SVG also draws");
  command.run = [flags] { return RunSim(*flags); };
  return command;
}

}  // namespace mrslam::cli
