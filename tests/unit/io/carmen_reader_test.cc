#include "common/io/carmen_reader.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/datasets.h"

namespace mrslam {
namespace {

constexpr double kTolerance = 1e-12;
constexpr float kRangeTolerance = 1e-6f;

// A FLASER line with `n` readings of `range`, odometry pose (1, 2, 0.5) and the stamp.
std::string Flaser(int n, const std::string& stamp, const std::string& range = "1.5") {
  std::string line = "FLASER " + std::to_string(n);
  for (int i = 0; i < n; ++i) line += " " + range;
  return line + " 1 2 0.5 1 2 0.5 " + stamp + " host " + stamp + "\n";
}

std::string Odom(const std::string& stamp, const std::string& x = "0.1") {
  return "ODOM " + x + " 0.2 0.3 0 0 0 " + stamp + " host " + stamp + "\n";
}

class CarmenReaderTest : public ::testing::Test {
 protected:
  // Reads every record of `text`.
  void Read(const std::string& text, CarmenReadOptions options = CarmenReadOptions()) {
    stream_.str(text);
    reader_ = std::make_unique<CarmenReader>(&stream_, options);
    records_.clear();
    CarmenRecord record;
    while (reader_->Next(&record)) records_.push_back(record);
  }
  std::vector<LogProblem> ProblemsOfKind(LogProblemKind kind) const {
    std::vector<LogProblem> out;
    for (const LogProblem& p : reader_->problems().stored()) {
      if (p.kind == kind) out.push_back(p);
    }
    return out;
  }
  Time StampOf(const CarmenRecord& r) const {
    return r.type == CarmenRecord::Type::kLaser ? r.scan.stamp : r.odometry.stamp;
  }

