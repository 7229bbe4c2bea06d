#include "situated/dds/config.hpp"

#include <stdexcept>

namespace situated::dds {
namespace {

// Appends the non-empty '/'-separated segments of `name` to `out`, each preceded by '/'.
// Returns the number of segments appended.
size_t append_segments(std::string& out, std::string_view name) {
  size_t count = 0;
  while (!name.empty()) {
    const size_t slash = name.find('/');
    const std::string_view segment = name.substr(0, slash);
    if (!segment.empty()) {
      out += '/';
      out += segment;
      ++count;
    }
    if (slash == std::string_view::npos) break;
    name.remove_prefix(slash + 1);
  }
  return count;
}

}  // namespace

std::string ros_topic_name(std::string_view ns, std::string_view ros_name) {
  std::string path;
  append_segments(path, ns);
  if (append_segments(path, ros_name) == 0) {
    throw std::invalid_argument("ros_topic_name: empty topic name '" + std::string(ros_name) +
                                "'");
  }
  return "rt" + path;
}

}  // namespace situated::dds
