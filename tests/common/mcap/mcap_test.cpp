// Unit tests of situated_mcap: round trip, layout of the file, and clear errors for truncated,
// corrupt and foreign files.
#include "situated/mcap/mcap.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace mcap = situated::mcap;
namespace fs = std::filesystem;

namespace {

// A fresh folder for this test under the build tree's test-runs/.
fs::path test_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path p = fs::path(SITUATED_BIN_DIR) / ".." / "test-runs" / "mcap_test" /
                     (std::string(info->test_suite_name()) + "." + info->name() + "." +
                      std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::vector<uint8_t> read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const fs::path& p, const std::vector<uint8_t>& b) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

std::vector<uint8_t> payload(size_t n, uint8_t seed) {
  std::vector<uint8_t> v;
  v.reserve(n);
  for (size_t i = 0; i < n; ++i) v.push_back(static_cast<uint8_t>(seed + 7 * i));
  return v;
}

const std::string kIdl = "module m { @final struct A { int32 x; }; };";

// Writes a file with two schemas, three channels and `n` messages cycling over them; small
// chunks so there are several.
struct Written {
  std::vector<mcap::Message> messages;
  mcap::Statistics stats;
};
Written write_sample(const fs::path& file, size_t n, uint64_t chunk_bytes = 300) {
  mcap::Writer w(file.string(), {.profile = "", .library = "mcap_test", .chunk_bytes = chunk_bytes});
  const std::vector<uint8_t> idl(kIdl.begin(), kIdl.end());
  const uint16_t s1 = w.add_schema("m::A", "omgidl", idl);
  const uint16_t s2 = w.add_schema("m::B", "omgidl", {});
  std::vector<uint16_t> channels{w.add_channel(s1, "/a", "cdr", {{"k", "v"}}),
                                 w.add_channel(s2, "/b", "cdr"), w.add_channel(0, "/raw", "")};
  Written out;
  for (size_t i = 0; i < n; ++i) {
    mcap::Message m;
    m.channel_id = channels[i % channels.size()];
    m.sequence = static_cast<uint32_t>(i);
    m.log_time_ns = 1'000'000'000ull + 10 * i;
    m.publish_time_ns = 999'000'000ull + 10 * i;
    m.data = payload(i % 50, static_cast<uint8_t>(i));
    w.write(m.channel_id, m.sequence, m.log_time_ns, m.publish_time_ns, m.data);
    out.messages.push_back(m);
  }
  w.close();
  out.stats = w.statistics();
  return out;
}

std::vector<mcap::Message> read_all(mcap::Reader& r) {
  std::vector<mcap::Message> v;
  mcap::Message m;
  while (r.next(m)) v.push_back(m);
  return v;
}

// Expects `f` to throw mcap::FormatError whose message contains each of `parts`.
template <class F>
void expect_format_error(F f, const std::vector<std::string>& parts) {
  try {
    f();
    FAIL() << "no FormatError";
  } catch (const mcap::FormatError& e) {
    for (const std::string& p : parts) {
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos)
          << "'" << p << "' not in: " << e.what();
    }
  }
}

}  // namespace