  std::istringstream stream_;
  std::unique_ptr<CarmenReader> reader_;
  std::vector<CarmenRecord> records_;
};

TEST_F(CarmenReaderTest, ParsesFlaserWithExactStampAndGeometry) {
  Read("# a comment\n" + Flaser(181, "1082399386.623221"));
  ASSERT_EQ(records_.size(), 1u);
  const CarmenRecord& r = records_[0];
  ASSERT_EQ(r.type, CarmenRecord::Type::kLaser);
  EXPECT_EQ(r.line, 2u);
  EXPECT_EQ(r.scan.stamp.ns(), 1082399386623221000LL);
  ASSERT_EQ(r.scan.ranges.size(), 181u);
  EXPECT_NEAR(r.scan.ranges[7], 1.5f, kRangeTolerance);
  EXPECT_NEAR(r.scan.angle_min, -kPi / 2.0, kTolerance);
  EXPECT_NEAR(r.scan.angle_min + 180 * r.scan.angle_increment, kPi / 2.0, kTolerance);
  EXPECT_NEAR(r.scan_odometry.x, 1.0, kTolerance);
  EXPECT_NEAR(r.scan_odometry.theta, 0.5, kTolerance);
  EXPECT_EQ(reader_->stats().comment_lines, 1u);
  EXPECT_EQ(reader_->problems().total(), 0u);
}

TEST_F(CarmenReaderTest, ParsesOdometryPose) {
  Read(Odom("5.000001", "-3.25"));
  ASSERT_EQ(records_.size(), 1u);
  ASSERT_EQ(records_[0].type, CarmenRecord::Type::kOdometry);
  ASSERT_TRUE(records_[0].odometry.odom_from_robot.has_value());
  EXPECT_NEAR(records_[0].odometry.odom_from_robot->x, -3.25, kTolerance);
  EXPECT_EQ(records_[0].odometry.stamp.ns(), 5000001000LL);
}

TEST_F(CarmenReaderTest, ParsesRobotLaserGeometryAndMounting) {
  // 3 readings, 0 remissions, laser 0.1 m ahead of the robot at (2, 1, pi/2).
  Read(
      "ROBOTLASER1 0 -1.0 2.0 1.0 30.0 0.01 0 3 1.0 2.0 3.0 0 2.0 1.1 1.5707963267948966 2.0 "
      "1.0 1.5707963267948966 0 0 0 0 0 7.5 host 7.5\n");
  ASSERT_EQ(records_.size(), 1u) << reader_->problems().total();
  const LaserScan& scan = records_[0].scan;
  EXPECT_NEAR(scan.angle_min, -1.0, kTolerance);
  EXPECT_NEAR(scan.angle_increment, 1.0, kTolerance);
  EXPECT_NEAR(scan.range_max, 30.0, kTolerance);
  EXPECT_NEAR(scan.robot_from_laser.x, 0.1, 1e-9);
  EXPECT_NEAR(scan.robot_from_laser.y, 0.0, 1e-9);
  EXPECT_NEAR(scan.robot_from_laser.theta, 0.0, 1e-9);
  EXPECT_NEAR(records_[0].scan_odometry.x, 2.0, kTolerance);
}

TEST_F(CarmenReaderTest, PutsAClockwiseRobotLaserIntoBearingOrder) {
  // Beams from +1 rad down in steps of -1 rad (a laser mounted upside down): the same
  // readings at the same bearings, counter-clockwise.
  Read(
      "ROBOTLASER1 0 1.0 2.0 -1.0 30.0 0.01 0 3 1.0 2.0 3.0 0 0 0 0 0 0 0 0 0 0 0 0 7.5 host "
      "7.5\n");
  ASSERT_EQ(records_.size(), 1u) << reader_->problems().total();
  const LaserScan& scan = records_[0].scan;
  EXPECT_NEAR(scan.angle_min, -1.0, kTolerance);
  EXPECT_NEAR(scan.angle_increment, 1.0, kTolerance);
  EXPECT_EQ(scan.ranges, (std::vector<float>{3.0f, 2.0f, 1.0f}));
}

TEST_F(CarmenReaderTest, ReportsWrongFieldCountAndKeepsTheOtherLines) {
  std::string bad = Flaser(10, "2.0");
  bad.replace(bad.find(" 1.5"), 4, "");  // one reading missing
  Read(Flaser(10, "1.0") + bad + Odom("2.5") + "ODOM 1 2 3 4\n" + Flaser(10, "3.0"));
  EXPECT_EQ(records_.size(), 3u);
  const auto problems = ProblemsOfKind(LogProblemKind::kWrongFieldCount);
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_EQ(problems[0].line, 2u);
  EXPECT_EQ(problems[1].line, 4u);
  EXPECT_EQ(reader_->problems().count(LogProblemKind::kWrongFieldCount), 2u);
}

TEST_F(CarmenReaderTest, ReportsNonNumbersInReadingsPosesCountsAndStamps) {
  Read(Flaser(5, "1.0", "abc") + Flaser(5, "2.0", "1.5.2") + Flaser(5, "3.0x") +
       "FLASER five 1 2 3 4 5 0 0 0 0 0 0 4.0 host 4.0\n" + Odom("5.0", "zero") + Flaser(5, "6.0"));
  EXPECT_EQ(records_.size(), 1u);
  const auto problems = ProblemsOfKind(LogProblemKind::kNotANumber);
  ASSERT_EQ(problems.size(), 5u);
  for (size_t i = 0; i < problems.size(); ++i) EXPECT_EQ(problems[i].line, i + 1);
}

TEST_F(CarmenReaderTest, KeepsNanAndInfRangesAsNoReturnsAndReportsThem) {
  std::string line = Flaser(6, "1.0");
  line.replace(line.find(" 1.5"), 4, " nan");
  line.replace(line.find(" 1.5"), 4, " inf");
  Read(line);
  ASSERT_EQ(records_.size(), 1u);
  EXPECT_TRUE(std::isnan(records_[0].scan.ranges[0]));
  EXPECT_TRUE(std::isinf(records_[0].scan.ranges[1]));
  const auto problems = ProblemsOfKind(LogProblemKind::kNonFiniteRange);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].line, 1u);
  EXPECT_NE(problems[0].detail.find("2 of 6"), std::string::npos) << problems[0].detail;
}

