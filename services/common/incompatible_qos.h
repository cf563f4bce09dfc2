#ifndef MRSLAM_SERVICES_COMMON_INCOMPATIBLE_QOS_H_
#define MRSLAM_SERVICES_COMMON_INCOMPATIBLE_QOS_H_

// Incompatible QoS, on both sides, written once for every service: a reader that asks for
// what a writer of ours does not offer (a 100 ms pose deadline where 300 ms is offered)
// gets nothing, and neither side would say so. Each event is logged as an error naming
// the topic and the policy, and counted for the service's health.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "common/dds/reactor.h"

namespace mrslam {

class IncompatibleQosWatch {
 public:
  // Precondition: `reactor` outlives the watch.
  explicit IncompatibleQosWatch(dds::Reactor* reactor) : reactor_(reactor) {}

  // A reader somewhere asks `writer` (of `topic`) for what it does not offer.
  void WatchWriter(dds_entity_t writer, const std::string& topic);
  // A writer somewhere offers `reader` (of `topic`) less than it asks.
  void WatchReader(dds_entity_t reader, const std::string& topic);

  uint64_t incompatible_readers() const { return readers_; }
  uint64_t incompatible_writers() const { return writers_; }
  // health metrics: incompatible_readers, incompatible_writers (events so far).
  std::vector<std::pair<std::string, double>> Metrics() const {
    return {{"incompatible_readers", static_cast<double>(readers_)},
            {"incompatible_writers", static_cast<double>(writers_)}};
  }

 private:
  dds::Reactor* reactor_;
  uint64_t readers_ = 0;
  uint64_t writers_ = 0;
};

}  // namespace mrslam

#endif  // MRSLAM_SERVICES_COMMON_INCOMPATIBLE_QOS_H_
