#include "common/estimator/estimator_config.h"

#include <filesystem>

#include "common/config/options_loader.h"

namespace mrslam {

Status ResolveFastSlamFile(const std::string& base_dir, EstimatorOptions* options) {
  if (options->fastslam_file().empty()) return Status::Ok();
  std::filesystem::path path(options->fastslam_file());
  if (path.is_relative() && !base_dir.empty()) path = std::filesystem::path(base_dir) / path;
  const std::string header = ProtoMessageHeader(path.string());
  if (!header.empty() && header != "mrslam.slam.FastSlamOptions") {
    return Status::Error("fastslam_file " + path.string() + " holds a " + header +
                         ", not a mrslam.slam.FastSlamOptions");
  }
  slam::FastSlamOptions fastslam;
  const Status loaded = LoadOptionsFile(path.string(), &fastslam);
  if (!loaded.ok()) return Status::Error("fastslam_file: " + loaded.message());
  fastslam.MergeFrom(options->fastslam());
  options->mutable_fastslam()->Swap(&fastslam);
  options->clear_fastslam_file();
  return CheckOptions(*options);
}

std::string ConfigDirectory(const std::string& config_path) {
  return std::filesystem::path(config_path).parent_path().string();
}

}  // namespace mrslam
