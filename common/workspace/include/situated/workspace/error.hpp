// The error every workspace loader throws for malformed input.
#pragma once

#include <stdexcept>
#include <string>

namespace situated::workspace {

// what() names the file and, where there is one, the offending field, e.g.
// "maps/room.yaml: field `resolution`: must be positive, got -0.05".
class WorkspaceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace situated::workspace
