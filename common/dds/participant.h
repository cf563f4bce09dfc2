#ifndef MRSLAM_COMMON_DDS_PARTICIPANT_H_
#define MRSLAM_COMMON_DDS_PARTICIPANT_H_

#include <string>

#include "common/dds/entity.h"

namespace mrslam::dds {

// A domain participant. With a non-empty `config` (Cyclone XML text, or "file://PATH"),
// the domain is created with that configuration first, so that a test or a service picks
// its network interfaces without touching the process environment; with an empty one,
// Cyclone's defaults and CYCLONEDDS_URI apply.
// `qos` (optional) is the participant's QoS: SecureParticipantQos (security.h) for DDS
// Security.
// Precondition: for a given domain id in one process, every Participant passes the same
// config (the first one creates the domain).
class Participant {
 public:
  explicit Participant(dds_domainid_t domain_id, const std::string& config = "",
                       const dds_qos_t* qos = nullptr);

  dds_entity_t handle() const { return participant_.handle(); }
  dds_domainid_t domain_id() const { return domain_id_; }

 private:
  dds_domainid_t domain_id_;
  Entity domain_;       // set when this participant created the domain
  Entity participant_;  // declared after domain_: deleted first
};

}  // namespace mrslam::dds

#endif  // MRSLAM_COMMON_DDS_PARTICIPANT_H_
