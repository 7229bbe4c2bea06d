// SerializedReader / SerializedWriter: samples as CDR bytes, in one process. DDS domain 64.
#include "situated/dds/dds.hpp"
#include "situated/msgs/borrow.hpp"
#include "situated/msgs/json.hpp"
#include "situated/msgs/topics.hpp"
#include "situated/msgs/types.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <limits>
#include <string>
#include <vector>

namespace dds = situated::dds;
namespace msgs = situated::msgs;
namespace topics = situated::msgs::topics;
using json = nlohmann::json;
using namespace std::chrono_literals;
using situated::test::eventually;
using situated::test::unique_name;

namespace {

constexpr dds_domainid_t kDomain = 64;
const dds::QosProfile kQos = dds::QosProfile::event();

msgs::LaserScan make_scan(std::vector<float>& ranges, const std::string& frame) {
  msgs::LaserScan s{};
  s.header.stamp.sec = 12;
  s.header.stamp.nanosec = 345;
  msgs::borrow(s.header.frame_id, frame);
  s.angle_min = -1.0f;
  s.angle_increment = 0.125f;
  s.range_max = 8.0f;
  msgs::borrow(s.ranges, ranges);
  return s;
}

// The CDR bytes of one LaserScan, as a SerializedReader receives them.
std::vector<uint8_t> scan_bytes(const dds::Participant& p, const msgs::LaserScan& scan) {
  const std::string name = "rt/" + unique_name("ser_src");
  dds::Writer<msgs::LaserScan> writer(p, name, kQos);
  dds::SerializedReader reader(p, &sensor_msgs_msg_dds__LaserScan__desc, name, kQos);
  EXPECT_TRUE(writer.wait_for_matched(1, 10s));
  writer.write(scan);
  std::vector<uint8_t> bytes;
  EXPECT_TRUE(eventually([&] {
    reader.take_each([&](std::span<const uint8_t> cdr, const dds_sample_info_t&) {
      bytes.assign(cdr.begin(), cdr.end());
    });
    return !bytes.empty();
  }));
  return bytes;
}

}  // namespace

TEST(Serialized, BytesAreCdrWithHeaderAndWriteBackAsTheSameSample) {
  const dds::Participant p(kDomain);
  std::vector<float> ranges{1.0f, std::numeric_limits<float>::infinity(), 2.5f};
  const std::string frame = "laser";
  const msgs::LaserScan scan = make_scan(ranges, frame);
  const std::vector<uint8_t> bytes = scan_bytes(p, scan);
  ASSERT_GE(bytes.size(), 4u);
  EXPECT_EQ(bytes[0], 0x00);
  EXPECT_EQ(bytes[1], 0x01) << "CDR_LE: XCDR1, little-endian";
  // Header (4) + stamp (8) + frame_id (4 + 6) + padding (2) + 7 floats (28) + ranges (4 + 12)
  // + intensities (4).
  EXPECT_EQ(bytes.size(), 4u + 8 + 10 + 2 + 28 + 16 + 4);

  const std::string name = "rt/" + unique_name("ser_dst");
  dds::SerializedWriter writer(p, &sensor_msgs_msg_dds__LaserScan__desc, name, kQos);
  dds::Reader<msgs::LaserScan> reader(p, name, kQos);
  ASSERT_TRUE(writer.wait_for_matched(1, 10s));
  writer.write(bytes);
  json got;
  ASSERT_TRUE(eventually([&] {
    reader.take_each([&](const msgs::LaserScan& s) { got = s; });
    return !got.is_null();
  }));
  EXPECT_EQ(got, json(scan));
}

TEST(Serialized, InvalidBytesAreRefusedSayingWhy) {
  const dds::Participant p(kDomain);
  std::vector<float> ranges{1.0f, 2.0f, 3.0f, 4.0f};
  const std::string frame = "laser";
  const std::vector<uint8_t> bytes = scan_bytes(p, make_scan(ranges, frame));
  ASSERT_FALSE(bytes.empty());
  dds::SerializedWriter writer(p, &sensor_msgs_msg_dds__LaserScan__desc, "rt/" + unique_name("ser_bad"), kQos);

  const auto message_of = [&](const std::vector<uint8_t>& b) -> std::string {
    try {
      writer.write(b);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message_of({0, 1}).find("shorter than the 4-byte encapsulation header"), std::string::npos);
  std::vector<uint8_t> other = bytes;
  other[1] = 0x03;  // PL_CDR_LE: the encoding of mutable types
  EXPECT_NE(message_of(other).find("unsupported encapsulation identifier"), std::string::npos);
  // Cut inside the ranges sequence: its length says 4 floats.
  const std::vector<uint8_t> cut(bytes.begin(), bytes.end() - 12);
  const std::string cut_error = message_of(cut);
  EXPECT_NE(cut_error.find("not a valid sample"), std::string::npos) << cut_error;
  EXPECT_NE(cut_error.find("sensor_msgs::msg::dds_::LaserScan_"), std::string::npos) << cut_error;
}