TEST(McapRoundTrip, MessagesSchemasChannelsAndStatisticsComeBack) {
  const fs::path file = test_dir() / "a.mcap";
  const Written written = write_sample(file, 100);

  mcap::Reader r(file.string());
  EXPECT_EQ(r.header().library, "mcap_test");
  EXPECT_EQ(r.header().profile, "");
  ASSERT_TRUE(r.has_summary());
  // The summary gives schemas and channels before any message is read.
  ASSERT_EQ(r.schemas().size(), 2u);
  EXPECT_EQ(r.schemas().at(1).name, "m::A");
  EXPECT_EQ(r.schemas().at(1).encoding, "omgidl");
  EXPECT_EQ(std::string(r.schemas().at(1).data.begin(), r.schemas().at(1).data.end()), kIdl);
  EXPECT_TRUE(r.schemas().at(2).data.empty());
  ASSERT_EQ(r.channels().size(), 3u);
  EXPECT_EQ(r.channels().at(0).topic, "/a");
  EXPECT_EQ(r.channels().at(0).schema_id, 1);
  EXPECT_EQ(r.channels().at(0).message_encoding, "cdr");
  EXPECT_EQ(r.channels().at(0).metadata, (mcap::StringMap{{"k", "v"}}));
  EXPECT_EQ(r.channels().at(2).schema_id, 0);

  ASSERT_TRUE(r.statistics().has_value());
  const mcap::Statistics& s = *r.statistics();
  EXPECT_EQ(s.message_count, 100u);
  EXPECT_EQ(s.schema_count, 2u);
  EXPECT_EQ(s.channel_count, 3u);
  EXPECT_GT(s.chunk_count, 3u) << "300-byte chunks: several";
  EXPECT_EQ(s.chunk_count, written.stats.chunk_count);
  EXPECT_EQ(r.chunk_index_count(), s.chunk_count);
  EXPECT_EQ(s.message_start_time_ns, 1'000'000'000ull);
  EXPECT_EQ(s.message_end_time_ns, 1'000'000'000ull + 990);
  EXPECT_EQ(s.channel_message_counts, (std::map<uint16_t, uint64_t>{{0, 34}, {1, 33}, {2, 33}}));

  const std::vector<mcap::Message> back = read_all(r);
  ASSERT_EQ(back.size(), written.messages.size());
  for (size_t i = 0; i < back.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(back[i].channel_id, written.messages[i].channel_id);
    EXPECT_EQ(back[i].sequence, written.messages[i].sequence);
    EXPECT_EQ(back[i].log_time_ns, written.messages[i].log_time_ns);
    EXPECT_EQ(back[i].publish_time_ns, written.messages[i].publish_time_ns);
    EXPECT_EQ(back[i].data, written.messages[i].data);
  }
  mcap::Message m;
  EXPECT_FALSE(r.next(m)) << "stays at the end";
}

TEST(McapRoundTrip, EmptyFileHasHeaderSummaryAndFooter) {
  const fs::path file = test_dir() / "empty.mcap";
  { mcap::Writer w(file.string()); }  // the destructor closes it
  mcap::Reader r(file.string());
  EXPECT_EQ(r.header().library, "situated_mcap");
  ASSERT_TRUE(r.statistics().has_value());
  EXPECT_EQ(r.statistics()->message_count, 0u);
  EXPECT_EQ(r.statistics()->chunk_count, 0u);
  EXPECT_TRUE(read_all(r).empty());
}

TEST(McapLayout, StartsAndEndsWithMagicAndFooterLocatesTheSummary) {
  const fs::path file = test_dir() / "a.mcap";
  write_sample(file, 10);
  const std::vector<uint8_t> b = read_bytes(file);
  ASSERT_GT(b.size(), 16u + 29u);
  EXPECT_TRUE(std::equal(mcap::kMagic.begin(), mcap::kMagic.end(), b.begin()));
  EXPECT_TRUE(std::equal(mcap::kMagic.begin(), mcap::kMagic.end(), b.end() - 8));
  EXPECT_EQ(b[8], 0x01) << "Header first";
  const size_t footer = b.size() - 8 - 29;
  EXPECT_EQ(b[footer], 0x02);
  uint64_t summary_start = 0;
  for (int i = 0; i < 8; ++i) summary_start |= uint64_t{b[footer + 9 + i]} << (8 * i);
  ASSERT_LT(summary_start, footer);
  EXPECT_EQ(b[summary_start], 0x03) << "summary starts with the Schema records";
  // Data End (opcode 0x0F, 4-byte content) right before the summary.
  EXPECT_EQ(b[summary_start - 13], 0x0F);
  // Its CRC covers everything from the leading magic up to the Data End record.
  uint32_t stored = 0;
  for (int i = 0; i < 4; ++i) stored |= uint32_t{b[summary_start - 4 + i]} << (8 * i);
  EXPECT_EQ(stored, mcap::crc32({b.data(), summary_start - 13}));
}

TEST(McapCrc, KnownValue) {
  const std::string s = "123456789";
  EXPECT_EQ(mcap::crc32({reinterpret_cast<const uint8_t*>(s.data()), s.size()}), 0xCBF43926u);
}

TEST(McapErrors, MissingFileNamesIt) {
  const fs::path file = test_dir() / "nope.mcap";
  expect_format_error([&] { mcap::Reader r(file.string()); }, {file.string(), "cannot open"});
}

TEST(McapErrors, WrongMagicNamesFileAndOffsetZero) {
  const fs::path file = test_dir() / "png.mcap";
  write_bytes(file, {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0, 0, 0, 0});
  expect_format_error([&] { mcap::Reader r(file.string()); },
                      {file.string(), "offset 0", "wrong magic", "89 50 4e 47"});
}

TEST(McapErrors, TruncatedFileNamesFileAndOffset) {
  const fs::path dir = test_dir();
  const fs::path good = dir / "good.mcap";
  write_sample(good, 40);
  const std::vector<uint8_t> b = read_bytes(good);
  // Cut anywhere: at the end of the header, in the middle of the data, just before the end.
  for (const size_t keep : {size_t{20}, b.size() / 2, b.size() - 1}) {
    SCOPED_TRACE(keep);
    const fs::path cut = dir / ("cut" + std::to_string(keep) + ".mcap");
    write_bytes(cut, {b.begin(), b.begin() + static_cast<long>(keep)});
    expect_format_error([&] { mcap::Reader r(cut.string()); },
                        {cut.string(), "offset", "truncated"});
  }
}

TEST(McapErrors, CorruptChunkFailsItsCrcNamingTheChunkOffset) {
  const fs::path dir = test_dir();
  const fs::path file = dir / "a.mcap";
  write_sample(file, 40, /*chunk_bytes=*/1 << 20);  // one chunk
  std::vector<uint8_t> b = read_bytes(file);
  // The first record after the header is the chunk; flip a byte inside its records.
  const size_t header_len = b[9] | size_t{b[10]} << 8;
  const size_t chunk_at = 8 + 9 + header_len;
  ASSERT_EQ(b[chunk_at], 0x06);
  b[chunk_at + 200] ^= 0xff;
  write_bytes(file, b);
  mcap::Reader r(file.string());  // the summary is intact
  expect_format_error([&] { read_all(r); },
                      {file.string(), "offset " + std::to_string(chunk_at), "Chunk CRC mismatch"});
}

TEST(McapErrors, CorruptSummaryFailsItsCrc) {
  const fs::path file = test_dir() / "a.mcap";
  write_sample(file, 10);
  std::vector<uint8_t> b = read_bytes(file);
  b[b.size() - 8 - 29 - 5] ^= 0x01;  // inside the last Summary Offset record
  write_bytes(file, b);
  expect_format_error([&] { mcap::Reader r(file.string()); }, {file.string(), "summary CRC mismatch"});
}

TEST(McapErrors, CorruptRecordLengthIsNamed) {
  const fs::path file = test_dir() / "a.mcap";
  write_sample(file, 10, 1 << 20);
  std::vector<uint8_t> b = read_bytes(file);
  const size_t header_len = b[9] | size_t{b[10]} << 8;
  const size_t chunk_at = 8 + 9 + header_len;
  b[chunk_at + 8] = 0x7f;  // the chunk's length: absurdly large
  write_bytes(file, b);
  mcap::Reader r(file.string());
  expect_format_error([&] { read_all(r); },
                      {file.string(), "offset " + std::to_string(chunk_at), "Chunk record"});
}

TEST(McapWriterErrors, UnknownChannelAndSchemaAreRejected) {
  const fs::path file = test_dir() / "a.mcap";
  mcap::Writer w(file.string());
  EXPECT_THROW(w.add_channel(3, "/x", "cdr"), std::invalid_argument);
  const std::vector<uint8_t> d{1, 2};
  EXPECT_THROW(w.write(0, 0, 0, 0, d), std::invalid_argument);
}

TEST(McapWriterErrors, UncreatableFileNamesIt) {
  const fs::path file = test_dir() / "no-such-dir" / "a.mcap";
  expect_format_error([&] { mcap::Writer w(file.string()); }, {file.string(), "cannot create"});
}

TEST(McapErrors, CorruptMessageIndexFailsTheDataSectionCrc) {
  const fs::path file = test_dir() / "a.mcap";
  write_sample(file, 10, 1 << 20);  // one chunk, then its Message Index records
  std::vector<uint8_t> b = read_bytes(file);
  const size_t header_len = b[9] | size_t{b[10]} << 8;
  const size_t chunk_at = 8 + 9 + header_len;
  uint64_t chunk_len = 0;
  for (int i = 0; i < 8; ++i) chunk_len |= uint64_t{b[chunk_at + 1 + i]} << (8 * i);
  const size_t index_at = chunk_at + 9 + chunk_len;
  ASSERT_EQ(b[index_at], 0x07) << "a Message Index after the chunk";
  b[index_at + 9 + 2 + 4] ^= 0x01;  // the first entry's log time
  write_bytes(file, b);
  mcap::Reader r(file.string());
  mcap::Message m;
  size_t messages = 0;
  expect_format_error(
      [&] {
        while (r.next(m)) ++messages;
      },
      {file.string(), "offset", "data section CRC mismatch"});
  EXPECT_EQ(messages, 10u) << "the messages are intact; the CRC is checked at Data End";
}
