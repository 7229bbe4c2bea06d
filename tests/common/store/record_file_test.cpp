#include "temp_dir.hpp"
#include "situated/store/record_file.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;
namespace st = situated::store;

namespace {
fs::path temp(const std::string& name) { return situated::test::scratch_file(name); }
std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
void put_bytes(const fs::path& p, const std::string& b) { std::ofstream(p, std::ios::binary | std::ios::trunc) << b; }
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const st::StoreError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(RecordFile, AppendsAndReadsBackAcrossReopen) {
  const fs::path p = temp("a.rec");
  {
    st::RecordWriter w(p.string());
    w.append("one");
    w.append(std::string("t\0wo", 4));
    EXPECT_EQ(w.records(), 2u);
  }
  {
    st::RecordWriter w(p.string());  // a restart appends after what is there
    EXPECT_EQ(w.records(), 2u);
    EXPECT_FALSE(w.torn_note());
    w.append("three");
  }
  const st::ReadResult r = st::read_records(p.string());
  ASSERT_EQ(r.records.size(), 3u);
  EXPECT_EQ(r.records[0], "one");
  EXPECT_EQ(r.records[1], std::string("t\0wo", 4));
  EXPECT_EQ(r.records[2], "three");
  EXPECT_FALSE(r.torn);
}

TEST(RecordFile, TornTailIsReportedAndRecoveredWithoutLosingWholeRecords) {
  const fs::path p = temp("torn.rec");
  {
    st::RecordWriter w(p.string());
    w.append("alpha");
    w.append("beta");
  }
  const std::string full = bytes_of(p);
  put_bytes(p, full.substr(0, full.size() - 2));  // the process died mid-write
  const st::ReadResult r = st::read_records(p.string());
  ASSERT_EQ(r.records.size(), 1u);
  ASSERT_TRUE(r.torn);
  EXPECT_NE(r.torn->find("offset"), std::string::npos);
  {
    st::RecordWriter w(p.string());
    ASSERT_TRUE(w.torn_note());
    EXPECT_NE(w.torn_note()->find("kept 1 whole records"), std::string::npos) << *w.torn_note();
    w.append("gamma");
  }
  const st::ReadResult r2 = st::read_records(p.string());
  ASSERT_EQ(r2.records.size(), 2u);
  EXPECT_EQ(r2.records[0], "alpha");
  EXPECT_EQ(r2.records[1], "gamma");
  // The torn bytes were kept aside, not thrown away.
  bool aside = false;
  for (const auto& e : fs::directory_iterator(p.parent_path()))
    aside = aside || e.path().filename().string().rfind("torn.rec.torn-", 0) == 0;
  EXPECT_TRUE(aside);
}

TEST(RecordFile, CorruptionInTheMiddleIsFatalAndTouchesNothing) {
  const fs::path p = temp("corrupt.rec");
  {
    st::RecordWriter w(p.string());
    w.append("aaaaaaaa");
    w.append("bbbbbbbb");
  }
  std::string b = bytes_of(p);
  b[8 + 8 + 2] ^= 0x55;  // a payload byte of the first record
  put_bytes(p, b);
  const std::string e = error_of([&] { st::read_records(p.string()); });
  EXPECT_NE(e.find(p.string()), std::string::npos) << e;
  EXPECT_NE(e.find("(CRC mismatch) at offset 8"), std::string::npos) << e;
  EXPECT_NE(error_of([&] { st::RecordWriter w(p.string()); }), "");
  EXPECT_EQ(bytes_of(p), b);  // untouched
}

TEST(RecordFile, WrongMagicAndMissingFileAreNamed) {
  const fs::path p = temp("junk.rec");
  put_bytes(p, "hello, world");
  EXPECT_NE(error_of([&] { st::read_records(p.string()); }).find("bad magic"), std::string::npos);
  const fs::path q = temp("missing.rec");
  EXPECT_NE(error_of([&] { st::read_records(q.string()); }).find(q.string()), std::string::npos);
  std::string crazy = "SITREC1\n";
  crazy += std::string("\xff\xff\xff\x7f\0\0\0\0", 8) + "xx";
  put_bytes(p, crazy);
  EXPECT_NE(error_of([&] { st::read_records(p.string()); }).find("corrupt record length"), std::string::npos);
}

TEST(SingleFile, AtomicWriteAndStrictRead) {
  const fs::path p = temp("model.ckpt");
  st::write_single(p.string(), "v1");
  st::write_single(p.string(), "version two");
  EXPECT_EQ(st::read_single(p.string()), "version two");
  EXPECT_FALSE(fs::exists(p.string() + ".tmp"));
  const std::string b = bytes_of(p);
  put_bytes(p, b.substr(0, b.size() - 3));
  EXPECT_NE(error_of([&] { st::read_single(p.string()); }).find("truncated"), std::string::npos);
}