TEST_F(CarmenReaderTest, KeepsImpossibleRangesAsNoReturnsAndReportsThem) {
  std::string line = Flaser(6, "1.0");
  line.replace(line.find(" 1.5"), 4, " -5.0");
  line.replace(line.find(" 1.5"), 4, " 1e39");    // beyond a float
  line.replace(line.find(" 1.5"), 4, " 1e-400");  // beyond a double: the scan is kept
  line.replace(line.find(" 1.5"), 4, " 1e999");
  Read(line);
  ASSERT_EQ(records_.size(), 1u);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(std::isnan(records_[0].scan.ranges[i])) << i;
  EXPECT_FLOAT_EQ(records_[0].scan.ranges[4], 1.5f);
  const auto problems = ProblemsOfKind(LogProblemKind::kImpossibleRange);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].detail.find("4 of 6"), std::string::npos) << problems[0].detail;
  EXPECT_TRUE(ProblemsOfKind(LogProblemKind::kNotANumber).empty());
}

TEST_F(CarmenReaderTest, GarbageBytesAreShownEscapedNeverRaw) {
  // A terminal escape sequence (ESC [ 2 J clears the screen) and a byte of binary garbage.
  Read("\x1b[2J\xff 1 2 3\n" + Flaser(3, "1.0", "1\x1b[31m"));
  ASSERT_EQ(reader_->problems().stored().size(), 2u);
  for (const LogProblem& p : reader_->problems().stored()) {
    EXPECT_EQ(p.detail.find('\x1b'), std::string::npos) << p.detail;
    EXPECT_EQ(p.detail.find('\xff'), std::string::npos) << p.detail;
  }
  EXPECT_NE(reader_->problems().stored()[0].detail.find("\\x1b[2J\\xff"), std::string::npos)
      << reader_->problems().stored()[0].detail;
}

TEST_F(CarmenReaderTest, ReportsTruncatedLastLine) {
  std::string cut = Flaser(50, "2.0");
  cut.resize(cut.size() / 2);  // cut in the middle of the readings, no end of line
  Read(Flaser(50, "1.0") + cut);
  EXPECT_EQ(records_.size(), 1u);
  const auto problems = ProblemsOfKind(LogProblemKind::kTruncatedLastLine);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].line, 2u);
  EXPECT_EQ(reader_->problems().total(), 1u);
}

TEST_F(CarmenReaderTest, AcceptsACompleteLastLineWithoutEndOfLine) {
  std::string last = Flaser(5, "2.0");
  last.pop_back();
  Read(Flaser(5, "1.0") + last);
  EXPECT_EQ(records_.size(), 2u);
  EXPECT_EQ(reader_->problems().total(), 0u);
}

TEST_F(CarmenReaderTest, SkipsAndCountsUnknownMessageTypes) {
  Read("PARAM robot_width 0.5\n" + Flaser(5, "1.0") + "RAWLASER1 1 2 3\n\n");
  EXPECT_EQ(records_.size(), 1u);
  const auto problems = ProblemsOfKind(LogProblemKind::kUnknownMessageType);
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_EQ(problems[0].line, 1u);
  EXPECT_EQ(problems[1].line, 3u);
  EXPECT_EQ(reader_->stats().blank_lines, 1u);
}

TEST_F(CarmenReaderTest, RejectsNonFinitePosesAndImpossibleBeamCounts) {
  Read(Odom("1.0", "nan") + "FLASER -3 0 0 0 0 0 0 2.0 host 2.0\n" + Flaser(3, "3.0"));
  EXPECT_EQ(records_.size(), 1u);
  EXPECT_EQ(reader_->problems().count(LogProblemKind::kBadValue), 2u);
}

