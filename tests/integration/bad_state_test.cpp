// A service started on a state directory it cannot use stops at once, naming the file, and
// leaves the file as it was; a disk that fills up while it runs costs the samples it cannot
// write, never one it accepted (DDS domain 85).
#include <gtest/gtest.h>

#include <sys/resource.h>

#include <csignal>
#include <random>
#include <regex>

#include "situated/model_trainer/dataset_io.hpp"
#include "situated/msgs/topics.hpp"
#include "situated/msgs/borrow.hpp"
#include "situated/dds/participant.hpp"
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

// A service started with a file-size limit it inherits (writes beyond it fail with EFBIG, as on
// a full disk); the test process itself runs without it.
launch::Process start_with_file_limit(const std::string& name, const fs::path& out, const std::vector<std::string>& args,
                                      rlim_t bytes) {
  rlimit old{};
  EXPECT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
  rlimit small = old;
  small.rlim_cur = bytes;
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  EXPECT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  launch::Process p = start_service(name, out, args);
  EXPECT_EQ(::setrlimit(RLIMIT_FSIZE, &old), 0);
  std::signal(SIGXFSZ, old_handler);
  return p;
}

size_t count_of(const std::string& text, const std::string& part) {
  size_t n = 0;
  for (size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++n;
  return n;
}

// An empty state directory of its own under out.
fs::path fresh_state(const fs::path& out) {
  const fs::path state = out / "state";
  fs::remove_all(state);
  fs::create_directories(state);
  return state;
}

// What a service's summary line (`pattern`: two groups, accepted then dropped) says it did.
struct Tally {
  size_t accepted = 0, dropped = 0;
};
Tally tally(const std::string& text, const std::string& pattern) {
  std::smatch m;
  if (!std::regex_search(text, m, std::regex(pattern))) {
    ADD_FAILURE() << "no line like '" << pattern << "' in:\n" << text;
    return {};
  }
  return {std::stoul(m[1].str()), std::stoul(m[2].str())};
}

// A full disk, made with a file-size limit the trainer inherits (a write beyond it fails with
// EFBIG): the trainer keeps running and says on /health that samples are dropped, the dataset
// holds every sample it accepted exactly once and in order, and a restart reads it whole.
TEST(BadState, AFullDiskDropsOnlyTheSamplesThatCannotBeWritten) {
  const fs::path out = out_dir("bad_state_full");
  const fs::path state = fresh_state(out);
  const std::string ns = "/full_" + std::to_string(::getpid());
  std::vector<std::string> args{"--domain", std::to_string(kDomain), "--namespace", ns, "--lockstep",
                                "--state_dir", state.string(), "--train_at", ""};
  auto trainer = start_with_file_limit("model_trainer", out, args, 5400);  // about a hundred samples, and room for the log
  dds::Participant participant(kDomain);
  auto writer = msgs::topics::make_writer<msgs::SensoryInput>(participant, msgs::topics::kSensoryInput, true, ns);
  ASSERT_TRUE(writer.wait_for_matched(1, 30s)) << read_file(out / "model_trainer.log");
  constexpr uint32_t kSent = 115;
  const size_t p_dim = static_cast<size_t>(rnn::sizes_defaults().p);
  for (uint32_t k = 0; k < kSent; ++k) {
    std::vector<float> p(p_dim, 0.25f * static_cast<float>(k % 4));
    msgs::SensoryInput m{};
    m.seq = k;
    m.decision = static_cast<uint8_t>(k % 2);
    msgs::borrow(m.p, p);
    writer.write(m);
  }
  const fs::path log = out / "model_trainer.log";
  auto dropped_lines = [&] { return count_of(read_file(log), "dropped a sample"); };
  ASSERT_TRUE(situated::test::wait_for([&] {
    return mt::load_dataset((state / "dataset.rec").string()).samples.size() + dropped_lines() >= kSent;
  }, 60s)) << read_file(log);
  EXPECT_TRUE(trainer.running()) << read_file(log);
  EXPECT_EQ(trainer.stop(), 0) << read_file(log);
  const std::string text = read_file(log);
  EXPECT_NE(text.find("degraded: samples are dropped: " + (state / "dataset.rec").string()), std::string::npos) << text;
  EXPECT_NE(text.find("File too large"), std::string::npos) << text;

  const auto [accepted, dropped] = tally(text, "([0-9]+) samples, ([0-9]+) dropped, 0 repeats ignored");
  EXPECT_GT(accepted, 10u);
  EXPECT_GT(dropped, 0u);
  EXPECT_EQ(accepted + dropped, kSent);
  const mt::LoadedDataset d = mt::load_dataset((state / "dataset.rec").string());
  EXPECT_FALSE(d.torn.has_value()) << *d.torn;
  ASSERT_EQ(d.samples.size(), accepted);
  for (size_t i = 0; i < d.samples.size(); ++i) EXPECT_EQ(d.samples[i].seq, i);

  auto again = start_service("model_trainer", out, args);  // the disk has room again
  ASSERT_TRUE(situated::test::wait_for([&] { return read_file(log).find(std::to_string(accepted) + " samples, no model") != std::string::npos; }, 30s))
      << read_file(log);
  EXPECT_TRUE(again.running());
  EXPECT_EQ(again.stop(), 0);
}

// The same for the Kohonen encoder's profile log.
TEST(BadState, AFullDiskDropsOnlyTheProfilesThatCannotBeWritten) {
  const fs::path out = out_dir("bad_state_full_profiles");
  const fs::path state = fresh_state(out);
  const std::string ns = "/full_profiles_" + std::to_string(::getpid());
  const std::vector<std::string> args{"--domain", std::to_string(kDomain), "--namespace", ns, "--lockstep",
                                      "--state_dir", state.string(), "--train_after", "1000"};
  auto encoder = start_with_file_limit("kohonen_encoder", out, args, 6000);  // some 40 profiles, and room for the log
  dds::Participant participant(kDomain);
  auto writer = msgs::topics::make_writer<msgs::BranchEvent>(participant, msgs::topics::kBranchEvent, true, ns);
  const fs::path log = out / "kohonen_encoder.log";
  ASSERT_TRUE(writer.wait_for_matched(1, 30s)) << read_file(log);
  constexpr uint32_t kSent = 60;
  for (uint32_t k = 0; k < kSent; ++k) {
    std::vector<float> profile(24, 1.0f + 0.1f * static_cast<float>(k % 7));
    msgs::BranchEvent e{};
    e.seq = k;
    e.decision = static_cast<uint8_t>(k % 2);
    e.travel_distance = 1.5f;
    msgs::borrow(e.profile, profile);
    writer.write(e);
  }
  const fs::path file = state / "profiles.rec";
  ASSERT_TRUE(situated::test::wait_for([&] {
    return store::read_records(file.string()).records.size() + count_of(read_file(log), "dropped a branch event") >= kSent;
  }, 60s)) << read_file(log);
  EXPECT_TRUE(encoder.running()) << read_file(log);
  EXPECT_EQ(encoder.stop(), 0) << read_file(log);
  const std::string text = read_file(log);
  EXPECT_NE(text.find("degraded: profiles are dropped: " + file.string()), std::string::npos) << text;
  const auto [accepted, dropped] = tally(text, "([0-9]+) profiles, 0 encoded, ([0-9]+) dropped");
  EXPECT_GT(accepted, 10u);
  EXPECT_GT(dropped, 0u);
  EXPECT_EQ(accepted + dropped, kSent);
  const store::ReadResult r = store::read_records(file.string());
  EXPECT_FALSE(r.torn.has_value()) << *r.torn;
  EXPECT_EQ(r.records.size(), accepted);

  auto again = start_service("kohonen_encoder", out, args);  // the disk has room again: it reads them all
  ASSERT_TRUE(situated::test::wait_for([&] { return read_file(log).find(": " + std::to_string(accepted) + " profiles") != std::string::npos; }, 30s))
      << read_file(log);
  EXPECT_TRUE(again.running());
  EXPECT_EQ(again.stop(), 0);
}

}  // namespace
