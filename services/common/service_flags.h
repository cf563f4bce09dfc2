#ifndef MRSLAM_SERVICES_COMMON_SERVICE_FLAGS_H_
#define MRSLAM_SERVICES_COMMON_SERVICE_FLAGS_H_

// The flags every service takes (DESIGN.md: --config FILE, --domain N, --help), plus
// --log-level and --set field.path=value overrides, and the loading order of options:
// the .proto defaults, then the --config file, then each --set, then --domain; validated
// once, with an error naming the field.

#include <google/protobuf/message.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "common/dds/dds_options.pb.h"
#include "common/dds/security.h"
#include "common/logging/logging_options.pb.h"
#include "common/status/status.h"

namespace mrslam {

struct ServiceFlags {
  std::string config_file;
  int domain = -1;  // -1: from the options
  std::string log_level;
  std::vector<std::string> overrides;
};

void AddServiceFlags(CLI::App& app, ServiceFlags* flags);

// `options` must have the fields `dds` (DdsOptions) and `logging` (LoggingOptions).
Status LoadServiceOptions(const ServiceFlags& flags, google::protobuf::Message* options);

// The logger named after the service, at --log-level or the options' level.
Status CreateLoggerFromOptions(const std::string& service, const ServiceFlags& flags,
                               const LoggingOptions& options,
                               std::shared_ptr<spdlog::logger>* logger);

// The Cyclone config for dds_create_domain: a relative "file://x.xml" is made absolute
// (services are started from the repository or install root).
std::string ResolveCycloneConfig(const std::string& config);

// The participant QoS of `options.security`: null when security is off (no enclave);
// otherwise the enclave's files checked now (an error names the file).
Status ParticipantQosFromOptions(const DdsOptions& options, dds::QosPtr* qos);

}  // namespace mrslam

#endif  // MRSLAM_SERVICES_COMMON_SERVICE_FLAGS_H_
