// The line extractor, map server, recorder and acquisition services driven in-process, as
// nav2 tests its nodes (the estimator's own test is estimator_service_test.cc): a real
// participant on the test's own domain, a peer participant writing the inputs and reading
// the outputs, the test deciding when the service spins.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstring>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <thread>

#include "common/dds/conversions.h"
#include "common/dds/participant.h"
#include "common/dds/typed_entities.h"
#include "common/io/recording.h"
#include "services/acquisition/acquisition_service.h"
#include "services/line_extractor/line_extractor_service.h"
#include "services/map_server/map_server_service.h"
#include "services/recorder/recorder_service.h"
#include "tests/support/test_domains.h"
#include "tests/unit/lines/room_scan.h"

namespace mrslam {
namespace {

using Clock = std::chrono::steady_clock;

template <typename Options>
Options OnDomain(int domain) {
  Options options;
  options.mutable_dds()->set_domain_id(domain);
  options.mutable_dds()->set_cyclone_config(testing::LoopbackConfig());
  return options;
}

// Spins until `done` or 15 s; returns `done()`.
bool SpinUntil(const std::function<void()>& spin, const std::function<bool()>& done) {
  const auto until = Clock::now() + std::chrono::seconds(15);
  while (!done() && Clock::now() < until) spin();
  return done();
}

std::string TempDir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/services_in_process_" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

LaserScan RoomScan(uint64_t seq, double t) {
  std::mt19937 rng(1);
  LaserScan scan = testing::ScanRoom(testing::Room(), Pose2D(0.5, 0.2, 0.3), 361, kPi, 0.0, &rng);
  scan.stamp = Time::FromSeconds(t);
  scan.seq = seq;
  return scan;
}

TEST(ServicesInProcessTest, TheLineExtractorPublishesEachScansLinesAndCountsWhatItLostOrDropped) {
  constexpr int kDomain = testing::kLineExtractorInProcessDomain;
  dds::Participant participant(kDomain, testing::LoopbackConfig());
  LineExtractorService service(OnDomain<LineExtractorServiceOptions>(kDomain), participant);
  dds::Participant peer(kDomain, testing::LoopbackConfig());
  dds::Topic<mrslam_LaserScan> scan_topic(peer, dds::topics::kScan);
  dds::Topic<mrslam_LineScan> lines_topic(peer, dds::topics::kLines);
  dds::Writer<mrslam_LaserScan> scans(peer, scan_topic);
  dds::Reader<mrslam_LineScan> lines(peer, lines_topic);
  auto spin = [&] { service.SpinOnce(Duration::Milliseconds(20)); };
  ASSERT_TRUE(SpinUntil(spin, [&] { return scans.MatchedReaders() > 0; }));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the lines reader matched too

  std::vector<LineScan> received;
  auto take = [&] {
    lines.Take([&](const mrslam_LineScan& m, const dds_sample_info_t&) {
      LineScan scan;
      ASSERT_TRUE(dds::FromIdl(m, &scan).ok());
      received.push_back(scan);
    });
  };
  mrslam_LaserScan msg;
  dds::ToIdl(RoomScan(5, 100.0), "wheelchair", &msg);
  ASSERT_TRUE(scans.Write(msg).ok());
  ASSERT_TRUE(SpinUntil(
      [&] {
        spin();
        take();
      },
      [&] { return !received.empty(); }));
  EXPECT_EQ(received[0].stamp, Time::FromSeconds(100.0));  // the scan's stamp
  EXPECT_EQ(received[0].scan_seq, 5u);
  EXPECT_GE(received[0].lines.size(), 3u);  // the room's walls in view

  dds::ToIdl(RoomScan(8, 100.2), "wheelchair", &msg);  // 6 and 7 never came
  ASSERT_TRUE(scans.Write(msg).ok());
  LaserScan bad = RoomScan(9, 100.4);
  bad.angle_increment = 0.0;
  dds::ToIdl(bad, "wheelchair", &msg);
  ASSERT_TRUE(scans.Write(msg).ok());
  ASSERT_TRUE(
      SpinUntil(spin, [&] { return service.inputs().input("mrslam/scan").dropped_samples > 0; }));
  EXPECT_EQ(service.inputs().lost("mrslam/scan"), 2u);
  EXPECT_EQ(service.scans_processed(), 2u);
}

// Two writers of one robot's scans (a stray replay beside the acquisition): the service
// says so in its health, degraded, and is OK again when one goes.
TEST(ServicesInProcessTest, TwoWritersOfOneRobotsScansAreReportedUntilOneGoes) {
  constexpr int kDomain = testing::kTwoWritersDomain;
  dds::Participant participant(kDomain, testing::LoopbackConfig());
  LineExtractorService service(OnDomain<LineExtractorServiceOptions>(kDomain), participant);
  dds::Participant peer(kDomain, testing::LoopbackConfig());
  dds::Topic<mrslam_LaserScan> scan_topic(peer, dds::topics::kScan);
  auto first = std::make_unique<dds::Writer<mrslam_LaserScan>>(peer, scan_topic);
  dds::Participant stranger(kDomain, testing::LoopbackConfig());
  dds::Topic<mrslam_LaserScan> stranger_topic(stranger, dds::topics::kScan);
  dds::Writer<mrslam_LaserScan> second(stranger, stranger_topic);
  auto spin = [&] { service.SpinOnce(Duration::Milliseconds(20)); };
  // Liveliness is automatic: a writer counts as alive once it has written.
  mrslam_LaserScan msg;
  dds::ToIdl(RoomScan(0, 100.0), "wheelchair", &msg);
  ASSERT_TRUE(
      SpinUntil(spin, [&] { return first->MatchedReaders() > 0 && second.MatchedReaders() > 0; }));
  ASSERT_TRUE(first->Write(msg).ok());
  ASSERT_TRUE(second.Write(msg).ok());
  ASSERT_TRUE(SpinUntil(spin, [&] { return service.inputs().alive_writers("mrslam/scan") == 2; }));
  // The first sample is taken (one writer known); the second only if its writer's GUID
  // is the smaller.
  ASSERT_TRUE(SpinUntil(spin, [&] {
    const InputHealth& in = service.inputs().input("mrslam/scan");
    return in.received + in.dropped_samples == 2;
  }));
  std::string why;
  EXPECT_EQ(service.inputs().State(&why), ServiceState::kDegraded);
  EXPECT_THAT(why, ::testing::HasSubstr("mrslam/scan: 2 writers alive"));

  // Both known: only the one with the smallest GUID is taken, whoever writes first.
  dds_guid_t first_guid, second_guid;
  ASSERT_GE(dds_get_guid(first->handle(), &first_guid), 0);
  ASSERT_GE(dds_get_guid(second.handle(), &second_guid), 0);
  const bool first_chosen = std::memcmp(first_guid.v, second_guid.v, 16) < 0;
  for (int k = 1; k <= 5; ++k) {
    dds::ToIdl(RoomScan(k, 100.0 + k), "wheelchair", &msg);
    ASSERT_TRUE(second.Write(msg).ok());
    dds::ToIdl(RoomScan(k, 200.0 + k), "wheelchair", &msg);
    ASSERT_TRUE(first->Write(msg).ok());
  }
  ASSERT_TRUE(SpinUntil(spin, [&] {
    const InputHealth& in = service.inputs().input("mrslam/scan");
    return in.received + in.dropped_samples >= 12;
  }));
  const InputHealth& scans = service.inputs().input("mrslam/scan");
  EXPECT_EQ(scans.received, first_chosen ? 6u : 7u);
  EXPECT_EQ(scans.dropped_samples, first_chosen ? 6u : 5u);
  EXPECT_EQ(scans.last_stamp, Time::FromSeconds(first_chosen ? 205.0 : 105.0));

  // The chosen one falls silent past the scan deadline (1 s) while still matched, as a
  // killed acquisition's writer stays until its lease ends: the other is taken.
  std::this_thread::sleep_for(std::chrono::milliseconds(1300));
  dds::Writer<mrslam_LaserScan>& other = first_chosen ? second : *first;
  dds::ToIdl(RoomScan(6, 300.0), "wheelchair", &msg);
  ASSERT_TRUE(other.Write(msg).ok());
  const uint64_t received_before = scans.received;
  ASSERT_TRUE(SpinUntil(spin, [&] {
    const InputHealth& in = service.inputs().input("mrslam/scan");
    return in.received + in.dropped_samples >= 13;
  }));
  EXPECT_EQ(service.inputs().input("mrslam/scan").received, received_before + 1);
  first.reset();  // deleted: its liveliness ends at once
  ASSERT_TRUE(SpinUntil(spin, [&] { return service.inputs().alive_writers("mrslam/scan") == 1; }));
  EXPECT_EQ(service.inputs().State(&why), ServiceState::kOk) << why;
}

// Two wheelchairs on one domain, each with its own line extractor: each takes only its
// own robot's scans, and when one robot's scanner goes, only that robot's extractor says
// so (DDS counts writers and deadlines per topic, not per robot).
TEST(ServicesInProcessTest, TwoRobotsOnOneDomainKeepTheirInputsAndTheirHealthApart) {
  constexpr int kDomain = testing::kTwoRobotsDomain;
  dds::Participant participant(kDomain, testing::LoopbackConfig());
  auto options_of = [&](const std::string& robot) {
    auto options = OnDomain<LineExtractorServiceOptions>(kDomain);
    options.mutable_dds()->set_robot_id(robot);
    return options;
  };
  LineExtractorService extractor1(options_of("wheelchair1"), participant);
  LineExtractorService extractor2(options_of("wheelchair2"), participant);
  dds::Participant robot1(kDomain, testing::LoopbackConfig());
  dds::Participant robot2(kDomain, testing::LoopbackConfig());
  dds::Topic<mrslam_LaserScan> topic1(robot1, dds::topics::kScan);
  dds::Topic<mrslam_LaserScan> topic2(robot2, dds::topics::kScan);
  auto scanner1 = std::make_unique<dds::Writer<mrslam_LaserScan>>(robot1, topic1);
  dds::Writer<mrslam_LaserScan> scanner2(robot2, topic2);
  auto spin = [&] {
    extractor1.SpinOnce(Duration::Milliseconds(10));
    extractor2.SpinOnce(Duration::Milliseconds(10));
  };
  ASSERT_TRUE(SpinUntil(spin, [&] { return scanner1->MatchedReaders() >= 2 && scanner2.MatchedReaders() >= 2; }));
  mrslam_LaserScan msg;
  uint64_t seq = 0;
  bool robot1_scans = true;
  auto write_both = [&](int n) {
    for (int k = 0; k < n; ++k, ++seq) {
      dds::ToIdl(RoomScan(seq, 100.0 + seq * 0.1), "wheelchair1", &msg);
      if (robot1_scans) {
        ASSERT_TRUE(scanner1->Write(msg).ok());
      }
      dds::ToIdl(RoomScan(seq, 100.0 + seq * 0.1), "wheelchair2", &msg);
      ASSERT_TRUE(scanner2.Write(msg).ok());
      const auto until = Clock::now() + std::chrono::milliseconds(100);
      while (Clock::now() < until) spin();
    }
  };
  write_both(5);
  ASSERT_TRUE(SpinUntil(spin, [&] {
    return extractor1.inputs().input("mrslam/scan").received == 5 &&
           extractor2.inputs().input("mrslam/scan").received == 5;
  }));
  std::string why;
  EXPECT_EQ(extractor1.inputs().alive_writers("mrslam/scan"), 1u);
  EXPECT_EQ(extractor2.inputs().alive_writers("mrslam/scan"), 1u);
  EXPECT_EQ(extractor1.inputs().State(&why), ServiceState::kOk) << why;
  EXPECT_EQ(extractor2.inputs().State(&why), ServiceState::kOk) << why;

  // wheelchair1's scanner falls silent (its process still there); wheelchair2's keeps
  // scanning past the scan deadline (1 s): only wheelchair1's extractor misses it.
  robot1_scans = false;
  write_both(15);
  EXPECT_GE(extractor1.inputs().input("mrslam/scan").deadline_misses, 1u);
  EXPECT_EQ(extractor2.inputs().input("mrslam/scan").deadline_misses, 0u);
  EXPECT_EQ(extractor2.inputs().State(&why), ServiceState::kOk) << why;

  // Then it goes: wheelchair1's extractor has lost its writer, wheelchair2's has not,
  // though a writer of mrslam/scan (wheelchair2's) is still alive on the domain.
  scanner1.reset();
  write_both(5);
  ASSERT_TRUE(SpinUntil(spin, [&] { return extractor1.inputs().alive_writers("mrslam/scan") == 0; }));
  EXPECT_EQ(extractor1.inputs().State(&why), ServiceState::kDegraded);
  EXPECT_THAT(why, ::testing::HasSubstr("mrslam/scan: writer lost"));
  const InputHealth& scans2 = extractor2.inputs().input("mrslam/scan");
  EXPECT_EQ(scans2.received, 25u);
  EXPECT_EQ(scans2.deadline_misses, 0u);
  EXPECT_TRUE(scans2.writer_alive);
  EXPECT_EQ(extractor2.inputs().alive_writers("mrslam/scan"), 1u);
  EXPECT_EQ(extractor2.inputs().State(&why), ServiceState::kOk) << why;
  EXPECT_EQ(extractor1.inputs().input("mrslam/scan").received, 5u);
}

LineMap OneWallMap(uint64_t version, double stamp_s) {
  LineMap map;
  map.version = version;
  map.stamp = Time::FromSeconds(stamp_s);
  MapLandmark wall;
  wall.id = 1;
  wall.line = {2.0, 0.0};
  wall.covariance = Eigen::Matrix2d::Identity() * 1e-4;
  wall.first_point = {2.0, -1.0};
  wall.last_point = {2.0, 1.0};
  map.landmarks.push_back(wall);
  return map;
}

TEST(ServicesInProcessTest, TheMapServerServesAndSavesNewerMapsAndIgnoresAnOlderOne) {
  constexpr int kDomain = testing::kMapServerInProcessDomain;
  const std::string dir = TempDir("map_server");
  MapServerOptions options = OnDomain<MapServerOptions>(kDomain);
  options.set_map_file(dir + "/map.lmap");
  options.set_save_every(1);
  dds::Participant participant(kDomain, testing::LoopbackConfig());
  MapServerService service(options, participant);
  dds::Participant peer(kDomain, testing::LoopbackConfig());
  dds::Topic<mrslam_LineMap> update_topic(peer, dds::topics::kMapUpdate);
  dds::Topic<mrslam_LineMap> map_topic(peer, dds::topics::kMap);
  dds::Writer<mrslam_LineMap> updates(peer, update_topic);
  auto spin = [&] { service.SpinOnce(Duration::Milliseconds(20)); };
  ASSERT_TRUE(SpinUntil(spin, [&] { return updates.MatchedReaders() > 0; }));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));

