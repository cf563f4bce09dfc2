#ifndef MRSLAM_SERVICES_COMMON_RUN_SERVICE_H_
#define MRSLAM_SERVICES_COMMON_RUN_SERVICE_H_

// The whole of a service's main: flags, options, logger, participant, signals, run, and
// the boundary where exceptions (from DDS, from third-party code) become an exit code
// with a message. A service class provides:
//   Service(const Options&, const dds::Participant&);  // may throw on bad setup
//   void Run();    // until Stop(); saves what it must before returning
//   void Stop();   // thread-safe
// A main may add its own flags (add_flags) and apply them to the loaded options
// (apply_flags, which also sees the common flags, e.g. where --config was).

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cstdio>
#include <exception>
#include <functional>
#include <string>

#include "common/config/options_loader.h"
#include "common/dds/participant.h"
#include "services/common/service_flags.h"
#include "services/common/shutdown_signal.h"

namespace mrslam {

template <typename Service, typename Options>
int RunService(const std::string& name, const std::string& description, int argc, char** argv,
               std::function<void(CLI::App&)> add_flags = {},
               std::function<Status(Options*, const ServiceFlags&)> apply_flags = {}) {
  CLI::App app{description, name};
  ServiceFlags flags;
  AddServiceFlags(app, &flags);
  if (add_flags) add_flags(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  Options options;
  Status status = LoadServiceOptions(flags, &options);
  if (status.ok() && apply_flags) status = apply_flags(&options, flags);
  // The service's own flags set fields too: they obey the fields' limits.
  if (status.ok()) status = CheckOptions(options);
  if (!status.ok()) {
    std::fprintf(stderr, "%s: %s\n", name.c_str(), status.message().c_str());
    return 2;
  }
  std::shared_ptr<spdlog::logger> logger;
  status = CreateLoggerFromOptions(name, flags, options.logging(), &logger);
  if (!status.ok()) {
    std::fprintf(stderr, "%s: %s\n", name.c_str(), status.message().c_str());
    return 2;
  }
  dds::QosPtr participant_qos;
  status = ParticipantQosFromOptions(options.dds(), &participant_qos);
  if (!status.ok()) {
    logger->critical("{}", status.message());
    return 1;
  }
  try {
    // Signals are blocked before DDS starts its threads, so that they all inherit the
    // mask and only the ShutdownSignal thread ever takes SIGINT/SIGTERM.
    std::atomic<Service*> running{nullptr};
    std::atomic<bool> stop_requested{false};
    ShutdownSignal signals([&](int sig) {
      logger->info("signal {}: stopping", sig);
      stop_requested = true;
      if (Service* s = running.load()) s->Stop();
    });
    dds::Participant participant(options.dds().domain_id(),
                                 ResolveCycloneConfig(options.dds().cyclone_config()),
                                 participant_qos.get());
    Service service(options, participant);
    running.store(&service);
    if (stop_requested) service.Stop();
    logger->info("started on domain {} as robot \"{}\"{}", options.dds().domain_id(),
                 options.dds().robot_id(),
                 participant_qos ? ", DDS Security with " + options.dds().security().enclave()
                                 : ", DDS Security off");
    service.Run();
    running.store(nullptr);
    logger->info("stopped");
  } catch (const std::exception& e) {
    logger->critical("{}", e.what());
    return 1;
  }
  return 0;
}

}  // namespace mrslam

#endif  // MRSLAM_SERVICES_COMMON_RUN_SERVICE_H_
