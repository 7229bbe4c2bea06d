#include "situated/view/protocol.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <set>

namespace situated::view {
namespace {

using nlohmann::json;

const std::set<uint32_t> kChannels{1, 2, 3};
bool exists(uint32_t id) { return kChannels.count(id) > 0; }

Session goal_session(SessionLimits limits = {}) {
  return Session({{"/goal", "situated_msgs::msg::dds_::Goal_"}}, limits);
}

json level_of(const std::string& status) { return json::parse(status)["level"]; }

TEST(ViewProtocol, ServerMessagesCarryTheFieldsOfTheSpec) {
  const json info = json::parse(server_info_message({"situated view", {"clientPublish"}, {"cdr"}, "s1"}));
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_EQ(info["capabilities"], json::array({"clientPublish"}));
  EXPECT_EQ(info["supportedEncodings"], json::array({"cdr"}));
  EXPECT_EQ(info["sessionId"], "s1");
  const std::vector<Channel> channels{{7, "/scan", "cdr", "sensor_msgs::msg::dds_::LaserScan_", "module ...", "omgidl"}};
  const json adv = json::parse(advertise_message(channels));
  ASSERT_EQ(adv["channels"].size(), 1u);
  EXPECT_EQ(adv["channels"][0]["id"], 7);
  EXPECT_EQ(adv["channels"][0]["schemaEncoding"], "omgidl");
  EXPECT_EQ(adv["channels"][0]["schemaName"], "sensor_msgs::msg::dds_::LaserScan_");
  const std::vector<uint32_t> gone{7, 9};
  EXPECT_EQ(json::parse(unadvertise_message(gone))["channelIds"], json::array({7, 9}));
  EXPECT_EQ(level_of(status_message(StatusLevel::Warning, "x")), 1);
}

TEST(ViewProtocol, MessageDataIsLittleEndianAfterItsOpcode) {
  const std::vector<uint8_t> payload{0xAA, 0xBB};
  const std::vector<uint8_t> frame = message_data(0x01020304u, 0x1122334455667788ull, payload);
  const std::vector<uint8_t> expected{0x01, 0x04, 0x03, 0x02, 0x01, 0x88, 0x77, 0x66, 0x55,
                                      0x44, 0x33, 0x22, 0x11, 0xAA, 0xBB};
  EXPECT_EQ(frame, expected);
}

TEST(ViewProtocol, TimeIsItsOpcodeAndEightBytes) {
  const std::vector<uint8_t> expected{0x02, 0x08, 0x07, 0x06, 0x05, 0x04, 0x03, 0x02, 0x01};
  EXPECT_EQ(time_message(0x0102030405060708ull), expected);
}

TEST(ViewProtocol, SubscribesAndUnsubscribesPerChannel) {
  Session s = goal_session();
  EXPECT_TRUE(s.on_text(R"({"op":"subscribe","subscriptions":[{"id":5,"channelId":2},{"id":6,"channelId":2}]})", exists).empty());
  EXPECT_EQ(s.subscriptions(2), (std::vector<uint32_t>{5, 6}));
  EXPECT_TRUE(s.subscriptions(1).empty());
  EXPECT_TRUE(s.on_text(R"({"op":"unsubscribe","subscriptionIds":[5]})", exists).empty());
  EXPECT_EQ(s.subscriptions(2), (std::vector<uint32_t>{6}));
  s.channel_removed(2);
  EXPECT_EQ(s.subscription_count(), 0u);
}

TEST(ViewProtocol, BadClientMessagesGetAStatusAndChangeNothing) {
  Session s = goal_session();
  const char* bad[] = {
      "not json",
      "[1,2]",
      R"({"no":"op"})",
      R"({"op":"subscribe"})",
      R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":99}]})",
      R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})",
      R"({"op":"subscribe","subscriptions":[{"id":4294967296,"channelId":1}]})",
      R"({"op":"subscribe","subscriptions":["x"]})",
  };
  for (const char* text : bad) {
    const std::vector<std::string> reply = s.on_text(text, exists);
    ASSERT_EQ(reply.size(), 1u) << text;
    EXPECT_EQ(level_of(reply[0]), 2) << text;
  }
  EXPECT_EQ(s.subscription_count(), 0u);
  ASSERT_EQ(s.on_text(R"({"op":"fly"})", exists).size(), 1u);
  EXPECT_EQ(level_of(s.on_text(R"({"op":"unsubscribe","subscriptionIds":[3]})", exists).at(0)), 1);
  // A subscription id is taken once.
  EXPECT_TRUE(s.on_text(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":1}]})", exists).empty());
  EXPECT_EQ(s.on_text(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":3}]})", exists).size(), 1u);
  EXPECT_EQ(s.subscriptions(1), (std::vector<uint32_t>{1}));
  EXPECT_TRUE(s.subscriptions(3).empty());
}