  std::vector<mrslam_Landmark> storage;
  mrslam_LineMap msg;
  const LineMap v2 = OneWallMap(2, 50.0);
  dds::ToIdl(v2, "wheelchair", &storage, &msg);
  ASSERT_TRUE(updates.Write(msg).ok());
  ASSERT_TRUE(SpinUntil(spin, [&] { return service.map() && service.map()->version == 2; }));
  EXPECT_GE(service.saves(), 1u);
  EXPECT_TRUE(std::filesystem::exists(dir + "/map.lmap"));

  const LineMap v1 = OneWallMap(1, 40.0);  // an older version of the same run, late
  dds::ToIdl(v1, "wheelchair", &storage, &msg);
  ASSERT_TRUE(updates.Write(msg).ok());
  for (int i = 0; i < 20; ++i) spin();
  EXPECT_EQ(service.map()->version, 2u);

  // A reader that joins now gets the served map at once (transient local).
  dds::Reader<mrslam_LineMap> late(peer, map_topic);
  std::optional<uint64_t> served;
  ASSERT_TRUE(SpinUntil(
      [&] {
        spin();
        late.Take([&](const mrslam_LineMap& m, const dds_sample_info_t&) { served = m.version; });
      },
      [&] { return served.has_value(); }));
  EXPECT_EQ(*served, 2u);
}

