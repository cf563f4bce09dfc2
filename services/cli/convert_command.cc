// `mrslam convert --in IN --out OUT`: between CARMEN text logs (.clf, .log) and the
// project's recording format (.rec), chosen by the file extensions. What does not fit the
// output is said, never silently dropped: CARMEN has no gyro, line, pose or map message, so
// a recording's gyro samples (and those other records) are left out of a CARMEN output and
// counted; damaged records of a recording are reported with their byte offsets. A .rec to
// .rec conversion salvages a damaged recording (intact records only).

#include <algorithm>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "common/io/carmen_reader.h"
#include "common/io/carmen_writer.h"
#include "common/io/recording.h"
#include "services/cli/commands.h"
#include "services/common/number_flag.h"

namespace mrslam::cli {
namespace {

struct ConvertFlags {
  std::string in;
  std::string out;
  double reorder_window_s = 2.0;
};

enum class Format { kUnknown, kCarmen, kRecording };

Format FormatOf(const std::string& path) {
  auto ends = [&path](const std::string& suffix) {
    return path.size() >= suffix.size() &&
           path.compare(path.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  if (ends(".clf") || ends(".log")) return Format::kCarmen;
  if (ends(".rec")) return Format::kRecording;
  return Format::kUnknown;
}

// The samples in between, each stream in time order.
struct Samples {
  std::vector<OdometrySample> odometry;
  std::vector<YawRateSample> gyro;
  std::vector<LaserScan> scans;
  std::vector<RecordedSample> other;  // lines, poses, maps (recordings only)
  std::string source;
};

Status ReadInput(const ConvertFlags& flags, Format format, Samples* samples) {
  samples->source = flags.in;
  if (format == Format::kCarmen) {
    CarmenReadOptions options;
    options.reorder_window = Duration::Seconds(flags.reorder_window_s);
    CarmenLog log;
    Status status = ReadCarmenLog(flags.in, options, &log);
    PrintCarmenSummary(flags.in, log, std::cerr);
    if (!status.ok()) return status;
    samples->odometry = std::move(log.odometry);
    samples->scans = std::move(log.scans);
    if (log.odometry_from_laser_lines) {
      std::cerr << "mrslam convert: no ODOM lines; odometry taken from the laser lines\n";
    }
    return Status::Ok();
  }
  Recording recording;
  Status status = ReadRecordingFile(flags.in, &recording);
  if (!status.ok()) return status;
  for (const RecordingDamage& damage : recording.damage) {
    std::cerr << "mrslam convert: " << flags.in << ": " << DescribeDamage(damage) << "\n";
  }
  if (recording.duplicates > 0 || recording.reordered > 0) {
    std::cerr << "mrslam convert: " << flags.in << ": " << recording.duplicates
              << " frame(s) written twice (kept once), " << recording.reordered
              << " sample(s) out of stamp order on their topic\n";
  }
  if (!recording.header.source().empty()) samples->source = recording.header.source();
  for (RecordedSample& s : recording.samples) {
    if (auto* odometry = std::get_if<OdometrySample>(&s.payload)) {
      samples->odometry.push_back(std::move(*odometry));
    } else if (auto* gyro = std::get_if<YawRateSample>(&s.payload)) {
      samples->gyro.push_back(*gyro);
    } else if (auto* scan = std::get_if<LaserScan>(&s.payload)) {
      samples->scans.push_back(std::move(*scan));
    } else {
      samples->other.push_back(std::move(s));
    }
  }
  return Status::Ok();
}

Status WriteRecordingOutput(const std::string& path, const Samples& samples) {
  io::RecordingHeader header;
  header.set_created_by(std::string("mrslam convert ") + MRSLAM_VERSION);
  header.set_source(samples.source);
  std::unique_ptr<RecordingWriter> writer;
  Status status = RecordingWriter::Open(path, header, &writer);
  if (!status.ok()) return status;
  // Merged by stamp; at equal stamps inputs before measurements, as in the input order.
  std::vector<RecordedSample> all;
  for (const OdometrySample& s : samples.odometry) all.push_back(MakeRecordedSample(s));
  for (const YawRateSample& s : samples.gyro) all.push_back(MakeRecordedSample(s));
  for (const LaserScan& s : samples.scans) all.push_back(MakeRecordedSample(s));
  for (const RecordedSample& s : samples.other) all.push_back(s);
  std::stable_sort(all.begin(), all.end(), [](const RecordedSample& a, const RecordedSample& b) {
    return a.stamp() < b.stamp();
  });
  for (const RecordedSample& s : all) {
    status = writer->Write(s);
    if (!status.ok()) return status;
  }
  return writer->Close();
}

int RunConvert(const ConvertFlags& flags) {
  const Format in_format = FormatOf(flags.in);
  const Format out_format = FormatOf(flags.out);
  if (in_format == Format::kUnknown || out_format == Format::kUnknown) {
    std::cerr << "mrslam convert: files must end in .clf or .log (CARMEN) or .rec (recording)\n";
    return 2;
  }
  Samples samples;
  if (Status s = ReadInput(flags, in_format, &samples); !s.ok()) {
    std::cerr << "mrslam convert: " << s.message() << "\n";
    return 1;
  }
  if (out_format == Format::kRecording) {
    if (Status s = WriteRecordingOutput(flags.out, samples); !s.ok()) {
      std::cerr << "mrslam convert: " << s.message() << "\n";
      return 1;
    }
  } else {
    const std::vector<std::string> comments = {"mrslam convert from " + samples.source};
    CarmenWriteSummary summary;
    if (Status s =
            WriteCarmenLog(flags.out, samples.odometry, samples.scans, comments, {}, &summary);
        !s.ok()) {
      std::cerr << "mrslam convert: " << s.message() << "\n";
      return 1;
    }
    if (!samples.gyro.empty()) {
      std::cerr << "mrslam convert: " << samples.gyro.size()
                << " gyro samples left out (CARMEN has no gyro message)\n";
    }
    if (!samples.other.empty()) {
      std::cerr << "mrslam convert: " << samples.other.size()
                << " line, pose or map records left out (no CARMEN message for them)\n";
    }
    if (summary.skipped_odometry > 0 || summary.skipped_scans > 0) {
      std::cerr << "mrslam convert: left out " << summary.skipped_odometry
                << " odometry samples without an integrated pose and " << summary.skipped_scans
                << " scans before the first odometry pose\n";
    }
  }
  std::cerr << "mrslam convert: " << flags.in << " -> " << flags.out << ": "
            << samples.odometry.size() << " odometry, " << samples.gyro.size() << " gyro, "
            << samples.scans.size() << " scans\n";
  return 0;
}

}  // namespace

Command AddConvertCommand(CLI::App& tool) {
  auto flags = std::make_shared<ConvertFlags>();
  Command command;
  command.app = tool.add_subcommand(
      "convert", "Convert between CARMEN logs (.clf, .log) and recordings (.rec)");
  CLI::App* app = command.app;
  app->add_option("--in", flags->in, "Input log (.clf, .log or .rec)")
      ->required()
      ->check(CLI::ExistingFile);
  app->add_option("--out", flags->out, "Output log (.clf, .log or .rec)")->required();
  app->add_option("--reorder-window", flags->reorder_window_s,
                  "CARMEN input: sort records within this much data time, s")
      ->check(NumberWithin(NumberLimits::Between(0.0, 3600.0)));
  command.run = [flags] { return RunConvert(*flags); };
  return command;
}

}  // namespace mrslam::cli
