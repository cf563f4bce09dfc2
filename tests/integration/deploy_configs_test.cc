// Every shipped configuration file (deploy/config/*.pbtxt) parses and validates as the
// message its "# proto-message:" header names, and every one is covered: a new file
// without a known message fails here instead of at a user's start-up.

#include <google/protobuf/message.h>
#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>

#include "common/config/options_loader.h"
#include "common/dds/dds_options.pb.h"
#include "common/estimator/estimator_config.h"
#include "common/fusion/scheduler_options.pb.h"
#include "common/lines/line_extraction_options.pb.h"
#include "common/logging/logging_options.pb.h"
#include "common/motion/motion_model_options.pb.h"
#include "common/slam/fastslam_options.pb.h"
#include "services/acquisition/acquisition_options.pb.h"
#include "services/estimator/estimator_service_options.pb.h"
#include "services/line_extractor/line_extractor_options.pb.h"
#include "services/map_server/map_server_options.pb.h"
#include "services/recorder/recorder_options.pb.h"
#include "services/web/web_options.pb.h"

namespace mrslam {
namespace {

const google::protobuf::Message* Prototype(const std::string& name) {
  static const std::map<std::string, const google::protobuf::Message*> kKnown = {
      {"mrslam.AcquisitionOptions", &AcquisitionOptions::default_instance()},
      {"mrslam.DdsOptions", &DdsOptions::default_instance()},
      {"mrslam.EstimatorServiceOptions", &EstimatorServiceOptions::default_instance()},
      {"mrslam.SchedulerOptions", &SchedulerOptions::default_instance()},
      {"mrslam.slam.FastSlamOptions", &slam::FastSlamOptions::default_instance()},
      {"mrslam.lines.LineExtractionOptions", &lines::LineExtractionOptions::default_instance()},
      {"mrslam.LineExtractorServiceOptions", &LineExtractorServiceOptions::default_instance()},
      {"mrslam.LoggingOptions", &LoggingOptions::default_instance()},
      {"mrslam.MapServerOptions", &MapServerOptions::default_instance()},
      {"mrslam.MotionModelOptions", &MotionModelOptions::default_instance()},
      {"mrslam.RecorderOptions", &RecorderOptions::default_instance()},
      {"mrslam.WebOptions", &WebOptions::default_instance()},
  };
  auto it = kKnown.find(name);
  return it == kKnown.end() ? nullptr : it->second;
}

TEST(DeployConfigsTest, EveryShippedConfigLoadsAndValidatesAsItsMessage) {
  int files = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(MRSLAM_SOURCE_DIR) + "/deploy/config")) {
    if (entry.path().extension() != ".pbtxt") continue;
    ++files;
    const std::string path = entry.path().string();
    const std::string name = ProtoMessageHeader(path);
    ASSERT_FALSE(name.empty()) << path << ": no \"# proto-message:\" header";
    const google::protobuf::Message* prototype = Prototype(name);
    ASSERT_NE(prototype, nullptr) << path << ": unknown message " << name;
    std::unique_ptr<google::protobuf::Message> options(prototype->New());
    const Status status = LoadOptionsFile(path, options.get());
    EXPECT_TRUE(status.ok()) << status.message();
  }
  EXPECT_GE(files, 11);
}

// One configuration: the estimator service runs the FastSLAM options the README's results
// were measured with (`mrslam slam --config deploy/config/fastslam.pbtxt`), from that file,
// not from a second copy that could drift.
TEST(DeployConfigsTest, TheEstimatorServiceRunsTheFastSlamOptionsOfFastslamPbtxt) {
  const std::string dir = std::string(MRSLAM_SOURCE_DIR) + "/deploy/config";
  EstimatorServiceOptions service;
  ASSERT_TRUE(LoadOptionsFile(dir + "/estimator.pbtxt", &service).ok());
  EXPECT_EQ(service.estimator().fastslam_file(), "fastslam.pbtxt");
  EXPECT_FALSE(service.estimator().has_fastslam())
      << "estimator.pbtxt sets FastSLAM fields of its own: put them in fastslam.pbtxt";
  const Status resolved =
      ResolveFastSlamFile(ConfigDirectory(dir + "/estimator.pbtxt"), service.mutable_estimator());
  ASSERT_TRUE(resolved.ok()) << resolved.message();
  slam::FastSlamOptions offline;
  ASSERT_TRUE(LoadOptionsFile(dir + "/fastslam.pbtxt", &offline).ok());
  std::string difference;
  google::protobuf::util::MessageDifferencer differencer;
  differencer.ReportDifferencesToString(&difference);
  EXPECT_TRUE(differencer.Compare(service.estimator().fastslam(), offline)) << difference;
  // And the filter is the tuned one, not the defaults (scan matching is off by default).
  EXPECT_TRUE(service.estimator().fastslam().scan_match().enabled());
}

}  // namespace
}  // namespace mrslam
