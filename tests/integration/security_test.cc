// DDS Security between the services as processes, with a keystore made by
// deploy/security/make-keystore.sh for the test alone: who can see and do what.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>

#include "common/dds/dds_error.h"
#include "common/dds/participant.h"
#include "common/dds/qos_profiles.h"
#include "common/dds/security.h"
#include "common/dds/typed_entities.h"
#include "tests/support/service_processes.h"
#include "tests/support/test_domains.h"

namespace mrslam {
namespace {

using std::chrono::milliseconds;
using Clock = std::chrono::steady_clock;
using testing::ChildProcess;

class SecurityTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::testing::TempDir() + "/security_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    keystore_ = dir_ + "/keystore";
    const std::string make = std::string(MRSLAM_SOURCE_DIR) +
                             "/deploy/security/make-keystore.sh " + keystore_ + " > " + dir_ +
                             "/keystore.log 2>&1";
    ASSERT_EQ(std::system(make.c_str()), 0) << "make-keystore.sh failed; see " << dir_;
  }

  std::string Enclave(const std::string& host, const std::string& identity) const {
    return keystore_ + "/enclaves/" + host + "/" + identity;
  }

  // A participant on `domain` with `enclave`'s identity.
  std::unique_ptr<dds::Participant> Join(int domain, const std::string& enclave) {
    dds::QosPtr qos;
    const Status loaded =
        dds::LoadSecureParticipantQos(enclave, "", std::chrono::system_clock::now(), &qos);
    EXPECT_TRUE(loaded.ok()) << loaded.message();
    return std::make_unique<dds::Participant>(domain, testing::LoopbackConfig(), qos.get());
  }

  // A service of the pipeline with its own identity.
  std::unique_ptr<ChildProcess> StartSecure(const std::string& name, const std::string& config,
                                            const std::string& host, const std::string& identity,
                                            int domain, std::vector<std::string> args = {}) {
    args.insert(args.begin(),
                {"--set", "dds.security.enclave=\"" + Enclave(host, identity) + "\""});
    return testing::StartService(name, config, domain, dir_, args);
  }

  // The simulated loop through acquisition, line extractor, estimator and map server.
  std::vector<std::unique_ptr<ChildProcess>> StartSecurePipeline(int domain) {
    std::vector<std::unique_ptr<ChildProcess>> p;
    p.push_back(StartSecure("mrslam-map-server", "map_server", "basestation", "map_server",
                            domain, {"--map", dir_ + "/map.lmap"}));
    p.push_back(StartSecure("mrslam-line-extractor", "line_extractor", "wheelchair",
                            "line_extractor", domain));
    p.push_back(StartSecure("mrslam-estimator", "estimator", "wheelchair", "estimator", domain,
                            {"--trajectory", dir_ + "/trajectory.txt"}));
    p.push_back(StartSecure(
        "mrslam-acquisition", "acquisition", "wheelchair", "acquisition", domain,
        {"sim", "--rate", "5", "--set", "min_scan_readers=2", "--set",
         "scenarios_dir=\"" + std::string(MRSLAM_SOURCE_DIR) + "/deploy/scenarios\""}));
    return p;
  }

  static bool WaitFor(const std::function<bool()>& done, milliseconds timeout) {
    const auto end = Clock::now() + timeout;
    while (!done() && Clock::now() < end) std::this_thread::sleep_for(milliseconds(50));
    return done();
  }

  std::string Log(const std::string& name) const {
    std::ifstream in(dir_ + "/" + name + ".log");
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }

  std::string dir_;
  std::string keystore_;
};

// DDS refuses an entity that the permissions do not grant with this code.
template <typename Make>
dds_return_t RefusalOf(Make make) {
  try {
    make();
  } catch (const dds::DdsError& e) {
    return e.code();
  }
  return DDS_RETCODE_OK;
}

