#include "common/dds/security.h"

#include <dds/security/dds_security_api_defs.h>
#include <openssl/asn1.h>
#include <openssl/pem.h>
#include <openssl/x509.h>

#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <regex>
#include <sstream>

#ifndef MRSLAM_DDS_SECURITY_PLUGIN_DIR
#define MRSLAM_DDS_SECURITY_PLUGIN_DIR ""
#endif

namespace mrslam::dds {
namespace {

namespace fs = std::filesystem;

std::string FormatUtc(std::time_t t) {
  char text[32];
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return text;
}

std::string Asn1TimeText(const ASN1_TIME* time) {
  std::tm tm{};
  if (ASN1_TIME_to_tm(time, &tm) != 1) return "an unreadable date";
  return FormatUtc(timegm(&tm));
}

Status ReadFile(const std::string& path, std::string* text) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return Status::Error(path + ": missing (no such file)");
  std::ifstream in(path, std::ios::binary);
  std::ostringstream buffer;
  if (!in || !(buffer << in.rdbuf())) return Status::Error(path + ": cannot be read");
  *text = buffer.str();
  return Status::Ok();
}

// A PEM certificate valid at `now`.
Status CheckCertificate(const std::string& path, std::time_t now) {
  std::string text;
  if (Status s = ReadFile(path, &text); !s.ok()) return s;
  BIO* bio = BIO_new_mem_buf(text.data(), static_cast<int>(text.size()));
  X509* cert = PEM_read_bio_X509(bio, nullptr, nullptr, nullptr);
  BIO_free(bio);
  if (cert == nullptr) return Status::Error(path + ": not a PEM X.509 certificate");
  Status status;
  if (X509_cmp_time(X509_get0_notBefore(cert), &now) > 0) {
    status = Status::Error(path + ": not valid before " + Asn1TimeText(X509_get0_notBefore(cert)) +
                           " (is this host's clock right?)");
  } else if (X509_cmp_time(X509_get0_notAfter(cert), &now) < 0) {
    status = Status::Error(path + ": expired on " + Asn1TimeText(X509_get0_notAfter(cert)) +
                           "; re-issue it (deploy/security/make-keystore.sh, docs/security.md)");
  }
  X509_free(cert);
  return status;
}

bool ParseIsoUtc(const std::string& text, std::time_t* t) {
  std::tm tm{};
  std::istringstream in(text);
  in >> std::get_time(&tm, "%Y-%m-%dT%H:%M:%S");
  if (in.fail()) return false;
  *t = timegm(&tm);
  return true;
}

// The signed permissions' <validity> contains `now`. The signature itself is Cyclone's
// to check (against the permissions CA); this is for the message.
Status CheckPermissions(const std::string& path, std::time_t now) {
  std::string text;
  if (Status s = ReadFile(path, &text); !s.ok()) return s;
  if (text.find("<permissions>") == std::string::npos) {
    return Status::Error(path + ": not a signed permissions document (no <permissions>)");
  }
  static const std::regex kValidity(
      "<not_before>\\s*([^<\\s]+)\\s*</not_before>\\s*<not_after>\\s*([^<\\s]+)\\s*</not_after>");
  std::smatch match;
  std::time_t not_before = 0, not_after = 0;
  if (!std::regex_search(text, match, kValidity) || !ParseIsoUtc(match[1], &not_before) ||
      !ParseIsoUtc(match[2], &not_after)) {
    return Status::Error(path + ": no readable <validity> (not_before, not_after)");
  }
  if (now < not_before) {
    return Status::Error(path + ": not valid before " + FormatUtc(not_before) +
                         " (is this host's clock right?)");
  }
  if (now > not_after) {
    return Status::Error(path + ": expired on " + FormatUtc(not_after) +
                         "; re-issue it (deploy/security/make-keystore.sh, docs/security.md)");
  }
  return Status::Ok();
}

Status CheckReadable(const std::string& path) {
  std::string text;
  return ReadFile(path, &text);
}

}  // namespace

