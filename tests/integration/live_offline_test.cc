// Live equals offline: the same CARMEN log through the DDS pipeline (acquisition, line
// extractor, estimator as processes) and through `mrslam slam` (the offline tool, which
// runs the same SlamEstimator class) with the live estimator's options and seed. Arrival
// timing may only change where the Ts prediction steps fall between samples, never which
// samples are fused or in which order, so the two trajectories must agree closely.

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <thread>

#include <google/protobuf/text_format.h>
#include <gtest/gtest.h>

#include "common/config/options_loader.h"
#include "common/dds/conversions.h"
#include "common/dds/participant.h"
#include "common/dds/reactor.h"
#include "common/dds/typed_entities.h"
#include "common/eval/trajectory.h"
#include "common/estimator/estimator_options.pb.h"
#include "services/estimator/estimator_service_options.pb.h"
#include "tests/support/service_processes.h"
#include "tests/support/test_domains.h"

namespace mrslam {
namespace {

using std::chrono::milliseconds;

// Same samples, same order, same random draws: only the split of the motion between
// prediction steps may differ (numerically), so poses agree to millimetres.
constexpr double kMaxPositionDifferenceM = 0.05;
constexpr double kMaxHeadingDifferenceRad = 0.01;
// The deployed estimator fuses a scan's lines as they arrive (ON_ARRIVAL): when, rarely,
// the lines overtake the odometry sample before them, that sample only enters the hold
// (counted as inputs_late_held) and the two runs part ways there. That is the arrival
// timing legitimately changing fusion; the claim tested here is the deterministic one, so
// the live estimator waits for its inputs (WHEN_ORDERED), as `mrslam slam` does.
// A lag window (data time) wide enough that a busy test machine never delivers a sample
// after its stamp was released, even at 10x (0.5 s of data is only 50 ms there). The
// window changes when samples are released, not the order of the calls.
constexpr double kLagS = 2.0;

// The first `seconds` of a CARMEN log, as a new log in `path` (the dataset is read-only).
void WriteLogPrefix(const std::string& source, const std::string& path, double seconds) {
  std::ifstream in(source);
  std::ofstream out(path);
  std::string line;
  double first = -1;
  while (std::getline(in, line)) {
    if (line.rfind("FLASER", 0) == 0 || line.rfind("ODOM", 0) == 0) {
      // ipc_timestamp is the third field from the end.
      std::istringstream fields(line);
      std::vector<std::string> f{std::istream_iterator<std::string>(fields), {}};
      const double stamp = std::stod(f[f.size() - 3]);
      if (first < 0) first = stamp;
      if (stamp - first > seconds) break;
    }
    out << line << "\n";
  }
}

// The live estimator's options, as the deployed config gives them (plus what the test
// sets on the command line of both runs).
EstimatorOptions LiveEstimatorOptions() {
  EstimatorServiceOptions options;
  EXPECT_TRUE(LoadOptionsFile(testing::DeployConfig("estimator"), &options).ok());
  options.mutable_estimator()->set_initial_pose_from_odometry(true);
  return options.estimator();
}

// `mrslam slam` over the same log, with the live estimator's options.
eval::Trajectory RunOffline(const std::string& log_path, const std::string& dir) {
  const std::string config = dir + "/estimator_options.pbtxt";
  {
    std::string text;
    google::protobuf::TextFormat::PrintToString(LiveEstimatorOptions(), &text);
    std::ofstream(config) << "# proto-message: mrslam.EstimatorOptions\n" << text;
  }
  const std::string out = dir + "/offline.txt";
  testing::ChildProcess tool({testing::ServiceBinary("mrslam"), "slam", "--log", log_path,
                              "--config", config, "--odometry-input", "velocity", "--quiet",
                              "--trajectory", out},
                             dir + "/mrslam-slam.log");
  EXPECT_EQ(tool.Wait(milliseconds(120000)), std::optional<int>(0))
      << "mrslam slam failed; see " << dir << "/mrslam-slam.log";
  eval::Trajectory trajectory;
  EXPECT_TRUE(eval::ReadTrajectoryFile(out, &trajectory).ok());
  return trajectory;
}

void ExpectSameTrajectory(const eval::Trajectory& live, const eval::Trajectory& offline) {
  ASSERT_EQ(live.size(), offline.size())
      << "first rows: live " << (live.empty() ? 0.0 : live.front().stamp.seconds()) << ", offline "
      << (offline.empty() ? 0.0 : offline.front().stamp.seconds());
  double worst = 0, worst_heading = 0;
  for (size_t i = 0; i < live.size(); ++i) {
    ASSERT_EQ(live[i].stamp, offline[i].stamp) << "row " << i;
    worst = std::max(worst, (live[i].pose.translation() - offline[i].pose.translation()).norm());
    worst_heading =
        std::max(worst_heading, std::abs(AngleDifference(live[i].pose.theta, offline[i].pose.theta)));
  }
  std::printf("live vs offline: %zu rows, worst position difference %.3g m, heading %.3g rad\n",
              live.size(), worst, worst_heading);
  EXPECT_LT(worst, kMaxPositionDifferenceM);
  EXPECT_LT(worst_heading, kMaxHeadingDifferenceRad);
}

class LiveOfflineTest : public ::testing::TestWithParam<double> {};

TEST_P(LiveOfflineTest, DdsPipelineGivesTheOfflineTrajectory) {
  const double rate = GetParam();
  const int domain = rate > 1 ? testing::kLiveOfflineFastDomain : testing::kLiveOfflineRealTimeDomain;
  const std::string dir = ::testing::TempDir() + "/live_offline_" + std::to_string(domain);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  // 1x replays 40 s of the log; 10x replays 200 s.
  const std::string log = dir + "/mit-csail-prefix.clf";
  WriteLogPrefix(std::string(MRSLAM_DATASETS_DIR) + "/mit-csail.clf", log, rate > 1 ? 200 : 40);

  auto extractor = testing::StartService("mrslam-line-extractor", "line_extractor", domain, dir);
  auto estimator = testing::StartService(
      "mrslam-estimator", "estimator", domain, dir,
      {"--trajectory", dir + "/live.txt", "--set",
       "estimator.scheduler.max_lag_s=" + std::to_string(kLagS), "--set",
       "estimator.initial_pose_from_odometry=true", "--set",
       "estimator.scheduler.measurement_release=WHEN_ORDERED"});
  // Start the replay only once the estimator has matched the extractor's lines writer
  // (its health says so), so that not even the first scan is lost to discovery.
  {
    dds::Participant participant(domain, testing::LoopbackConfig());
    dds::Topic<mrslam_Health> topic(participant, dds::topics::kHealth);
    dds::Reader<mrslam_Health> health(participant, topic, "wheelchair");
    dds::Reactor reactor(participant);
    bool lines_alive = false;
    reactor.OnData(health, [&](const mrslam_Health& m, const dds_sample_info_t&) {
      HealthReport h;
      if (!dds::FromIdl(m, &h).ok() || h.service != "mrslam-estimator") return;
      for (const InputHealth& in : h.inputs) {
        if (in.topic == "mrslam/lines") lines_alive = in.writer_alive;
      }
    });
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (!lines_alive && std::chrono::steady_clock::now() < end) {
      reactor.WaitAndDispatch(Duration::Milliseconds(50));
    }
    ASSERT_TRUE(lines_alive) << "the estimator never saw the line extractor; logs in " << dir;
  }
  auto acquisition = testing::StartService("mrslam-acquisition", "acquisition", domain, dir,
                                           {"carmen:" + log, "--rate", std::to_string(rate)});
  ASSERT_EQ(acquisition->Wait(milliseconds(120000)), std::optional<int>(0));
  estimator->Signal(SIGINT);
  extractor->Signal(SIGINT);
  ASSERT_EQ(estimator->Wait(milliseconds(20000)), std::optional<int>(0));

  eval::Trajectory live;
  ASSERT_TRUE(eval::ReadTrajectoryFile(dir + "/live.txt", &live).ok());
  ExpectSameTrajectory(live, RunOffline(log, dir));
}

INSTANTIATE_TEST_SUITE_P(Rates, LiveOfflineTest, ::testing::Values(1.0, 10.0),
                         [](const auto& info) { return info.param > 1 ? "TenTimes" : "RealTime"; });

}  // namespace
}  // namespace mrslam