// A forged "version 1e9" once took over the served map for the rest of the run.
TEST(ServicesInProcessTest, TheMapServerTakesUpdatesFromTheEstimatorOnlyAndRefusesVersionJumps) {
  constexpr int kDomain = testing::kMapOwnerDomain;
  const std::string dir = TempDir("map_owner");
  MapServerOptions options = OnDomain<MapServerOptions>(kDomain);
  options.set_map_file(dir + "/map.lmap");
  dds::Participant participant(kDomain, testing::LoopbackConfig());
  MapServerService service(options, participant);
  dds::Participant peer(kDomain, testing::LoopbackConfig());
  dds::Topic<mrslam_LineMap> update_topic(peer, dds::topics::kMapUpdate);
  dds::Writer<mrslam_LineMap> estimator(peer, update_topic);
  auto spin = [&] { service.SpinOnce(Duration::Milliseconds(20)); };
  ASSERT_TRUE(SpinUntil(spin, [&] { return estimator.MatchedReaders() > 0; }));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  std::vector<mrslam_Landmark> storage;
  mrslam_LineMap msg;
  auto send = [&](dds::Writer<mrslam_LineMap>& writer, uint64_t version, double stamp) {
    dds::ToIdl(OneWallMap(version, stamp), "wheelchair", &storage, &msg);
    ASSERT_TRUE(writer.Write(msg).ok());
  };
  send(estimator, 5, 50.0);
  ASSERT_TRUE(SpinUntil(spin, [&] { return service.map() && service.map()->version == 5; }));

  // Another writer of the same robot's updates, while the estimator's is alive.
  {
    dds::Participant stranger(kDomain, testing::LoopbackConfig());
    dds::Topic<mrslam_LineMap> stranger_topic(stranger, dds::topics::kMapUpdate);
    dds::Writer<mrslam_LineMap> forger(stranger, stranger_topic);
    ASSERT_TRUE(SpinUntil(spin, [&] { return forger.MatchedReaders() > 0; }));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    // Keep last 1: each is taken before the next is sent.
    send(forger, 1000000000, 60.0);
    ASSERT_TRUE(SpinUntil(spin, [&] { return service.refused_updates() >= 1; }));
    send(forger, 6, 61.0);
    ASSERT_TRUE(SpinUntil(spin, [&] { return service.refused_updates() >= 2; }));
    EXPECT_EQ(service.map()->version, 5u);
  }
  // The estimator's own jump is refused too; its next version is taken.
  send(estimator, 5 + 1001, 70.0);
  ASSERT_TRUE(SpinUntil(spin, [&] { return service.refused_updates() >= 3; }));
  send(estimator, 7, 71.0);
  ASSERT_TRUE(SpinUntil(spin, [&] { return service.map()->version == 7; }));
  EXPECT_EQ(service.refused_updates(), 3u);
}

