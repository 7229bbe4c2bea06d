#pragma once
// Errors of the Cyclone DDS C API as C++ exceptions.

#include <dds/dds.h>

#include <stdexcept>
#include <string>
#include <string_view>

namespace situated::dds {

// A failed DDS call: what() is "<what>: <dds_strretcode(rc)>", code() the DDS_RETCODE_* value.
class DdsError : public std::runtime_error {
 public:
  DdsError(const std::string& what, dds_return_t rc);
  dds_return_t code() const { return code_; }

 private:
  dds_return_t code_;
};

// Every DDS return code goes through here: throws DdsError("<what>: <dds_strretcode(rc)>", rc)
// if rc < 0, returns rc otherwise (entity handles and counts pass through unchanged).
dds_return_t check(dds_return_t rc, std::string_view what);

}  // namespace situated::dds
