#pragma once
// The IDL of every message type, as one self-contained text: idl/ros2_msgs.idl followed by
// idl/situated_msgs.idl without its #include line, embedded at build time. It is the schema
// that `situated record` writes for every channel (MCAP schema encoding "omgidl").

#include <string_view>

namespace situated::msgs {

std::string_view idl_text();

}  // namespace situated::msgs