TEST_F(SecurityTest, ObserverReadsPoseAndMapButMayNotPublishOdometry) {
  constexpr int kDomain = testing::kSecurityObserverDomain;
  auto services = StartSecurePipeline(kDomain);
  auto observer = Join(kDomain, Enclave("any", "observer"));
  dds::Topic<mrslam_PoseEstimate> pose_topic(*observer, dds::topics::kPose);
  dds::Topic<mrslam_LineMap> map_topic(*observer, dds::topics::kMap);
  dds::Reader<mrslam_PoseEstimate> poses(*observer, pose_topic, "wheelchair");
  dds::Reader<mrslam_LineMap> maps(*observer, map_topic, "wheelchair");
  int pose_count = 0, map_count = 0;
  EXPECT_TRUE(WaitFor(
      [&] {
        pose_count += poses.Take([](const mrslam_PoseEstimate&, const dds_sample_info_t&) {});
        map_count += maps.Take([](const mrslam_LineMap&, const dds_sample_info_t&) {});
        return pose_count > 10 && map_count > 0;
      },
      milliseconds(60000)))
      << pose_count << " poses, " << map_count << " maps; logs in " << dir_;

  EXPECT_EQ(RefusalOf([&] {
              dds::Topic<mrslam_WheelOdometry> odometry_topic(*observer, dds::topics::kOdometry);
              dds::Writer<mrslam_WheelOdometry> odometry(*observer, odometry_topic);
            }),
            DDS_RETCODE_NOT_ALLOWED_BY_SECURITY);
  EXPECT_EQ(RefusalOf([&] { dds::Writer<mrslam_PoseEstimate> forged(*observer, pose_topic); }),
            DDS_RETCODE_NOT_ALLOWED_BY_SECURITY);
}

// The stranger is another process: Cyclone loads security per domain and process, so
// one process holds either secure participants or plain ones on a domain.
TEST_F(SecurityTest, ParticipantWithoutCredentialsDiscoversNothingAndInjectsNothing) {
  constexpr int kDomain = testing::kSecurityStrangerDomain;
  auto services = StartSecurePipeline(kDomain);
  const std::string loopback =
      "file://" + std::string(MRSLAM_SOURCE_DIR) + "/deploy/cyclonedds/loopback.xml";
  // A DDS application built from the IDL alone, listening to poses and maps, and a
  // writer of the wheelchair's odometry, neither with credentials.
  setenv("CYCLONEDDS_URI", loopback.c_str(), 1);
  ChildProcess listener(
      {std::string(MRSLAM_BINARY_DIR) + "/examples/c_subscriber/mrslam-pose-listener",
       std::to_string(kDomain), "wheelchair", "12"},
      dir_ + "/listener.log");
  ChildProcess injector({std::string(MRSLAM_BINARY_DIR) + "/tests/integration/dds_peer",
                         "--domain", std::to_string(kDomain), "--config", loopback,
                         "--robot-id", "wheelchair", "--count", "0", "--period-ms", "50",
                         "--wait-match-ms", "10000"},
                        dir_ + "/injector.log");
  // The control: a participant with credentials hears the poses meanwhile.
  auto observer = Join(kDomain, Enclave("any", "observer"));
  dds::Topic<mrslam_PoseEstimate> pose_topic(*observer, dds::topics::kPose);
  dds::Reader<mrslam_PoseEstimate> observed(*observer, pose_topic, "wheelchair");
  int observed_count = 0;
  const auto end = Clock::now() + milliseconds(12000);
  while (Clock::now() < end) {
    observed_count += observed.Take([](const mrslam_PoseEstimate&, const dds_sample_info_t&) {});
    std::this_thread::sleep_for(milliseconds(50));
  }
  // It ran its 12 s and left normally: it heard nothing because there was nothing to hear.
  EXPECT_EQ(listener.Wait(milliseconds(5000)), std::optional<int>(0));
  listener.Kill();
  injector.Kill();
  ASSERT_GT(observed_count, 10) << "the control heard no poses; logs in " << dir_;
  const std::string heard = Log("listener"), injected = Log("injector");
  EXPECT_EQ(heard.find("pose "), std::string::npos) << heard.substr(0, 500);
  EXPECT_EQ(heard.find("map version"), std::string::npos) << heard.substr(0, 500);
  EXPECT_NE(injected.find("matched 0"), std::string::npos)
      << "a reader took the stranger's odometry: " << injected;
}