TEST(ViewProtocol, SubscriptionsAreBounded) {
  Session s = goal_session({.max_subscriptions = 2, .max_client_channels = 1});
  const auto reply = s.on_text(
      R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":1},{"id":2,"channelId":2},{"id":3,"channelId":3}]})", exists);
  EXPECT_EQ(reply.size(), 1u);
  EXPECT_EQ(s.subscription_count(), 2u);
}

TEST(ViewProtocol, ClientsPublishOnlyWhatIsAllowedAndAdvertised) {
  Session s = goal_session();
  EXPECT_EQ(s.on_text(R"({"op":"advertise","channels":[{"id":1,"topic":"/plan","encoding":"cdr"}]})", exists).size(), 1u);
  EXPECT_EQ(s.on_text(R"({"op":"advertise","channels":[{"id":1,"topic":"/goal","encoding":"json"}]})", exists).size(), 1u);
  EXPECT_EQ(s.on_text(R"({"op":"advertise","channels":[{"id":1,"topic":"/goal","encoding":"cdr","schemaName":"X"}]})", exists).size(), 1u);
  EXPECT_EQ(s.client_channel_count(), 0u);
  const std::vector<uint8_t> frame{0x01, 0x01, 0x00, 0x00, 0x00, 0xDE, 0xAD};
  EXPECT_TRUE(std::holds_alternative<std::string>(s.on_binary(frame)));  // not advertised yet
  EXPECT_TRUE(s.on_text(
      R"({"op":"advertise","channels":[{"id":1,"topic":"/goal","encoding":"cdr","schemaName":"situated_msgs::msg::dds_::Goal_"}]})",
      exists).empty());
  const auto message = s.on_binary(frame);
  ASSERT_TRUE(std::holds_alternative<ClientMessage>(message));
  const ClientMessage& m = std::get<ClientMessage>(message);
  EXPECT_EQ(m.topic, "/goal");
  EXPECT_EQ(m.channel, 1u);
  EXPECT_EQ(std::vector<uint8_t>(m.payload.begin(), m.payload.end()), (std::vector<uint8_t>{0xDE, 0xAD}));
  EXPECT_TRUE(std::holds_alternative<std::string>(s.on_binary(std::vector<uint8_t>{0x01, 0x01})));  // too short
  EXPECT_TRUE(std::holds_alternative<std::string>(s.on_binary(std::vector<uint8_t>{0x02, 1, 0, 0, 0})));  // opcode
  EXPECT_TRUE(s.on_text(R"({"op":"unadvertise","channelIds":[1]})", exists).empty());
  EXPECT_TRUE(std::holds_alternative<std::string>(s.on_binary(frame)));
}

TEST(ViewProtocol, AClientsQueueDropsItsOldestFramesBeyondItsBudget) {
  OutQueue q(10);
  q.push({1, 1, 1, 1});
  q.push({2, 2, 2, 2});
  EXPECT_EQ(q.bytes(), 8u);
  EXPECT_EQ(q.dropped(), 0u);
  q.push({3, 3, 3, 3});  // 12 > 10: the oldest goes
  EXPECT_EQ(q.bytes(), 8u);
  EXPECT_EQ(q.dropped(), 1u);
  EXPECT_EQ(q.front(), (std::vector<uint8_t>{2, 2, 2, 2}));
  q.push(std::vector<uint8_t>(20, 4));  // alone over the budget: kept, everything older dropped
  EXPECT_EQ(q.dropped(), 3u);
  EXPECT_EQ(q.bytes(), 20u);
  EXPECT_EQ(q.front().size(), 20u);
  q.pop();
  EXPECT_TRUE(q.empty());
  EXPECT_EQ(q.bytes(), 0u);
}

}  // namespace
}  // namespace situated::view
