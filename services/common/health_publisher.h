#ifndef MRSLAM_SERVICES_COMMON_HEALTH_PUBLISHER_H_
#define MRSLAM_SERVICES_COMMON_HEALTH_PUBLISHER_H_

#include <string>

#include "common/dds/conversions.h"
#include "common/dds/typed_entities.h"
#include "common/health/health_report.h"
#include "common/time/time.h"

namespace mrslam {

// Publishes a service's HealthReport on mrslam/health (transient local, keyed by robot
// and service) at most once per `period` of wall time, and at once when the state changes.
class HealthPublisher {
 public:
  HealthPublisher(const dds::Participant& participant, const std::string& prefix,
                  std::string robot_id, std::string service, Duration period);

  // `now` is wall-clock time; `report.stamp` is set to it. Returns whether it published.
  bool MaybePublish(HealthReport report, Time now, bool force = false);

 private:
  dds::Topic<mrslam_Health> topic_;
  dds::Writer<mrslam_Health> writer_;
  std::string robot_id_;
  std::string service_;
  Duration period_;
  Time last_published_ = Time::Min();
  ServiceState last_state_ = ServiceState::kStarting;
  uint64_t seq_ = 0;
  dds::HealthStorage storage_;
};

// Wall-clock time now, as a stamp (live systems use the system clock for stamps).
Time WallClockNow();

}  // namespace mrslam

#endif  // MRSLAM_SERVICES_COMMON_HEALTH_PUBLISHER_H_