TEST_F(SecurityTest, AServiceIdentityOpensOnlyWhatItsPermissionsGrant) {
  constexpr int kDomain = testing::kSecurityImpostorDomain;
  // The line extractor's identity, as a process that stole its files would use it.
  auto impostor = Join(kDomain, Enclave("wheelchair", "line_extractor"));
  dds::Topic<mrslam_LineScan> lines_topic(*impostor, dds::topics::kLines);
  dds::Topic<mrslam_LaserScan> scan_topic(*impostor, dds::topics::kScan);
  EXPECT_EQ(RefusalOf([&] { dds::Writer<mrslam_LineScan> lines(*impostor, lines_topic); }),
            DDS_RETCODE_OK);
  EXPECT_EQ(RefusalOf([&] { dds::Reader<mrslam_LaserScan> scans(*impostor, scan_topic); }),
            DDS_RETCODE_OK);
  EXPECT_EQ(RefusalOf([&] { dds::Writer<mrslam_LaserScan> scans(*impostor, scan_topic); }),
            DDS_RETCODE_NOT_ALLOWED_BY_SECURITY);
  EXPECT_EQ(RefusalOf([&] {
              dds::Topic<mrslam_LineMap> update_topic(*impostor, dds::topics::kMapUpdate);
              dds::Writer<mrslam_LineMap> updates(*impostor, update_topic);
            }),
            DDS_RETCODE_NOT_ALLOWED_BY_SECURITY);
  EXPECT_EQ(RefusalOf([&] {
              dds::Topic<mrslam_PoseEstimate> pose_topic(*impostor, dds::topics::kPose);
              dds::Reader<mrslam_PoseEstimate> poses(*impostor, pose_topic);
            }),
            DDS_RETCODE_NOT_ALLOWED_BY_SECURITY);
}

TEST_F(SecurityTest, ExpiredOrMissingFilesAreNamed) {
  const std::string enclave = Enclave("wheelchair", "estimator");
  dds::SecurityEnclave files;
  const auto now = std::chrono::system_clock::now();
  EXPECT_TRUE(dds::LoadSecurityEnclave(enclave, now, &files).ok());
  // Identities are valid for 365 days (the CA for ten years).
  const Status expired = dds::LoadSecurityEnclave(enclave, now + std::chrono::hours(24 * 400), &files);
  EXPECT_NE(expired.message().find(enclave + "/cert.pem: expired on"), std::string::npos)
      << expired.message();
  const Status early = dds::LoadSecurityEnclave(enclave, now - std::chrono::hours(24 * 2), &files);
  EXPECT_NE(early.message().find("not valid before"), std::string::npos) << early.message();

  // A service with its key gone stops at start naming it, before joining DDS.
  std::filesystem::remove(enclave + "/key.pem");
  auto estimator = StartSecure("mrslam-estimator", "estimator", "wheelchair", "estimator",
                               testing::kSecurityImpostorDomain);
  EXPECT_EQ(estimator->Wait(milliseconds(20000)), std::optional<int>(1));
  EXPECT_NE(Log("mrslam-estimator").find(enclave + "/key.pem: missing"), std::string::npos)
      << Log("mrslam-estimator");
}

TEST_F(SecurityTest, PermissionsPastTheirValidityAreNamed) {
  const std::string enclave = Enclave("wheelchair", "acquisition");
  // Permissions signed for another validity: rewrite the dates of a copy (the signature
  // no longer matches, which Cyclone would refuse too; the date is what is reported).
  std::ifstream in(enclave + "/permissions.p7s");
  std::stringstream text;
  text << in.rdbuf();
  std::string p7s = text.str();
  const size_t a = p7s.find("<not_after>") + std::string("<not_after>").size();
  p7s.replace(a, 19, "2020-01-01T00:00:00");
  std::ofstream(enclave + "/permissions.p7s") << p7s;
  dds::SecurityEnclave files;
  const Status s = dds::LoadSecurityEnclave(enclave, std::chrono::system_clock::now(), &files);
  EXPECT_NE(s.message().find(enclave + "/permissions.p7s: expired on 2020-01-01 00:00:00 UTC"),
            std::string::npos)
      << s.message();
}

}  // namespace
}  // namespace mrslam
