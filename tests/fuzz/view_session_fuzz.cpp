// One client of `situated view`: a sequence of text and binary WebSocket messages, each
// [u8 kind][u16 length][bytes]. A session answers bad messages with status messages and never
// throws.
#include <string_view>

#include "fuzz_input.hpp"
#include "situated/view/protocol.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace situated;
  view::Session session({{"/goal", "situated_msgs::msg::dds_::Goal_"}}, view::SessionLimits{8, 4});
  const auto channel_exists = [](uint32_t id) { return id < 4; };
  const std::span<const uint8_t> bytes(data, size);
  size_t off = 0;
  while (off + 3 <= size) {
    const uint8_t kind = bytes[off++];
    const std::span<const uint8_t> m = fuzz::take_chunk(bytes, off);
    if (kind % 3 == 0) {
      session.on_text(std::string_view(reinterpret_cast<const char*>(m.data()), m.size()), channel_exists);
    } else if (kind % 3 == 1) {
      session.on_binary(m);
    } else {
      session.channel_removed(kind / 3);
    }
  }
  return 0;
}
