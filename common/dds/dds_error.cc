#include "common/dds/dds_error.h"

namespace mrslam::dds {

std::string DdsErrorMessage(const std::string& what, dds_return_t rc) {
  return what + ": " + dds_strretcode(rc < 0 ? -rc : rc);
}

DdsError::DdsError(const std::string& what, dds_return_t rc)
    : std::runtime_error(DdsErrorMessage(what, rc)), code_(rc) {}

dds_return_t CheckDds(dds_return_t rc, const std::string& what) {
  if (rc < 0) throw DdsError(what, rc);
  return rc;
}

}  // namespace mrslam::dds