TEST(ServicesInProcessTest, TheRecorderWritesEverySampleItHearsToARecordingThatReadsBack) {
  constexpr int kDomain = testing::kRecorderInProcessDomain;
  const std::string dir = TempDir("recorder");
  RecorderOptions options = OnDomain<RecorderOptions>(kDomain);
  options.set_output(dir + "/run.rec");
  dds::Participant participant(kDomain, testing::LoopbackConfig());
  {
    RecorderService service(options, participant);
    dds::Participant peer(kDomain, testing::LoopbackConfig());
    dds::Topic<mrslam_WheelOdometry> topic(peer, dds::topics::kOdometry);
    dds::Writer<mrslam_WheelOdometry> odometry(peer, topic);
    auto spin = [&] { service.SpinOnce(Duration::Milliseconds(20)); };
    ASSERT_TRUE(SpinUntil(spin, [&] { return odometry.MatchedReaders() > 0; }));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    for (uint64_t seq = 0; seq < 5; ++seq) {
      OdometrySample sample;
      sample.stamp = Time::FromSeconds(10.0 + 0.1 * seq);
      sample.seq = seq;
      sample.velocity = Eigen::Vector2d(0.5, 0.0);
      mrslam_WheelOdometry msg;
      dds::ToIdl(sample, "wheelchair", &msg);
      ASSERT_TRUE(odometry.Write(msg).ok());
    }
    ASSERT_TRUE(SpinUntil(spin, [&] { return service.recorded() >= 5; }));
    EXPECT_EQ(service.recorded(), 5u);
  }  // closed
  Recording recording;
  ASSERT_TRUE(ReadRecordingFile(dir + "/run.rec", &recording).ok());
  size_t odometry = 0;
  for (const RecordedSample& s : recording.samples) odometry += s.topic == "mrslam/odometry";
  EXPECT_EQ(odometry, 5u);
}