TEST_F(CarmenReaderTest, SortsBackwardStampsWithinTheWindowAndReportsThem) {
  Read(Flaser(3, "1.0") + Flaser(3, "1.3") + Flaser(3, "1.1") + Odom("1.05") + Flaser(3, "1.2") +
       Flaser(3, "1.4"));
  ASSERT_EQ(records_.size(), 6u);
  for (size_t i = 1; i < records_.size(); ++i) {
    EXPECT_LE(StampOf(records_[i - 1]), StampOf(records_[i])) << i;
  }
  EXPECT_EQ(reader_->stats().laser_backward_steps, 1u);  // 1.1 after 1.3
  const auto problems = ProblemsOfKind(LogProblemKind::kStampBackwards);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].line, 3u);
  EXPECT_EQ(reader_->stats().reordered, 3u);  // 1.1, 1.05 and 1.2 go before 1.3
  EXPECT_EQ(reader_->stats().dropped_late, 0u);
  // Scan seq numbers follow the order given out.
  EXPECT_EQ(records_[1].type, CarmenRecord::Type::kOdometry);
  EXPECT_EQ(records_[2].scan.seq, 1u);
}

TEST_F(CarmenReaderTest, DropsAndReportsRecordsLaterThanTheWindow) {
  CarmenReadOptions options;
  options.reorder_window = Duration::Milliseconds(500);
  Read(Flaser(3, "1.0") + Flaser(3, "2.0") + Flaser(3, "3.0") + Flaser(3, "1.5") + Flaser(3, "3.2"),
       options);
  ASSERT_EQ(records_.size(), 4u);
  EXPECT_EQ(reader_->stats().dropped_late, 1u);
  const auto problems = ProblemsOfKind(LogProblemKind::kLateSampleDropped);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].line, 4u);
}

TEST_F(CarmenReaderTest, AStreamWhoseClockRunsBehindByMoreThanTheWindowLosesNothing) {
  // ODOM stamped by a clock 3 s behind the laser's, lines written as they arrived.
  CarmenReadOptions options;
  options.reorder_window = Duration::Milliseconds(500);
  std::string text;
  for (int k = 0; k < 20; ++k) {
    const std::string t = std::to_string(10.0 + 0.2 * k);
    const std::string behind = std::to_string(7.0 + 0.2 * k);
    text += Flaser(3, t) + Odom(behind);
  }
  text += Odom("7.5");  // late within the ODOM stream itself: dropped, as always
  Read(text, options);
  EXPECT_EQ(reader_->stats().dropped_late, 1u);
  std::optional<Time> previous_laser, previous_odometry;
  size_t scans = 0, odometry = 0;
  for (const CarmenRecord& r : records_) {
    const bool laser = r.type == CarmenRecord::Type::kLaser;
    std::optional<Time>& previous = laser ? previous_laser : previous_odometry;
    if (previous) {
      EXPECT_LE(*previous, StampOf(r));
    }
    previous = StampOf(r);
    ++(laser ? scans : odometry);
  }
  EXPECT_EQ(scans, 20u);
  EXPECT_EQ(odometry, 20u);
  const auto problems = ProblemsOfKind(LogProblemKind::kLateSampleDropped);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].detail.find("before the last odometry record"), std::string::npos)
      << problems[0].detail;
}

