#pragma once
// The Foxglove WebSocket protocol (subprotocol foxglove.websocket.v1,
// https://github.com/foxglove/ws-protocol) as the server side of `situated view` speaks it:
// the messages it sends, and one client's session (what it subscribed to, what it advertised
// for publishing), with no socket and no DDS, so every answer is testable on its own.
//
// Server -> client: serverInfo, status, advertise, unadvertise (JSON text), message data
// (binary: opcode 0x01, u32 subscription id, u64 timestamp in ns, payload; little-endian).
// Client -> server: subscribe, unsubscribe, advertise, unadvertise (JSON text), client
// message data (binary: opcode 0x01, u32 client channel id, payload).

#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace situated::view {

inline constexpr std::string_view kSubprotocol = "foxglove.websocket.v1";

// A channel of the server: one topic as clients see it.
struct Channel {
  uint32_t id = 0;
  std::string topic;            // full ROS name, "/robot1/scan"
  std::string encoding;         // message encoding, "cdr"
  std::string schema_name;      // "sensor_msgs::msg::dds_::LaserScan_"
  std::string schema;           // the schema text (the project's IDL)
  std::string schema_encoding;  // "omgidl"
};

struct ServerInfo {
  std::string name;                              // shown by the client
  std::vector<std::string> capabilities;         // "clientPublish", ...
  std::vector<std::string> supported_encodings;  // what clients may publish in: "cdr"
  std::string session_id;                        // changes when the server restarts
};

enum class StatusLevel : int { Info = 0, Warning = 1, Error = 2 };

std::string server_info_message(const ServerInfo& info);
std::string advertise_message(std::span<const Channel> channels);
std::string unadvertise_message(std::span<const uint32_t> channel_ids);
std::string status_message(StatusLevel level, std::string_view message);
std::vector<uint8_t> message_data(uint32_t subscription_id, uint64_t timestamp_ns, std::span<const uint8_t> payload);
// The server's current time (capability "time"): opcode 0x02, u64 timestamp in ns.
std::vector<uint8_t> time_message(uint64_t timestamp_ns);

// A topic clients may publish on (with encoding cdr and this schema).
struct Publishable {
  std::string topic;        // full ROS name, "/goal"
  std::string schema_name;  // "situated_msgs::msg::dds_::Goal_"
};

// A client's message to publish: its bytes stay in the frame they came in.
struct ClientMessage {
  uint32_t channel = 0;  // the client's channel id
  std::string topic;
  std::span<const uint8_t> payload;
};

struct SessionLimits {
  size_t max_subscriptions = 256;     // per client
  size_t max_client_channels = 16;    // per client
};

// One connected client. on_text/on_binary answer its messages; errors come back as status
// messages, never as exceptions, so a bad client cannot stop the server.
class Session {
 public:
  explicit Session(std::vector<Publishable> publishable, SessionLimits limits = {});

  // A JSON text message. channel_exists(id) says whether the server has that channel now.
  // Returns the status messages to send back (empty: all was well).
  std::vector<std::string> on_text(std::string_view text, const std::function<bool(uint32_t)>& channel_exists);
  // A binary message: a client message to publish, or the status message saying why not.
  std::variant<ClientMessage, std::string> on_binary(std::span<const uint8_t> data) const;
  // The server's channel is gone: its subscriptions end.
  void channel_removed(uint32_t channel);

  // This client's subscription ids on a channel (in id order).
  std::vector<uint32_t> subscriptions(uint32_t channel) const;
  size_t subscription_count() const { return subscriptions_.size(); }
  size_t client_channel_count() const { return client_channels_.size(); }

 private:
  std::vector<std::string> subscribe(const nlohmann::json& op, const std::function<bool(uint32_t)>& channel_exists);
  std::vector<std::string> unsubscribe(const nlohmann::json& op);
  std::vector<std::string> advertise(const nlohmann::json& op);
  std::vector<std::string> unadvertise(const nlohmann::json& op);

  std::vector<Publishable> publishable_;
  SessionLimits limits_;
  std::map<uint32_t, uint32_t> subscriptions_;         // subscription id -> server channel id
  std::map<uint32_t, std::string> client_channels_;    // client channel id -> topic
};

// The message frames waiting for one client. A client that does not read must neither grow the
// server's memory nor hold up the others: beyond max_bytes the oldest frames are dropped (a
// viewer wants the newest state), and dropped() counts them.
class OutQueue {
 public:
  explicit OutQueue(size_t max_bytes) : max_bytes_(max_bytes) {}
  void push(std::vector<uint8_t> frame);
  bool empty() const { return frames_.empty(); }
  const std::vector<uint8_t>& front() const { return frames_.front(); }
  void pop();
  size_t bytes() const { return bytes_; }
  uint64_t dropped() const { return dropped_; }

 private:
  size_t max_bytes_;
  std::deque<std::vector<uint8_t>> frames_;
  size_t bytes_ = 0;
  uint64_t dropped_ = 0;
};

}  // namespace situated::view