Status LoadSecurityEnclave(const std::string& folder, std::chrono::system_clock::time_point now,
                           SecurityEnclave* enclave) {
  std::error_code ec;
  const fs::path dir = fs::absolute(folder, ec);
  if (ec || !fs::is_directory(dir, ec)) {
    return Status::Error("security enclave " + folder + ": no such folder");
  }
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  SecurityEnclave e;
  e.identity_ca = (dir / "identity_ca.cert.pem").string();
  e.certificate = (dir / "cert.pem").string();
  e.private_key = (dir / "key.pem").string();
  e.permissions_ca = (dir / "permissions_ca.cert.pem").string();
  e.governance = (dir / "governance.p7s").string();
  e.permissions = (dir / "permissions.p7s").string();
  for (const Status& s : {CheckCertificate(e.identity_ca, t), CheckCertificate(e.certificate, t),
                          CheckReadable(e.private_key), CheckCertificate(e.permissions_ca, t),
                          CheckReadable(e.governance), CheckPermissions(e.permissions, t)}) {
    if (!s.ok()) return Status::Error("DDS Security: " + s.message());
  }
  *enclave = e;
  return Status::Ok();
}

std::string DefaultSecurityPluginDir() { return MRSLAM_DDS_SECURITY_PLUGIN_DIR; }

QosPtr SecureParticipantQos(const SecurityEnclave& enclave, const std::string& plugin_dir) {
  QosPtr qos(dds_create_qos());
  const auto plugin = [&](const char* name) {
    return (fs::path(plugin_dir) / ("libdds_security_" + std::string(name) + ".so")).string();
  };
  const auto file = [](const std::string& path) { return "file:" + path; };
  dds_qset_prop(qos.get(), DDS_SEC_PROP_AUTH_LIBRARY_PATH, plugin("auth").c_str());
  dds_qset_prop(qos.get(), DDS_SEC_PROP_AUTH_LIBRARY_INIT, "init_authentication");
  dds_qset_prop(qos.get(), DDS_SEC_PROP_AUTH_LIBRARY_FINALIZE, "finalize_authentication");
  dds_qset_prop(qos.get(), DDS_SEC_PROP_CRYPTO_LIBRARY_PATH, plugin("crypto").c_str());
  dds_qset_prop(qos.get(), DDS_SEC_PROP_CRYPTO_LIBRARY_INIT, "init_crypto");
  dds_qset_prop(qos.get(), DDS_SEC_PROP_CRYPTO_LIBRARY_FINALIZE, "finalize_crypto");
  dds_qset_prop(qos.get(), DDS_SEC_PROP_ACCESS_LIBRARY_PATH, plugin("ac").c_str());
  dds_qset_prop(qos.get(), DDS_SEC_PROP_ACCESS_LIBRARY_INIT, "init_access_control");
  dds_qset_prop(qos.get(), DDS_SEC_PROP_ACCESS_LIBRARY_FINALIZE, "finalize_access_control");
  dds_qset_prop(qos.get(), DDS_SEC_PROP_AUTH_IDENTITY_CA, file(enclave.identity_ca).c_str());
  dds_qset_prop(qos.get(), DDS_SEC_PROP_AUTH_IDENTITY_CERT, file(enclave.certificate).c_str());
  dds_qset_prop(qos.get(), DDS_SEC_PROP_AUTH_PRIV_KEY, file(enclave.private_key).c_str());
  dds_qset_prop(qos.get(), DDS_SEC_PROP_ACCESS_PERMISSIONS_CA,
                file(enclave.permissions_ca).c_str());
  dds_qset_prop(qos.get(), DDS_SEC_PROP_ACCESS_GOVERNANCE, file(enclave.governance).c_str());
  dds_qset_prop(qos.get(), DDS_SEC_PROP_ACCESS_PERMISSIONS, file(enclave.permissions).c_str());
  return qos;
}

Status LoadSecureParticipantQos(const std::string& folder, const std::string& plugin_dir,
                                std::chrono::system_clock::time_point now, QosPtr* qos) {
  SecurityEnclave enclave;
  if (Status s = LoadSecurityEnclave(folder, now, &enclave); !s.ok()) return s;
  const std::string plugins = plugin_dir.empty() ? DefaultSecurityPluginDir() : plugin_dir;
  if (plugins.empty()) {
    return Status::Error(
        "DDS Security: the build found no Cyclone security plugins; set dds.security.plugin_dir");
  }
  *qos = SecureParticipantQos(enclave, plugins);
  return Status::Ok();
}

}  // namespace mrslam::dds
