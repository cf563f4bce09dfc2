#include "services/common/service_flags.h"

#include <chrono>
#include <filesystem>

#include "common/config/options_loader.h"
#include "common/logging/logging.h"

namespace mrslam {

void AddServiceFlags(CLI::App& app, ServiceFlags* flags) {
  app.add_option("--config", flags->config_file, "Options file (Protobuf text format)")
      ->check(CLI::ExistingFile);
  app.add_option("--domain", flags->domain, "DDS domain id (overrides dds.domain_id)")
      ->check(CLI::Range(0, 230));
  app.add_option("--log-level", flags->log_level,
                 "trace, debug, info, warn, error, critical or off (overrides logging.level)");
  // One value per --set, so that a positional argument after it is not taken as another.
  app.add_option("--set", flags->overrides, "Override an option: field.path=value (repeatable)")
      ->allow_extra_args(false);
}

Status LoadServiceOptions(const ServiceFlags& flags, google::protobuf::Message* options) {
  if (!flags.config_file.empty()) {
    Status s = LoadOptionsFile(flags.config_file, options);
    if (!s.ok()) return s;
  }
  for (const std::string& o : flags.overrides) {
    Status s = ApplyOptionOverride(o, options);
    if (!s.ok()) return Status::Error("--set " + o + ": " + s.message());
  }
  if (flags.domain >= 0) {
    Status s = ApplyOptionOverride("dds.domain_id=" + std::to_string(flags.domain), options);
    if (!s.ok()) return Status::Error("--domain: " + s.message());
  }
  if (!flags.log_level.empty()) {
    if (!ParseLogLevel(flags.log_level)) {
      return Status::Error("--log-level: unknown level \"" + flags.log_level + "\"");
    }
    Status s = ApplyOptionOverride("logging.level=\"" + flags.log_level + "\"", options);
    if (!s.ok()) return Status::Error("--log-level: " + s.message());
  }
  return CheckOptions(*options);
}

Status CreateLoggerFromOptions(const std::string& service, const ServiceFlags& flags,
                               const LoggingOptions& options,
                               std::shared_ptr<spdlog::logger>* logger) {
  const std::string name = flags.log_level.empty() ? options.level() : flags.log_level;
  const auto level = ParseLogLevel(name);
  if (!level) return Status::Error("logging.level: unknown level \"" + name + "\"");
  *logger = CreateServiceLogger(service, *level);
  return Status::Ok();
}

std::string ResolveCycloneConfig(const std::string& config) {
  const std::string scheme = "file://";
  if (config.rfind(scheme, 0) != 0) return config;
  const std::string path = config.substr(scheme.size());
  if (!path.empty() && path[0] == '/') return config;
  return scheme + std::filesystem::absolute(path).lexically_normal().string();
}

Status ParticipantQosFromOptions(const DdsOptions& options, dds::QosPtr* qos) {
  qos->reset();
  const DdsSecurityOptions& security = options.security();
  if (security.enclave().empty()) return Status::Ok();
  return dds::LoadSecureParticipantQos(security.enclave(), security.plugin_dir(),
                                       std::chrono::system_clock::now(), qos);
}

}  // namespace mrslam