TEST(ServicesInProcessTest, TheAcquisitionReplaysACarmenLogInStampOrder) {
  constexpr int kDomain = testing::kAcquisitionInProcessDomain;
  const std::string dir = TempDir("acquisition");
  {
    std::ofstream log(dir + "/tiny.clf");
    for (int i = 0; i < 3; ++i) {
      const double t = 1000.0 + 0.2 * i, x = 0.1 * i;
      log << "ODOM " << x << " 0 0 0.5 0 0 " << t << " host " << t << "\n";
      log << "FLASER 5 2 2 2 2 2 " << x << " 0 0 " << x << " 0 0 " << t + 0.05 << " host "
          << t + 0.05 << "\n";
    }
  }
  AcquisitionOptions options = OnDomain<AcquisitionOptions>(kDomain);
  options.set_source("carmen:" + dir + "/tiny.clf");
  options.set_rate(10.0);
  options.set_settle_s(0.2);
  options.set_linger_s(0.2);
  dds::Participant peer(kDomain, testing::LoopbackConfig());
  dds::Topic<mrslam_LaserScan> scan_topic(peer, dds::topics::kScan);
  dds::Topic<mrslam_WheelOdometry> odometry_topic(peer, dds::topics::kOdometry);
  dds::Reader<mrslam_LaserScan> scans(peer, scan_topic);
  dds::Reader<mrslam_WheelOdometry> odometry(peer, odometry_topic);
  dds::Participant participant(kDomain, testing::LoopbackConfig());
  AcquisitionService service(options, participant);
  EXPECT_EQ(service.log().scans.size(), 3u);
  std::thread run([&] { service.Run(); });  // waits for its readers, then replays
  run.join();
  std::vector<Time> stamps;
  scans.Take([&](const mrslam_LaserScan& m, const dds_sample_info_t&) {
    stamps.push_back(Time::FromNanoseconds(m.stamp_ns));
  });
  size_t odometry_samples = 0;
  odometry.Take([&](const mrslam_WheelOdometry&, const dds_sample_info_t&) { ++odometry_samples; });
  EXPECT_EQ(odometry_samples, 3u);
  ASSERT_EQ(stamps.size(), 3u);
  EXPECT_EQ(stamps[0], Time::FromSeconds(1000.05));
  EXPECT_LT(stamps[1], stamps[2]);
  EXPECT_GE(service.published(), 6u);  // three scans and three odometry samples
}

}  // namespace
}  // namespace mrslam
