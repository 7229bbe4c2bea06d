// A service started on a state directory it cannot use stops at once, naming the file, and
// leaves the file as it was (DDS domain 85).
#include <gtest/gtest.h>

#include <random>

#include "situated/model_trainer/dataset_io.hpp"
#include "situated/rnn/model.hpp"
#include "situated/store/record_file.hpp"
#include "support.hpp"

namespace fs = std::filesystem;
namespace mt = situated::model_trainer;
using namespace std::chrono_literals;
using namespace situated;
using situated::test::out_dir;
using situated::test::read_file;
using situated::test::start_service;

namespace {

constexpr int kDomain = 85;

const std::vector<std::string> trainer_args(const fs::path& state) {
  return {"--domain", std::to_string(kDomain), "--state_dir", state.string(), "--train_at", ""};
}

// The service stops by itself with a non-zero status, and its log holds every part.
void expect_stops_naming(launch::Process& service, const fs::path& log, const std::vector<std::string>& parts) {
  const std::optional<int> rc = service.wait(30s);
  ASSERT_TRUE(rc.has_value()) << service.name() << " kept running";
  EXPECT_NE(*rc, 0);
  const std::string text = read_file(log);
  for (const std::string& part : parts) EXPECT_NE(text.find(part), std::string::npos) << part << "\n" << text;
}

TEST(BadState, ACorruptDatasetStopsTheTrainerNamingTheFileAndTouchesNothing) {
  const fs::path out = out_dir("bad_state_dataset");
  const fs::path state = out / "state";
  fs::create_directories(state);
  {
    mt::DatasetWriter writer((state / "dataset.rec").string(), static_cast<uint32_t>(rnn::sizes_defaults().p));
    for (uint32_t k = 0; k < 5; ++k) {
      mt::SampleRecord s;
      s.seq = k;
      s.p.assign(static_cast<size_t>(rnn::sizes_defaults().p), 0.25 * (k % 4));
      writer.append(s);
    }
  }
  std::string bytes = read_file(state / "dataset.rec");
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x20);  // inside a middle record
  std::ofstream(state / "dataset.rec", std::ios::binary | std::ios::trunc) << bytes;

  auto trainer = start_service("model_trainer", out, trainer_args(state));
  expect_stops_naming(trainer, out / "model_trainer.log", {"fatal", (state / "dataset.rec").string(), "CRC"});
  EXPECT_EQ(read_file(state / "dataset.rec"), bytes) << "the corrupt file was changed";
}

TEST(BadState, AStateDirectoryThatIsAFileIsNamed) {
  const fs::path out = out_dir("bad_state_file");
  const fs::path state = out / "state";
  std::ofstream(state) << "not a directory\n";
  auto trainer = start_service("model_trainer", out, trainer_args(state));
  expect_stops_naming(trainer, out / "model_trainer.log", {"fatal", state.string()});
  EXPECT_EQ(read_file(state), "not a directory\n");
}

TEST(BadState, AProfileLogRecordThatIsNoProfileStopsTheEncoderNamingTheFile) {
  const fs::path out = out_dir("bad_state_profiles");
  const fs::path state = out / "state";
  fs::create_directories(state);
  store::RecordWriter((state / "profiles.rec").string()).append(std::string(4, '\xff'));  // a CRC-valid record, no protobuf
  const std::string bytes = read_file(state / "profiles.rec");
  auto encoder = start_service("kohonen_encoder", out, {"--domain", std::to_string(kDomain), "--state_dir", state.string()});
  expect_stops_naming(encoder, out / "kohonen_encoder.log",
                      {"fatal", (state / "profiles.rec").string() + ": a record is not a ProfileRecord"});
  EXPECT_EQ(read_file(state / "profiles.rec"), bytes) << "the profile log was changed";
}

}  // namespace
