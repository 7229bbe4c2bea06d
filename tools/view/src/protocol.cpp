#include "situated/view/protocol.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <utility>

namespace situated::view {

namespace {
using nlohmann::json;

constexpr uint8_t kMessageDataOpcode = 0x01;        // server -> client
constexpr uint8_t kTimeOpcode = 0x02;               // server -> client
constexpr uint8_t kClientMessageDataOpcode = 0x01;  // client -> server
constexpr size_t kClientHeader = 1 + 4;             // opcode, channel id

void put_le(std::vector<uint8_t>& out, uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<uint8_t>(v >> (8 * i)));
}

uint32_t get_u32_le(std::span<const uint8_t> b) {
  return static_cast<uint32_t>(b[0]) | static_cast<uint32_t>(b[1]) << 8 | static_cast<uint32_t>(b[2]) << 16 |
         static_cast<uint32_t>(b[3]) << 24;
}

// An array field of a client message, or the error saying it is missing.
const json* array_field(const json& op, const char* name, std::vector<std::string>& errors) {
  const auto it = op.find(name);
  if (it == op.end() || !it->is_array()) {
    errors.push_back(status_message(StatusLevel::Error, std::string(op.value("op", "")) + ": '" + name +
                                                            "' must be an array"));
    return nullptr;
  }
  return &*it;
}

// An unsigned 32-bit id field, if the entry has one.
bool id_field(const json& entry, const char* name, uint32_t& id) {
  const auto it = entry.find(name);
  if (it == entry.end() || !it->is_number_unsigned() || it->get<uint64_t>() > UINT32_MAX) return false;
  id = static_cast<uint32_t>(it->get<uint64_t>());
  return true;
}
}  // namespace

std::string server_info_message(const ServerInfo& info) {
  return json{{"op", "serverInfo"},
              {"name", info.name},
              {"capabilities", info.capabilities},
              {"supportedEncodings", info.supported_encodings},
              {"metadata", json::object()},
              {"sessionId", info.session_id}}
      .dump();
}

std::string advertise_message(std::span<const Channel> channels) {
  json list = json::array();
  for (const Channel& c : channels)
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", c.encoding},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", c.schema_encoding}});
  return json{{"op", "advertise"}, {"channels", std::move(list)}}.dump();
}

std::string unadvertise_message(std::span<const uint32_t> channel_ids) {
  return json{{"op", "unadvertise"}, {"channelIds", std::vector<uint32_t>(channel_ids.begin(), channel_ids.end())}}
      .dump();
}

std::string status_message(StatusLevel level, std::string_view message) {
  return json{{"op", "status"}, {"level", static_cast<int>(level)}, {"message", std::string(message)}}.dump();
}

std::vector<uint8_t> message_data(uint32_t subscription_id, uint64_t timestamp_ns, std::span<const uint8_t> payload) {
  std::vector<uint8_t> out;
  out.reserve(1 + 4 + 8 + payload.size());
  out.push_back(kMessageDataOpcode);
  put_le(out, subscription_id, 4);
  put_le(out, timestamp_ns, 8);
  out.insert(out.end(), payload.begin(), payload.end());
  return out;
}

std::vector<uint8_t> time_message(uint64_t timestamp_ns) {
  std::vector<uint8_t> out{kTimeOpcode};
  put_le(out, timestamp_ns, 8);
  return out;
}

Session::Session(std::vector<Publishable> publishable, SessionLimits limits)
    : publishable_(std::move(publishable)), limits_(limits) {}

std::vector<std::string> Session::on_text(std::string_view text, const std::function<bool(uint32_t)>& channel_exists) {
  const json op = json::parse(text, nullptr, false);
  if (op.is_discarded() || !op.is_object())
    return {status_message(StatusLevel::Error, "malformed message: not a JSON object")};
  const auto name = op.find("op");
  if (name == op.end() || !name->is_string()) return {status_message(StatusLevel::Error, "message without an 'op'")};
  const std::string what = name->get<std::string>();
  if (what == "subscribe") return subscribe(op, channel_exists);
  if (what == "unsubscribe") return unsubscribe(op);
  if (what == "advertise") return advertise(op);
  if (what == "unadvertise") return unadvertise(op);
  return {status_message(StatusLevel::Warning, "unsupported op '" + what + "'")};
}

