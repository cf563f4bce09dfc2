// The tools and services refuse bad numbers and bad options at start, with the message
// the options' own limits give, and exit non-zero without doing anything.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/service_processes.h"
#include "tests/support/datasets.h"

namespace mrslam {
namespace {

using std::chrono::milliseconds;
using ::testing::HasSubstr;

struct Outcome {
  std::optional<int> exit_code;
  std::string output;
};

Outcome Start(const std::vector<std::string>& argv) {
  // ctest runs each test in a process of its own, side by side: a counter alone would give
  // two of them the same file.
  static int n = 0;
  const std::string log = ::testing::TempDir() + "/command_line_test." +
                          ::testing::UnitTest::GetInstance()->current_test_info()->name() +
                          "." + std::to_string(n++);
  testing::ChildProcess process(argv, log);
  Outcome run;
  run.exit_code = process.Wait(milliseconds(30000));
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  run.output = text.str();
  return run;
}

std::string Log() { return testing_support::DatasetPath("mit-csail.clf"); }

TEST(CommandLineTest, NumericFlagsObeyTheLimitsOfTheFieldsTheySet) {
  MRSLAM_REQUIRE_DATASET("mit-csail.clf");
  const std::string mrslam = testing::ServiceBinary("mrslam");
  const std::string out = ::testing::TempDir() + "/command_line_test.txt";
  std::ofstream(out) << "0 0 0 0\n";
  for (const char* bad : {"nan", "0", "1e-9", "inf", "0.1s"}) {
    const Outcome run =
        Start({mrslam, "slam", "--log", Log(), "--period", bad, "--trajectory", out});
    EXPECT_NE(run.exit_code, std::optional<int>(0)) << bad;
    EXPECT_THAT(run.output, HasSubstr("--period")) << bad << ": " << run.output;
  }
  Outcome run = Start({mrslam, "slam", "--log", Log(), "--period", "nan", "--trajectory", out});
  EXPECT_THAT(run.output, HasSubstr("nan is not a finite number"));
  run = Start({mrslam, "slam", "--log", Log(), "--period", "1e-9", "--trajectory", out});
  EXPECT_THAT(run.output, HasSubstr("is below the minimum 0.001"));
  run = Start({mrslam, "holds", "--log", Log(), "--period", "nan"});
  EXPECT_NE(run.exit_code, std::optional<int>(0));
  EXPECT_THAT(run.output, HasSubstr("nan is not a finite number"));
  run = Start({mrslam, "eval", "--trajectory", out, "--relations", Log(), "--max-gap", "nan"});
  EXPECT_NE(run.exit_code, std::optional<int>(0));
  EXPECT_THAT(run.output, HasSubstr("nan is not a finite number"));
  run = Start({testing::ServiceBinary("mrslam-acquisition"), "--rate", "nan"});
  EXPECT_NE(run.exit_code, std::optional<int>(0));
  EXPECT_THAT(run.output, HasSubstr("nan is not a finite number"));
}

TEST(CommandLineTest, ARobotIdLongerThanTheTopicsKeyIsRefusedNamingTheLimit) {
  const std::string id(32, 'w');
  const Outcome run =
      Start({testing::ServiceBinary("mrslam-estimator"), "--config",
             testing::DeployConfig("estimator"), "--set", "dds.robot_id=\"" + id + "\""});
  EXPECT_EQ(run.exit_code, std::optional<int>(2));
  EXPECT_THAT(run.output, HasSubstr("dds.robot_id"));
  EXPECT_THAT(run.output, HasSubstr("is 32 characters, above the maximum length 31"));
}

TEST(CommandLineTest, APlotWithNothingToDrawIsAnErrorAndWritesNoFile) {
  const std::string mrslam = testing::ServiceBinary("mrslam");
  const std::string svg = ::testing::TempDir() + "/command_line_test_empty.svg";
  const std::string empty_map = ::testing::TempDir() + "/command_line_test_empty_map.txt";
  std::ofstream(empty_map) << "# no lines\n";
  std::filesystem::remove(svg);
  Outcome run = Start({mrslam, "plot", "--out", svg});
  EXPECT_NE(run.exit_code, std::optional<int>(0));
  EXPECT_THAT(run.output, HasSubstr("nothing to draw"));
  run = Start({mrslam, "plot", "--map", empty_map, "--out", svg});
  EXPECT_NE(run.exit_code, std::optional<int>(0));
  EXPECT_FALSE(std::filesystem::exists(svg));
}

// `mrslam sim --svg` draws through the one SVG writer: the floor's kinds and the true path
// in the legend, one polyline for the path.
TEST(CommandLineTest, SimDrawsTheFloorAndTheTruePathThroughThePlotLibrary) {
  const std::string dir = ::testing::TempDir() + "/command_line_test_sim";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const Outcome run = Start({testing::ServiceBinary("mrslam"), "sim", "--scenario", "loop",
                             "--out", dir + "/loop.rec", "--svg", dir + "/floor.svg"});
  ASSERT_EQ(run.exit_code, std::optional<int>(0)) << run.output;
  std::ifstream in(dir + "/floor.svg");
  std::stringstream text;
  text << in.rdbuf();
  const std::string svg = text.str();
  EXPECT_THAT(svg, HasSubstr("simulated floor and true paths"));
  EXPECT_THAT(svg, HasSubstr(">walls<"));
  EXPECT_THAT(svg, HasSubstr(">loop<"));
  EXPECT_THAT(svg, HasSubstr("<polyline"));
}

}  // namespace
}  // namespace mrslam
