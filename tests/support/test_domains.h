#ifndef MRSLAM_TESTS_SUPPORT_TEST_DOMAINS_H_
#define MRSLAM_TESTS_SUPPORT_TEST_DOMAINS_H_

// Every test that talks DDS gets its own domain id, listed here once so that no two tests
// share one: with `ctest -j` they run in parallel and must never see each other. Cyclone
// maps domain d to ports 7400 + 250 d + ..., so ids stay below 230.

#include <fstream>
#include <sstream>
#include <string>

namespace mrslam::testing {

enum TestDomain : int {
  kReactorTestDomain = 101,
  kQosProfilesTestDomain = 102,
  kTwoProcessOrderDomain = 110,
  kTwoProcessDeadlineDomain = 111,
  kTwoProcessKillDomain = 112,
  kTwoProcessIncompatibleDomain = 113,
  kRoundTripBenchDomain = 120,
  kPipelineSimDomain = 130,
  kPipelineCarmenDomain = 131,
  kEstimatorFaultDomain = 132,
  kMapServerRestartDomain = 133,
  kBadSamplesDomain = 134,
  kLiveOfflineRealTimeDomain = 135,
  kLiveOfflineFastDomain = 136,
  kLiveOfflineIntelDomain = 137,
  kLiveOfflineFr079Domain = 138,
  kEstimatorKilledTrajectoryDomain = 139,
  kIncompatibleQosDomain = 140,
  kRecorderFiftyTimesDomain = 141,
  kEstimatorInProcessDomain = 142,
  kHeldPoseDomain = 143,
  kLineExtractorInProcessDomain = 144,
  kMapServerInProcessDomain = 145,
  kRecorderInProcessDomain = 146,
  kAcquisitionInProcessDomain = 147,
  kTwoWritersDomain = 148,
  kSecurityObserverDomain = 149,
  kSecurityStrangerDomain = 150,
  kSecurityImpostorDomain = 151,
  kForgedInputsDomain = 152,
  kJumpBackDomain = 153,
  kMapOwnerDomain = 154,
  kWebServiceDomain = 155,
  kWebViewDomain = 156,  // tests/system/web_view_test.sh (a script: the number is written there)
  kTwoRobotsDomain = 157,
  kEvalSuiteDomain = 158,  // tests/system/eval_suite_test.sh (tests/system/CMakeLists.txt)
  kMultirateStudyDomain = 159,  // tests/system/multirate_study_test.sh (the same)
  kOdometryResetDomain = 160,
  kOdometrySilenceDomain = 161,
};

// deploy/cyclonedds/loopback.xml with the participant lease set to `lease` (e.g. "1s"),
// as the XML text dds_create_domain takes: tests stay on loopback and notice a killed
// peer quickly.
inline std::string LoopbackConfig(const std::string& lease = "") {
  std::ifstream in(std::string(MRSLAM_SOURCE_DIR) + "/deploy/cyclonedds/loopback.xml");
  std::stringstream text;
  text << in.rdbuf();
  std::string xml = text.str();
  if (!lease.empty()) {
    const std::string open = "<LeaseDuration>", close = "</LeaseDuration>";
    const size_t a = xml.find(open), b = xml.find(close);
    if (a != std::string::npos && b != std::string::npos) {
      xml.replace(a + open.size(), b - a - open.size(), lease);
    }
  }
  // dds_create_domain takes the XML itself; drop the declaration line it does not need.
  if (xml.rfind("<?xml", 0) == 0) xml = xml.substr(xml.find("?>") + 2);
  return xml;
}

}  // namespace mrslam::testing

#endif  // MRSLAM_TESTS_SUPPORT_TEST_DOMAINS_H_
