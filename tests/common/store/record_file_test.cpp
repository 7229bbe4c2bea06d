#include "temp_dir.hpp"
#include "situated/store/record_file.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <csignal>
#include <string>
#include <vector>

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

// A full disk, made with the file-size limit (a write beyond it fails with EFBIG after writing
// what fits): the append that fails leaves no part of its record behind, so the appends after
// the disk has room again follow the last whole record and every accepted record reads back.
TEST(RecordFile, AFailedAppendOnAFullDiskLeavesTheFileWhole) {
  const fs::path p = temp("full.rec");
  fs::remove(p);
  const std::string payload(100, 'x');
  rlimit old{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  std::vector<std::string> accepted;
  std::string error;
  {
    st::RecordWriter w(p.string());
    rlimit small = old;
    small.rlim_cur = fs::file_size(p) + 3 * 108 + 50;  // room for three records and part of a fourth
    ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
    for (int i = 0; i < 10 && error.empty(); ++i) {
      const std::string rec = payload + std::to_string(i);
      try {
        w.append(rec);
        accepted.push_back(rec);
      } catch (const st::StoreError& e) {
        error = e.what();
      }
    }
    ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &old), 0);
    EXPECT_EQ(accepted.size(), 3u);
    EXPECT_NE(error.find(p.string()), std::string::npos) << error;
    EXPECT_NE(error.find("write failed"), std::string::npos) << error;
    const std::string more = payload + "after";
    w.append(more);  // the disk has room again
    accepted.push_back(more);
    EXPECT_EQ(w.records(), accepted.size());
  }
  std::signal(SIGXFSZ, old_handler);
  const st::ReadResult r = st::read_records(p.string());
  EXPECT_FALSE(r.torn.has_value()) << *r.torn;
  EXPECT_EQ(r.records, accepted);
  EXPECT_EQ(r.valid_bytes, fs::file_size(p));
}
