#include "common/dds/participant.h"

#include <dds/security/dds_security_api_defs.h>

#include "common/dds/dds_error.h"

namespace mrslam::dds {

Participant::Participant(dds_domainid_t domain_id, const std::string& config,
                         const dds_qos_t* qos)
    : domain_id_(domain_id) {
  if (!config.empty()) {
    const dds_entity_t domain = dds_create_domain(domain_id, config.c_str());
    // PRECONDITION_NOT_MET: the domain already exists in this process; it is shared.
    if (domain < 0 && domain != DDS_RETCODE_PRECONDITION_NOT_MET) {
      throw DdsError("creating DDS domain " + std::to_string(domain_id) + " with config " +
                         config.substr(0, 200),
                     domain);
    }
    if (domain > 0) domain_ = Entity(domain);
  }
  const dds_entity_t participant = dds_create_participant(domain_id, qos, nullptr);
  if (participant < 0 && qos != nullptr && dds_qget_prop(qos, DDS_SEC_PROP_AUTH_LIBRARY_PATH, nullptr)) {
    // Cyclone says why only in its own trace; the files were checked before.
    throw DdsError("creating a secure participant on domain " + std::to_string(domain_id) +
                       " (Cyclone refused the identity, its permissions or the governance: "
                       "signed by another CA? subject not in the permissions? set "
                       "CYCLONEDDS_URI tracing to see why)",
                   participant);
  }
  participant_ = Entity(CheckDds(participant, "creating a participant on domain " +
                                                   std::to_string(domain_id)));
}

}  // namespace mrslam::dds