std::vector<std::string> Session::subscribe(const json& op, const std::function<bool(uint32_t)>& channel_exists) {
  std::vector<std::string> out;
  const json* list = array_field(op, "subscriptions", out);
  if (!list) return out;
  for (const json& s : *list) {
    uint32_t id = 0, channel = 0;
    if (!s.is_object() || !id_field(s, "id", id) || !id_field(s, "channelId", channel)) {
      out.push_back(status_message(StatusLevel::Error, "subscribe: each entry needs an 'id' and a 'channelId'"));
    } else if (subscriptions_.count(id)) {
      out.push_back(status_message(StatusLevel::Error, "subscribe: subscription " + std::to_string(id) + " exists"));
    } else if (!channel_exists(channel)) {
      out.push_back(status_message(StatusLevel::Error, "subscribe: no channel " + std::to_string(channel)));
    } else if (subscriptions_.size() >= limits_.max_subscriptions) {
      out.push_back(status_message(StatusLevel::Error, "subscribe: at most " +
                                                           std::to_string(limits_.max_subscriptions) + " subscriptions"));
    } else {
      subscriptions_[id] = channel;
    }
  }
  return out;
}

std::vector<std::string> Session::unsubscribe(const json& op) {
  std::vector<std::string> out;
  const json* list = array_field(op, "subscriptionIds", out);
  if (!list) return out;
  for (const json& s : *list) {
    const bool ok = s.is_number_unsigned() && s.get<uint64_t>() <= UINT32_MAX;
    if (!ok || !subscriptions_.erase(s.get<uint32_t>()))
      out.push_back(status_message(StatusLevel::Warning, "unsubscribe: no subscription " + s.dump()));
  }
  return out;
}

std::vector<std::string> Session::advertise(const json& op) {
  std::vector<std::string> out;
  const json* list = array_field(op, "channels", out);
  if (!list) return out;
  for (const json& c : *list) {
    uint32_t id = 0;
    const bool ok = c.is_object() && id_field(c, "id", id) && c.contains("topic") && c["topic"].is_string() &&
                    c.contains("encoding") && c["encoding"].is_string();
    if (!ok) {
      out.push_back(status_message(StatusLevel::Error, "advertise: each channel needs an 'id', a 'topic' and an 'encoding'"));
      continue;
    }
    const std::string topic = c["topic"].get<std::string>();
    const std::string schema = c.value("schemaName", std::string());
    const auto allowed = std::find_if(publishable_.begin(), publishable_.end(),
                                      [&](const Publishable& p) { return p.topic == topic; });
    if (allowed == publishable_.end()) {
      out.push_back(status_message(StatusLevel::Error, "advertise: clients may not publish on " + topic));
    } else if (c["encoding"] != "cdr") {
      out.push_back(status_message(StatusLevel::Error, "advertise: " + topic + " takes encoding cdr"));
    } else if (!schema.empty() && schema != allowed->schema_name) {
      out.push_back(status_message(StatusLevel::Error, "advertise: " + topic + " takes schema " + allowed->schema_name));
    } else if (client_channels_.size() >= limits_.max_client_channels && !client_channels_.count(id)) {
      out.push_back(status_message(StatusLevel::Error, "advertise: at most " +
                                                           std::to_string(limits_.max_client_channels) + " channels"));
    } else {
      client_channels_[id] = topic;
    }
  }
  return out;
}

std::vector<std::string> Session::unadvertise(const json& op) {
  std::vector<std::string> out;
  const json* list = array_field(op, "channelIds", out);
  if (!list) return out;
  for (const json& c : *list)
    if (!c.is_number_unsigned() || c.get<uint64_t>() > UINT32_MAX || !client_channels_.erase(c.get<uint32_t>()))
      out.push_back(status_message(StatusLevel::Warning, "unadvertise: no channel " + c.dump()));
  return out;
}

std::variant<ClientMessage, std::string> Session::on_binary(std::span<const uint8_t> data) const {
  if (data.size() < kClientHeader || data[0] != kClientMessageDataOpcode)
    return status_message(StatusLevel::Error, "binary message: not client message data (opcode 0x01, channel id, payload)");
  const uint32_t channel = get_u32_le(data.subspan(1, 4));
  const auto it = client_channels_.find(channel);
  if (it == client_channels_.end())
    return status_message(StatusLevel::Error, "client message on channel " + std::to_string(channel) + ", not advertised");
  return ClientMessage{channel, it->second, data.subspan(kClientHeader)};
}

void Session::channel_removed(uint32_t channel) {
  std::erase_if(subscriptions_, [&](const auto& s) { return s.second == channel; });
}

std::vector<uint32_t> Session::subscriptions(uint32_t channel) const {
  std::vector<uint32_t> ids;
  for (const auto& [id, c] : subscriptions_)
    if (c == channel) ids.push_back(id);
  return ids;
}

void OutQueue::push(std::vector<uint8_t> frame) {
  bytes_ += frame.size();
  frames_.push_back(std::move(frame));
  // The newest frame stays even alone over the budget: it is what the client is behind on.
  while (bytes_ > max_bytes_ && frames_.size() > 1) {
    bytes_ -= frames_.front().size();
    frames_.pop_front();
    ++dropped_;
  }
}

void OutQueue::pop() {
  bytes_ -= frames_.front().size();
  frames_.pop_front();
}

}  // namespace situated::view
