// The other process of the two-process DDS tests: publishes odometry samples on its own
// domain, as a sensor would, and can be told to stop, hang or offer an incompatible QoS.

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include "common/dds/conversions.h"
#include "common/dds/participant.h"
#include "common/dds/qos_profiles.h"
#include "common/dds/typed_entities.h"

int main(int argc, char** argv) {
  CLI::App app{"DDS test peer: publishes mrslam/odometry"};
  int domain = 0;
  std::string config;
  int count = 10;
  int period_ms = 10;
  int linger_ms = 0;
  int deadline_ms = 0;
  int wait_match_ms = 10000;
  std::string robot_id = "test_robot";
  app.add_option("--domain", domain)->required();
  app.add_option("--config", config, "Cyclone XML text or file:// URI");
  app.add_option("--count", count, "samples to write; 0: until killed");
  app.add_option("--period-ms", period_ms);
  app.add_option("--linger-ms", linger_ms, "stay alive this long after the last sample");
  app.add_option("--deadline-ms", deadline_ms, "offer this deadline instead of the profile's");
  app.add_option("--wait-match-ms", wait_match_ms);
  app.add_option("--robot-id", robot_id, "the key of the samples");
  CLI11_PARSE(app, argc, argv);

  try {
    mrslam::dds::Participant participant(domain, config);
    mrslam::dds::Topic<mrslam_WheelOdometry> topic(participant, mrslam::dds::topics::kOdometry);
    mrslam::dds::QosProfile qos = mrslam::dds::topics::kOdometry.qos;
    if (deadline_ms > 0) qos.deadline = mrslam::Duration::Milliseconds(deadline_ms);
    mrslam::dds::Writer<mrslam_WheelOdometry> writer(participant, topic, &qos);

    const auto start = std::chrono::steady_clock::now();
    while (writer.MatchedReaders() == 0 &&
           std::chrono::steady_clock::now() - start < std::chrono::milliseconds(wait_match_ms)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    std::printf("matched %u\n", writer.MatchedReaders());
    std::fflush(stdout);

    for (int i = 0; count == 0 || i < count; ++i) {
      mrslam::OdometrySample sample;
      sample.seq = static_cast<uint64_t>(i);
      sample.stamp = mrslam::Time::FromNanoseconds(1000000000LL + i * period_ms * 1000000LL);
      sample.odom_from_robot = mrslam::Pose2D(0.01 * i, 0.0, 0.0);
      mrslam_WheelOdometry msg;
      mrslam::dds::ToIdl(sample, robot_id, &msg);
      const mrslam::Status status = writer.Write(msg);
      if (!status.ok()) {
        std::fprintf(stderr, "%s\n", status.message().c_str());
        return 1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(period_ms));
    }
    std::printf("wrote %d\n", count);
    std::fflush(stdout);
    std::this_thread::sleep_for(std::chrono::milliseconds(linger_ms));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dds_peer: %s\n", e.what());
    return 1;
  }
  return 0;
}