TEST_F(CarmenReaderTest, AStreamBehindTheOtherKeepsItsWholeWindowToSortIn) {
  // The laser's stamps step back by 0.3 s (as intel's do by up to 0.9 s) while the ODOM
  // stream's clock runs 3 s ahead: within the laser stream's own window, nothing is late.
  CarmenReadOptions options;
  options.reorder_window = Duration::Milliseconds(500);
  std::string text;
  for (int k = 0; k < 20; ++k) {
    const double t = 10.0 + 0.2 * k - (k == 10 ? 0.5 : 0.0);  // 11.5 after 11.8
    text += Flaser(3, std::to_string(t)) + Odom(std::to_string(13.0 + 0.2 * k));
  }
  Read(text, options);
  EXPECT_EQ(reader_->stats().dropped_late, 0u);
  EXPECT_EQ(records_.size(), 40u);
  std::optional<Time> previous_laser;
  for (const CarmenRecord& r : records_) {
    if (r.type != CarmenRecord::Type::kLaser) continue;
    if (previous_laser) {
      EXPECT_LE(*previous_laser, StampOf(r));
    }
    previous_laser = StampOf(r);
  }
}

TEST_F(CarmenReaderTest, TakesFlaserMountingFromTheHeaderComment) {
  Read(
      "# static laser tf in bag (base_link->laser): [((0, 1211, 520329000, 'base_link'), "
      "'laser', (0.04, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0))]\n" +
      Flaser(3, "1.0"));
  ASSERT_EQ(records_.size(), 1u);
  EXPECT_NEAR(records_[0].scan.robot_from_laser.x, 0.04, kTolerance);
  EXPECT_EQ(reader_->stats().flaser_mounting_source, "header line 1");
}

TEST_F(CarmenReaderTest, OptionMountingOverridesTheHeader) {
  CarmenReadOptions options;
  options.flaser_robot_from_laser = Pose2D(0.2, 0.0, 0.0);
  Read("# static laser tf 'laser', (0.04, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0)\n" + Flaser(3, "1.0"),
       options);
  ASSERT_EQ(records_.size(), 1u);
  EXPECT_NEAR(records_[0].scan.robot_from_laser.x, 0.2, kTolerance);
}

TEST_F(CarmenReaderTest, StoresAtMostTheConfiguredProblemsButCountsAll) {
  CarmenReadOptions options;
  options.max_stored_problems = 2;
  Read("X\nY\nZ\nW\n", options);
  EXPECT_EQ(reader_->problems().stored().size(), 2u);
  EXPECT_EQ(reader_->problems().count(LogProblemKind::kUnknownMessageType), 4u);
}

class ReadCarmenLogTest : public ::testing::Test {
 protected:
  std::string WriteTemp(const std::string& name, const std::string& text) {
    const std::string path = ::testing::TempDir() + "/" + name;
    std::ofstream(path) << text;
    return path;
  }
};

TEST_F(ReadCarmenLogTest, TakesOdometryFromLaserLinesWhenThereIsNoOdom) {
  const std::string path = WriteTemp("no_odom.clf", Flaser(4, "1.0") + Flaser(4, "2.0"));
  CarmenLog log;
  ASSERT_TRUE(ReadCarmenLog(path, CarmenReadOptions(), &log).ok());
  ASSERT_EQ(log.scans.size(), 2u);
  ASSERT_EQ(log.odometry.size(), 2u);
  EXPECT_TRUE(log.odometry_from_laser_lines);
  EXPECT_EQ(log.odometry[1].stamp, log.scans[1].stamp);
  ASSERT_TRUE(log.odometry[1].odom_from_robot.has_value());
  EXPECT_NEAR(log.odometry[1].odom_from_robot->y, 2.0, kTolerance);
  ASSERT_EQ(log.scan_odometry.size(), 2u);
}

TEST_F(ReadCarmenLogTest, PrefersOdomLinesAndPrintsASummary) {
  const std::string path =
      WriteTemp("with_odom.clf", Odom("0.5") + Flaser(4, "1.0") + "BOGUS 1\n" + Odom("1.5"));
  CarmenLog log;
  ASSERT_TRUE(ReadCarmenLog(path, CarmenReadOptions(), &log).ok());
  EXPECT_EQ(log.odometry.size(), 2u);
  EXPECT_FALSE(log.odometry_from_laser_lines);
  std::ostringstream summary;
  PrintCarmenSummary(path, log, summary);
  EXPECT_NE(summary.str().find("unknown message type (skipped): 1 (line 3"), std::string::npos)
      << summary.str();
}

