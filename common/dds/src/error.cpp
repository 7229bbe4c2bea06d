#include "situated/dds/error.hpp"

namespace situated::dds {

DdsError::DdsError(const std::string& what, dds_return_t rc) : std::runtime_error(what), code_(rc) {}

dds_return_t check(dds_return_t rc, std::string_view what) {
  if (rc < 0) {
    std::string message(what);
    message += ": ";
    message += dds_strretcode(rc);
    throw DdsError(message, rc);
  }
  return rc;
}

}  // namespace situated::dds
