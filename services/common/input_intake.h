#ifndef MRSLAM_SERVICES_COMMON_INPUT_INTAKE_H_
#define MRSLAM_SERVICES_COMMON_INPUT_INTAKE_H_

// What a service does with every DDS input, written once (the line extractor and the
// estimator used to write it by hand): its health hooks (deadline missed and writers alive
// into the InputMonitor, incompatible QoS into the shared watch, the service's health
// published after each), and per sample the conversion from the IDL type (a sample that
// does not convert is counted dropped and logged), the seq gaps (counted lost and logged)
// and a sample its consumer refused (counted late and logged). What a service then does
// with a good sample (the estimator's stamp checks, its fusion) stays the service's own.

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <string>

#include "common/dds/conversions.h"
#include "common/dds/matched_writers.h"
#include "common/dds/reactor.h"
#include "common/health/input_monitor.h"
#include "common/logging/logging.h"
#include "common/status/status.h"
#include "services/common/incompatible_qos.h"

namespace mrslam {

class InputIntake {
 public:
  // Preconditions: all outlive the intake.
  InputIntake(dds::Reactor* reactor, InputMonitor* monitor, IncompatibleQosWatch* qos,
              RateLimitedLog* warnings)
      : reactor_(reactor), monitor_(monitor), qos_(qos), warnings_(warnings) {}

  // Watches `reader` (of `topic`, already added to the monitor): its deadline misses and
  // its writers' liveliness go to the monitor, then `on_change` runs (the service
  // publishes its health); incompatible QoS goes to the watch. The writers counted alive
  // are this robot's (those that sent its samples, once one has; see FromChosenWriter),
  // not every robot's on the domain.
  void WatchHealth(dds_entity_t reader, const std::string& topic, std::function<void()> on_change);

  // Converts `msg` into `sample`; one that does not convert is counted dropped on `topic`
  // and logged. Returns whether it converted.
  template <typename Idl, typename Sample>
  bool Convert(const std::string& topic, const Idl& msg, Sample* sample) {
    const Status status = dds::FromIdl(msg, sample);
    if (status.ok()) return true;
    Dropped(topic, status);
    return false;
  }

  // Whether to take a sample of `topic` from the writer `info` names. With one writer
  // sending, always. With two or more sending this robot's input (a second odometry
  // source, a stray replay), only the one whose GUID is smallest, as DDS's exclusive
  // ownership breaks ties, so that which one is fused does not depend on who came first;
  // the others' samples are counted dropped and logged. A writer silent for longer than
  // `silent_after` (the topic's deadline) is no longer a candidate: a killed acquisition's
  // writer stays matched until its lease ends, seconds after its restarted successor
  // began. `reader` is the input's reader.
  bool FromChosenWriter(const std::string& topic, Duration silent_after, dds_entity_t reader,
                        const dds_sample_info_t& info);

  // The monitor's count of `topic`'s writers alive for this robot (DDS's `alive_on_topic`
  // until a writer has sent this robot's samples).
  void UpdateAliveWriters(const std::string& topic, dds_entity_t reader, uint32_t alive_on_topic);

  // Counts the samples that `seq` says were lost before it on `topic`, logging them.
  // Returns how many.
  uint64_t CountLost(const std::string& topic, uint64_t seq);

  // A sample that did not convert or was not fit to use: counted dropped and logged.
  void Dropped(const std::string& topic, const Status& why);
  // A sample its consumer refused (out of order, past the hold's lag): counted late and
  // logged.
  void Refused(const std::string& topic, const Status& why);

 private:
  dds::Reactor* reactor_;
  InputMonitor* monitor_;
  IncompatibleQosWatch* qos_;
  RateLimitedLog* warnings_;
  struct Writer {
    dds::WriterGuid guid;
    std::chrono::steady_clock::time_point last_sample;
  };
  // Per topic: the writers that have sent this robot's samples, by handle.
  std::map<std::string, std::map<dds_instance_handle_t, Writer>> writers_;
};

}  // namespace mrslam

#endif  // MRSLAM_SERVICES_COMMON_INPUT_INTAKE_H_
