#ifndef MRSLAM_COMMON_DDS_SECURITY_H_
#define MRSLAM_COMMON_DDS_SECURITY_H_

// DDS Security for a participant: the six files of one identity's enclave (the folder
// deploy/security/make-keystore.sh writes, in the layout of ROS 2's SROS2 enclaves),
// checked before Cyclone sees them, so that a missing, unreadable or expired file stops a
// service at start with a message naming the file instead of Cyclone's generic refusal.

#include <dds/dds.h>

#include <chrono>
#include <memory>
#include <string>

#include "common/status/status.h"

namespace mrslam::dds {

struct SecurityEnclave {
  std::string identity_ca;     // identity_ca.cert.pem
  std::string certificate;     // cert.pem
  std::string private_key;     // key.pem
  std::string permissions_ca;  // permissions_ca.cert.pem
  std::string governance;      // governance.p7s
  std::string permissions;     // permissions.p7s
};

// The enclave's files under `folder` (made absolute), each checked: present and readable,
// the certificates PEM X.509 valid at `now` (not before their start, not after their end),
// the permissions' <validity> containing `now`. The error names the file and what is wrong
// with it ("cert.pem expired on 2027-12-18 05:06:52 UTC").
Status LoadSecurityEnclave(const std::string& folder, std::chrono::system_clock::time_point now,
                           SecurityEnclave* enclave);

// Where Debian's libddsc0debian keeps Cyclone's security plugins (found at build time).
std::string DefaultSecurityPluginDir();

struct QosDeleter {
  void operator()(dds_qos_t* qos) const { dds_delete_qos(qos); }
};
using QosPtr = std::unique_ptr<dds_qos_t, QosDeleter>;

// Participant QoS with the dds.sec.* properties of `enclave` and the plugins in
// `plugin_dir` (libdds_security_auth.so, _ac, _crypto).
QosPtr SecureParticipantQos(const SecurityEnclave& enclave, const std::string& plugin_dir);

// Both: the enclave under `folder` checked at `now`, then its participant QoS with the
// plugins in `plugin_dir` (empty: DefaultSecurityPluginDir()). What a service, a test or a
// tool that joins with an identity calls.
Status LoadSecureParticipantQos(const std::string& folder, const std::string& plugin_dir,
                                std::chrono::system_clock::time_point now, QosPtr* qos);

}  // namespace mrslam::dds

#endif  // MRSLAM_COMMON_DDS_SECURITY_H_