TEST_F(ReadCarmenLogTest, FailsOnMissingFileAndOnAFileWithoutRecords) {
  CarmenLog log;
  EXPECT_FALSE(ReadCarmenLog("/nonexistent/x.clf", CarmenReadOptions(), &log).ok());
  const std::string path = WriteTemp("garbage.clf", "hello world\n");
  const Status status = ReadCarmenLog(path, CarmenReadOptions(), &log);
  EXPECT_FALSE(status.ok());
  EXPECT_EQ(log.problem_counts[static_cast<int>(LogProblemKind::kUnknownMessageType)], 1u);
}

// The datasets README table: scans and ODOM lines of each real log.
struct RealLog {
  const char* file;
  size_t scans;
  size_t odom_lines;
  size_t beams;
  uint64_t laser_backward_steps;
};

class RealLogTest : public ::testing::TestWithParam<RealLog> {};

TEST_P(RealLogTest, ReadsTheCountsOfTheDatasetsTableInTimeOrder) {
  const RealLog& expected = GetParam();
  MRSLAM_REQUIRE_DATASET(expected.file);
  CarmenLog log;
  const std::string path = testing_support::DatasetPath(expected.file);
  const Status status = ReadCarmenLog(path, CarmenReadOptions(), &log);
  ASSERT_TRUE(status.ok()) << status.message();
  EXPECT_EQ(log.scans.size(), expected.scans);
  EXPECT_EQ(log.stats.odometry_lines, expected.odom_lines);
  EXPECT_EQ(log.stats.laser_backward_steps, expected.laser_backward_steps);
  EXPECT_EQ(log.stats.dropped_late, 0u);
  EXPECT_EQ(log.scan_odometry.size(), log.scans.size());
  EXPECT_EQ(log.odometry.size(), expected.odom_lines > 0 ? expected.odom_lines : expected.scans);
  ASSERT_FALSE(log.scans.empty());
  EXPECT_EQ(log.scans[0].ranges.size(), expected.beams);
  for (size_t i = 1; i < log.scans.size(); ++i) {
    ASSERT_LE(log.scans[i - 1].stamp, log.scans[i].stamp) << "scan " << i;
  }
  for (size_t i = 1; i < log.odometry.size(); ++i) {
    ASSERT_LE(log.odometry[i - 1].stamp, log.odometry[i].stamp) << "odometry " << i;
  }
  // The only problems of these logs are intel's reordered stamps.
  uint64_t other_problems = 0;
  for (int k = 0; k < kNumLogProblemKinds; ++k) {
    if (static_cast<LogProblemKind>(k) != LogProblemKind::kStampBackwards) {
      other_problems += log.problem_counts[k];
    }
  }
  EXPECT_EQ(other_problems, 0u);
}

INSTANTIATE_TEST_SUITE_P(DatasetsReadme, RealLogTest,
                         ::testing::Values(RealLog{"intel.clf", 13631, 26915, 180, 631},
                                           RealLog{"fr079.clf", 4934, 8951, 360, 0},
                                           RealLog{"mit-csail.clf", 1988, 0, 361, 0}),
                         [](const ::testing::TestParamInfo<RealLog>& info) {
                           std::string name = info.param.file;
                           return name.substr(0, name.find_first_of(".-"));
                         });

TEST(RealLogMountingTest, Fr079LaserIsFourCentimetresAhead) {
  MRSLAM_REQUIRE_DATASET("fr079.clf");
  CarmenLog log;
  ASSERT_TRUE(
      ReadCarmenLog(testing_support::DatasetPath("fr079.clf"), CarmenReadOptions(), &log).ok());
  ASSERT_FALSE(log.scans.empty());
  EXPECT_NEAR(log.scans[0].robot_from_laser.x, 0.04, kTolerance);
}

}  // namespace
}  // namespace mrslam
