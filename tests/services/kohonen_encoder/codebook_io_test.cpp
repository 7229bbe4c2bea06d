#include "temp_dir.hpp"
#include "situated/kohonen_encoder/codebook_io.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "learning.pb.h"
#include "situated/som/lattice.hpp"
#include "situated/store/record_file.hpp"

namespace fs = std::filesystem;
namespace ke = situated::kohonen_encoder;

namespace {
fs::path temp(const std::string& name) { return situated::test::scratch_file(name); }
ke::StoredCodebook sample() {
  ke::StoredCodebook c;
  c.codebook.shape.dims = 3;
  c.codebook.shape.side = 6;
  c.codebook.weights = Eigen::MatrixXd::Random(situated::som::node_count(c.codebook.shape), 24);
  c.quantization_error = 0.2;
  c.topographic_error = 0.05;
  c.samples = 193;
  c.seed = 9;
  c.version = 4;
  return c;
}
std::string error_of(const fs::path& p) {
  try {
    ke::load_codebook(p.string());
  } catch (const ke::CodebookError& e) {
    return e.what();
  }
  return "";
}
void write_proto(const fs::path& p, const situated::proto::Codebook& m) {
  std::string b;
  m.SerializeToString(&b);
  situated::store::write_single(p.string(), b);
}
}  // namespace

TEST(CodebookIo, RoundTrip) {
  const fs::path p = temp("cb.bin");
  const ke::StoredCodebook a = sample();
  ke::save_codebook(p.string(), a);
  const ke::StoredCodebook b = ke::load_codebook(p.string());
  EXPECT_EQ(b.codebook.shape.dims, 3);
  EXPECT_EQ(b.codebook.shape.side, 6);
  EXPECT_EQ(b.codebook.weights, a.codebook.weights);
  EXPECT_EQ(b.version, 4u);
  EXPECT_EQ(b.samples, 193u);
  EXPECT_DOUBLE_EQ(b.address.lo, 0.1);
  EXPECT_EQ(b.codebook.metric, situated::som::Metric::kEuclidean);
  ke::StoredCodebook m = a;
  m.codebook.metric = situated::som::Metric::kManhattan;  // kept with the codebook
  ke::save_codebook(p.string(), m);
  EXPECT_EQ(ke::load_codebook(p.string()).codebook.metric, situated::som::Metric::kManhattan);
}

TEST(CodebookIo, TruncatedCorruptAndInconsistentFilesAreNamed) {
  const fs::path p = temp("bad.bin");
  ke::save_codebook(p.string(), sample());
  std::string bytes;
  {
    std::ifstream in(p, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() / 2);
  std::string e = error_of(p);
  EXPECT_NE(e.find(p.string()), std::string::npos) << e;
  EXPECT_NE(e.find("truncated"), std::string::npos) << e;

  bytes[bytes.size() / 2] ^= 0x40;
  std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
  EXPECT_NE(error_of(p).find("CRC"), std::string::npos) << error_of(p);

  situated::proto::Codebook m;
  m.set_dims(3);
  m.set_side(6);
  m.set_input_dim(24);
  m.set_address_lo(0.1);
  m.set_address_hi(0.9);
  for (int i = 0; i < 100; ++i) m.add_weights(0.0);
  write_proto(p, m);
  e = error_of(p);
  EXPECT_NE(e.find("field 'weights'"), std::string::npos) << e;
  EXPECT_NE(e.find("5184"), std::string::npos) << e;

  m.set_dims(0);
  write_proto(p, m);
  EXPECT_NE(error_of(p).find("field 'dims'"), std::string::npos);

  m.set_dims(4);  // 38^4 nodes: each of side and dims in range, the lattice too large
  m.set_side(38);
  write_proto(p, m);
  e = error_of(p);
  EXPECT_NE(e.find("field 'side/dims'"), std::string::npos) << e;
  EXPECT_NE(e.find("exceeds"), std::string::npos) << e;

  EXPECT_NE(error_of(temp("missing.bin")).find("missing.bin"), std::string::npos);
}
