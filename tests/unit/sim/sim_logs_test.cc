// A simulated run written as a CARMEN log and as a recording, and read back by the
// project's readers: what `mrslam sim` writes is what `mrslam slam` will read.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <random>

#include "common/io/carmen_reader.h"
#include "common/io/carmen_writer.h"
#include "common/io/recording.h"
#include "common/sim/simulator.h"

namespace mrslam::sim {
namespace {

namespace fs = std::filesystem;

// CARMEN text keeps poses to 1e-6 and ranges to 1 mm (the simulator's range quantum).
constexpr double kPoseTolerance = 5e-7;
constexpr double kRangeTolerance = 5e-4;

class SimLogsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    Scenario scenario;
    Status status = LoadScenarioFile(
        std::string(MRSLAM_SOURCE_DIR) + "/deploy/scenarios/lshape.pbtxt", &scenario);
    ASSERT_TRUE(status.ok()) << status.message();
    // A short run is enough here.
    scenario.proto.set_max_duration_s(40);
    std::mt19937_64 rng(5);
    ASSERT_TRUE(Simulate(scenario, rng, &run_).ok());
    base_ =
        (fs::temp_directory_path() / ("mrslam_sim_logs_" + std::to_string(::getpid()))).string();
  }
  void TearDown() override {
    fs::remove(base_ + ".clf");
    fs::remove(base_ + ".rec");
  }
  SimulationResult run_;
  std::string base_;
};

TEST_F(SimLogsTest, CarmenLogReadsBackWithTheSameStampsPosesAndRanges) {
  CarmenWriteSummary summary;
  ASSERT_TRUE(
      WriteCarmenLog(base_ + ".clf", run_.odometry, run_.scans, {"sim"}, {}, &summary).ok());
  EXPECT_EQ(summary.skipped_scans + summary.laser_lines, run_.scans.size());
  CarmenLog log;
  Status status = ReadCarmenLog(base_ + ".clf", CarmenReadOptions(), &log);
  ASSERT_TRUE(status.ok()) << status.message();
  EXPECT_TRUE(log.problems.empty());
  ASSERT_EQ(log.odometry.size(), run_.odometry.size());
  for (size_t i = 0; i < log.odometry.size(); ++i) {
    EXPECT_EQ(log.odometry[i].stamp, run_.odometry[i].stamp);
    EXPECT_NEAR(log.odometry[i].odom_from_robot->x, run_.odometry[i].odom_from_robot->x,
                kPoseTolerance);
  }
  ASSERT_EQ(log.scans.size(), summary.laser_lines);
  const size_t offset = summary.skipped_scans;
  for (size_t i = 0; i < log.scans.size(); ++i) {
    const LaserScan& expected = run_.scans[i + offset];
    EXPECT_EQ(log.scans[i].stamp, expected.stamp);
    ASSERT_EQ(log.scans[i].ranges.size(), 361u);
    EXPECT_NEAR(log.scans[i].angle_increment, expected.angle_increment, 1e-12);
    for (size_t b = 0; b < 361; ++b) {
      const bool no_return = expected.ranges[b] >= expected.range_max;
      if (no_return) {
        EXPECT_GE(log.scans[i].ranges[b], log.scans[i].range_max);
      } else {
        EXPECT_NEAR(log.scans[i].ranges[b], expected.ranges[b], kRangeTolerance);
      }
    }
  }
}

TEST_F(SimLogsTest, RecordingKeepsEverySampleIncludingTheGyro) {
  std::unique_ptr<RecordingWriter> writer;
  ASSERT_TRUE(RecordingWriter::Open(base_ + ".rec", io::RecordingHeader(), &writer).ok());
  for (const auto& s : run_.odometry) ASSERT_TRUE(writer->Write(MakeRecordedSample(s)).ok());
  for (const auto& s : run_.gyro) ASSERT_TRUE(writer->Write(MakeRecordedSample(s)).ok());
  for (const auto& s : run_.scans) ASSERT_TRUE(writer->Write(MakeRecordedSample(s)).ok());
  ASSERT_TRUE(writer->Close().ok());
  Recording recording;
  ASSERT_TRUE(ReadRecordingFile(base_ + ".rec", &recording).ok());
  EXPECT_TRUE(recording.damage.empty());
  ASSERT_EQ(recording.samples.size(), run_.odometry.size() + run_.gyro.size() + run_.scans.size());
  const auto& gyro = std::get<YawRateSample>(recording.samples[run_.odometry.size()].payload);
  EXPECT_EQ(gyro.stamp, run_.gyro.front().stamp);
  EXPECT_EQ(gyro.yaw_rate, run_.gyro.front().yaw_rate);
  const auto& scan = std::get<LaserScan>(recording.samples.back().payload);
  EXPECT_EQ(scan.ranges, run_.scans.back().ranges) << "binary: ranges exactly";
}

}  // namespace
}  // namespace mrslam::sim
