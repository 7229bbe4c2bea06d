#include "temp_dir.hpp"
#include "situated/model_trainer/dataset_io.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>

namespace fs = std::filesystem;
namespace mt = situated::model_trainer;

namespace {
fs::path temp(const std::string& name) { return situated::test::scratch_file(name); }
mt::SampleRecord sample(uint32_t seq) {
  mt::SampleRecord s;
  s.seq = seq;
  s.stamp = 0.15 * seq;
  s.p = {0.1, 0.5, 0.9, 0.3, 0.1};
  s.x = static_cast<uint8_t>(seq % 2);
  return s;
}
std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const mt::DatasetError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Dataset, PersistsEverySampleAcrossRestarts) {
  const fs::path p = temp("d.rec");
  {
    mt::DatasetWriter w(p.string(), 5);
    for (uint32_t i = 0; i < 3; ++i) w.append(sample(i));
  }
  {
    mt::DatasetWriter w(p.string(), 5);  // a restarted trainer
    EXPECT_EQ(w.samples(), 3u);
    w.append(sample(3));
  }
  const mt::LoadedDataset d = mt::load_dataset(p.string());
  EXPECT_EQ(d.p_dim, 5u);
  ASSERT_EQ(d.samples.size(), 4u);
  for (uint32_t i = 0; i < 4; ++i) {
    EXPECT_EQ(d.samples[i].seq, i);
    EXPECT_EQ(d.samples[i].p, sample(i).p);
    EXPECT_EQ(d.samples[i].x, i % 2);
  }
}

TEST(Dataset, BadSamplesAreRefusedAndNothingAcceptedIsLost) {
  const fs::path p = temp("bad.rec");
  mt::DatasetWriter w(p.string(), 5);
  w.append(sample(0));
  mt::SampleRecord nan = sample(1);
  nan.p[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(error_of([&] { w.append(nan); }).find("field 'p' holds NaN"), std::string::npos);
  mt::SampleRecord small = sample(1);
  small.p.pop_back();
  EXPECT_NE(error_of([&] { w.append(small); }).find("field 'p' has 4 units"), std::string::npos);
  mt::SampleRecord badx = sample(1);
  badx.x = 2;
  EXPECT_NE(error_of([&] { w.append(badx); }).find("field 'x'"), std::string::npos);
  w.append(sample(1));
  EXPECT_EQ(mt::load_dataset(p.string()).samples.size(), 2u);
}

TEST(Dataset, TornTailIsRecoveredAndAWrongHeaderIsNamed) {
  const fs::path p = temp("torn.rec");
  {
    mt::DatasetWriter w(p.string(), 5);
    for (uint32_t i = 0; i < 3; ++i) w.append(sample(i));
  }
  const std::string b = bytes_of(p);
  std::ofstream(p, std::ios::binary | std::ios::trunc) << b.substr(0, b.size() - 5);
  const mt::LoadedDataset d = mt::load_dataset(p.string());
  EXPECT_EQ(d.samples.size(), 2u);
  EXPECT_TRUE(d.torn);
  {
    mt::DatasetWriter w(p.string(), 5);
    EXPECT_TRUE(w.torn_note());
    EXPECT_EQ(w.samples(), 2u);
    w.append(sample(9));
  }
  EXPECT_EQ(mt::load_dataset(p.string()).samples.back().seq, 9u);
  const std::string e = error_of([&] { mt::DatasetWriter w(p.string(), 7); });
  EXPECT_NE(e.find("header field 'p_dim' is 5"), std::string::npos) << e;
}

TEST(Dataset, CorruptFileIsNeverOverwritten) {
  const fs::path p = temp("corrupt.rec");
  {
    mt::DatasetWriter w(p.string(), 5);
    for (uint32_t i = 0; i < 3; ++i) w.append(sample(i));
  }
  std::string b = bytes_of(p);
  b[40] ^= 0x21;
  std::ofstream(p, std::ios::binary | std::ios::trunc) << b;
  EXPECT_NE(error_of([&] { mt::load_dataset(p.string()); }).find(p.string()), std::string::npos);
  EXPECT_NE(error_of([&] { mt::DatasetWriter w(p.string(), 5); }), "");
  EXPECT_EQ(bytes_of(p), b);
}
