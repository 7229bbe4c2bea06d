// Tests of situated_dds over the loopback configuration. DDS domain 10 (and 231, the highest).
#include "situated/dds/dds.hpp"
#include "situated/msgs/borrow.hpp"
#include "situated/msgs/types.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <future>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace dds = situated::dds;
namespace msgs = situated::msgs;
using namespace std::chrono_literals;
using situated::test::eventually;
using situated::test::unique_name;

namespace {

constexpr dds_domainid_t kDomain = 10;

// A BranchEvent with only its seq set (no sequences, empty frame id).
msgs::BranchEvent event_with_seq(uint32_t seq) {
  msgs::BranchEvent e{};
  msgs::borrow(e.header.frame_id, "");
  e.seq = seq;
  return e;
}

// Takes until `n` samples arrived or the timeout passed; returns their seq numbers.
std::vector<uint32_t> take_seqs(dds::Reader<msgs::BranchEvent>& reader, size_t n,
                                std::chrono::milliseconds timeout = 10s) {
  std::vector<uint32_t> seqs;
  eventually(
      [&] {
        reader.take_each([&](const msgs::BranchEvent& e) { seqs.push_back(e.seq); });
        return seqs.size() >= n;
      },
      timeout);
  return seqs;
}

// The number of samples the reader holds, without taking them. A loaned dds_read fills as
// many pointers as the reader's largest loan so far (Cyclone 0.10), hence the big buffer.
int32_t peek_count(dds_entity_t reader) {
  std::vector<void*> buffers(4096, nullptr);
  std::vector<dds_sample_info_t> infos(64);
  const int32_t n = dds_read(reader, buffers.data(), infos.data(), 64, 64);
  if (n > 0) dds_return_loan(reader, buffers.data(), n);
  return n;
}

}  // namespace

// ---- names, errors, configuration, QoS

TEST(DdsNames, RosTopicName) {
  EXPECT_EQ(dds::ros_topic_name("", "/scan"), "rt/scan");
  EXPECT_EQ(dds::ros_topic_name("", "scan"), "rt/scan");
  EXPECT_EQ(dds::ros_topic_name("/", "/scan"), "rt/scan");
  EXPECT_EQ(dds::ros_topic_name("/robot1", "/scan"), "rt/robot1/scan");
  EXPECT_EQ(dds::ros_topic_name("robot1", "scan"), "rt/robot1/scan");
  EXPECT_EQ(dds::ros_topic_name("/robot1/", "scan/"), "rt/robot1/scan");
  EXPECT_EQ(dds::ros_topic_name("robot1//", "//scan"), "rt/robot1/scan");
  EXPECT_EQ(dds::ros_topic_name("/fleet/robot1", "/cmd_vel"), "rt/fleet/robot1/cmd_vel");
  EXPECT_EQ(dds::ros_topic_name("", "/a/b"), "rt/a/b");
  EXPECT_THROW(dds::ros_topic_name("/robot1", ""), std::invalid_argument);
  EXPECT_THROW(dds::ros_topic_name("/robot1", "//"), std::invalid_argument);
}

TEST(DdsCheck, ThrowsWithMessageAndCode) {
  try {
    dds::check(DDS_RETCODE_BAD_PARAMETER, "dds_frobnicate(42)");
    FAIL() << "check() did not throw on a negative return code";
  } catch (const dds::DdsError& e) {
    EXPECT_EQ(std::string(e.what()),
              std::string("dds_frobnicate(42): ") + dds_strretcode(DDS_RETCODE_BAD_PARAMETER));
    EXPECT_EQ(e.code(), DDS_RETCODE_BAD_PARAMETER);
  }
  // Non-negative codes (handles, counts) pass through.
  EXPECT_EQ(dds::check(0, "ok"), 0);
  EXPECT_EQ(dds::check(12345, "handle"), 12345);
  // A real failure: deleting an entity that does not exist.
  try {
    dds::check(dds_delete(987654321), "dds_delete(987654321)");
    FAIL() << "dds_delete of a bogus handle succeeded";
  } catch (const dds::DdsError& e) {
    EXPECT_LT(e.code(), 0);
    EXPECT_EQ(std::string(e.what()).rfind("dds_delete(987654321): ", 0), 0u) << e.what();
  }
}

TEST(DdsConfig, LoopbackXmlIsTheDeployFile) {
  std::ifstream file(SITUATED_SOURCE_DIR "/deploy/cyclonedds-loopback.xml");
  ASSERT_TRUE(file) << "cannot open deploy/cyclonedds-loopback.xml";
  std::stringstream text;
  text << file.rdbuf();
  EXPECT_EQ(dds::loopback_config_xml(), text.str());
  EXPECT_NE(dds::loopback_config_xml().find("<NetworkInterface name=\"lo\"/>"), std::string::npos);
}

TEST(DdsQos, Profiles) {
  using dds::Durability;
  using dds::QosProfile;
  using dds::Reliability;
  EXPECT_EQ(QosProfile::sensor(false), (QosProfile{Reliability::BestEffort, Durability::Volatile, 5}));
  EXPECT_EQ(QosProfile::sensor(true), (QosProfile{Reliability::Reliable, Durability::Volatile, 64}));
  EXPECT_EQ(QosProfile::event(), (QosProfile{Reliability::Reliable, Durability::Volatile, 256}));
  EXPECT_EQ(QosProfile::latched(), (QosProfile{Reliability::Reliable, Durability::TransientLocal, 1}));
  EXPECT_EQ(QosProfile::latched(3), (QosProfile{Reliability::Reliable, Durability::TransientLocal, 3}));

  const QosProfile be = QosProfile::reader_for(QosProfile::sensor(false));
  EXPECT_EQ(be.reliability, Reliability::BestEffort);
  EXPECT_EQ(be.durability, Durability::Volatile);
  EXPECT_GE(be.depth, 5);
  const QosProfile tl = QosProfile::reader_for(QosProfile::latched(3));
  EXPECT_EQ(tl.reliability, Reliability::Reliable);
  EXPECT_EQ(tl.durability, Durability::TransientLocal);
  EXPECT_GE(tl.depth, 3);
  EXPECT_EQ(QosProfile::reader_for({Reliability::Reliable, Durability::Volatile, 0}).depth, 0)
      << "keep-all stays keep-all";
}

TEST(DdsQos, DdsQosCarriesTheProfile) {
  const dds::Qos qos(dds::QosProfile::latched(3));
  dds_reliability_kind_t reliability{};
  dds_duration_t blocking = 0;
  ASSERT_TRUE(dds_qget_reliability(qos.get(), &reliability, &blocking));
  EXPECT_EQ(reliability, DDS_RELIABILITY_RELIABLE);
  dds_durability_kind_t durability{};
  ASSERT_TRUE(dds_qget_durability(qos.get(), &durability));
  EXPECT_EQ(durability, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_history_kind_t history{};
  int32_t depth = 0;
  ASSERT_TRUE(dds_qget_history(qos.get(), &history, &depth));
  EXPECT_EQ(history, DDS_HISTORY_KEEP_LAST);
  EXPECT_EQ(depth, 3);
  dds_duration_t cleanup = 0;
  dds_history_kind_t service_history{};
  int32_t service_depth = 0, max_samples = 0, max_instances = 0, max_per_instance = 0;
  ASSERT_TRUE(dds_qget_durability_service(qos.get(), &cleanup, &service_history, &service_depth,
                                          &max_samples, &max_instances, &max_per_instance));
  EXPECT_EQ(service_history, DDS_HISTORY_KEEP_LAST);
  EXPECT_EQ(service_depth, 3);

  const dds::Qos best_effort(dds::QosProfile::sensor(false));
  ASSERT_TRUE(dds_qget_reliability(best_effort.get(), &reliability, &blocking));
  EXPECT_EQ(reliability, DDS_RELIABILITY_BEST_EFFORT);
  ASSERT_TRUE(dds_qget_durability(best_effort.get(), &durability));
  EXPECT_EQ(durability, DDS_DURABILITY_VOLATILE);

  const dds::Qos keep_all(dds::QosProfile{dds::Reliability::Reliable, dds::Durability::Volatile, 0});
  ASSERT_TRUE(dds_qget_history(keep_all.get(), &history, &depth));
  EXPECT_EQ(history, DDS_HISTORY_KEEP_ALL);
}

// ---- participants

TEST(DdsParticipant, SharesTheDomainAndSurvivesAnotherParticipantsDeletion) {
  auto first = std::make_unique<dds::Participant>(kDomain);
  dds::Participant second(kDomain);
  EXPECT_GT(first->handle(), 0);
  EXPECT_GT(second.handle(), 0);
  EXPECT_NE(first->handle(), second.handle());
  EXPECT_EQ(second.domain(), kDomain);
  dds_domainid_t id = 0;
  ASSERT_EQ(dds_get_domainid(second.handle(), &id), DDS_RETCODE_OK);
  EXPECT_EQ(id, kDomain);

  // Deleting the participant that created the domain must not take the domain down.
  first.reset();
  const std::string topic = unique_name("survivor");
  dds::Writer<msgs::BranchEvent> writer(second, topic, dds::QosProfile::event());
  dds::Participant third(kDomain);
  dds::Reader<msgs::BranchEvent> reader(third, topic, dds::QosProfile::event());
  ASSERT_TRUE(writer.wait_for_matched(1, 10s));
  writer.write(event_with_seq(7));
  EXPECT_EQ(take_seqs(reader, 1), std::vector<uint32_t>{7});
}

TEST(DdsParticipant, MoveTransfersOwnership) {
  dds::Participant a(kDomain);
  const dds_entity_t handle = a.handle();
  dds::Participant b(std::move(a));
  EXPECT_EQ(b.handle(), handle);
  EXPECT_EQ(a.handle(), 0);  // NOLINT(bugprone-use-after-move): moved-from state is specified
  dds_domainid_t id = 0;
  EXPECT_EQ(dds_get_domainid(b.handle(), &id), DDS_RETCODE_OK);
}

TEST(DdsParticipant, ADomainWhosePortsDoNotFitIsRefusedNamingIt) {
  const char* uri = std::getenv("CYCLONEDDS_URI");
  if (uri != nullptr && *uri != '\0') GTEST_SKIP() << "the range is the loopback config's";
  try {
    dds::Participant p(232);
    FAIL() << "domain 232 was accepted";
  } catch (const dds::DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("DDS domain 232 is out of range"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("0..231"), std::string::npos) << e.what();
  }
  dds::Participant last(231);  // the highest domain that fits (no other test uses it)
  EXPECT_GT(last.handle(), 0);
}

TEST(DdsParticipant, ABrokenCycloneddsUriIsNamed) {
  const char* old = std::getenv("CYCLONEDDS_URI");
  const std::string saved = old != nullptr ? old : "";
  const std::string broken = "<CycloneDDS><Domain><General><NoSuchElement>1</NoSuchElement></General></Domain></CycloneDDS>";
  ::setenv("CYCLONEDDS_URI", broken.c_str(), 1);
  std::string what;
  try {
    dds::Participant p(229);  // no other test uses it
  } catch (const dds::DdsError& e) {
    what = e.what();
  }
  if (saved.empty()) ::unsetenv("CYCLONEDDS_URI"); else ::setenv("CYCLONEDDS_URI", saved.c_str(), 1);
  ASSERT_FALSE(what.empty()) << "the broken configuration was accepted";
  EXPECT_NE(what.find("CYCLONEDDS_URI='<CycloneDDS><Domain><General><NoSuchElement>"), std::string::npos) << what;
  EXPECT_NE(what.find("unset it"), std::string::npos) << what;
}

// ---- writer/reader

TEST(DdsRoundTrip, ReliableLaserScanWithSequencesAndStrings) {
  dds::Participant pub(kDomain);
  dds::Participant sub(kDomain);
  const std::string topic = unique_name("scan");
  const auto qos = dds::QosProfile::sensor(/*lockstep=*/true);  // reliable keep-last 64
  dds::Writer<msgs::LaserScan> writer(pub, topic, qos);
  dds::Reader<msgs::LaserScan> reader(sub, topic, qos);
  EXPECT_EQ(writer.topic_name(), topic);
  ASSERT_TRUE(writer.wait_for_matched(1, 10s));
  ASSERT_TRUE(reader.wait_for_matched(1, 10s));

  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<float> ranges{0.5f, 1.25f, inf, -inf, std::nanf(""), 3.0f};
  std::vector<float> intensities(ranges.size());
  const std::string frame = "base_laser";
  constexpr uint32_t kScans = 50;  // all of them must arrive, in order: the QoS is reliable
  for (uint32_t i = 0; i < kScans; ++i) {
    msgs::LaserScan scan{};
    scan.header.stamp.sec = static_cast<int32_t>(100 + i);
    scan.header.stamp.nanosec = 500u;
    msgs::borrow(scan.header.frame_id, frame);
    scan.angle_min = -1.5f;
    scan.angle_max = 1.5f;
    scan.angle_increment = 0.6f;
    scan.range_min = 0.1f;
    scan.range_max = 30.0f;
    for (size_t k = 0; k < intensities.size(); ++k) intensities[k] = static_cast<float>(i * 10 + k);
    msgs::borrow(scan.ranges, ranges);
    msgs::borrow(scan.intensities, intensities);
    EXPECT_FALSE(scan.ranges._release);
    EXPECT_EQ(scan.ranges._buffer, ranges.data());
    writer.write(scan);
  }

  std::vector<int32_t> secs;
  bool ok = true;
  eventually([&] {
    reader.take_each([&](const msgs::LaserScan& s, const dds_sample_info_t& info) {
      EXPECT_TRUE(info.valid_data);
      const uint32_t i = static_cast<uint32_t>(s.header.stamp.sec - 100);
      secs.push_back(s.header.stamp.sec);
      ok = ok && msgs::as_string_view(s.header.frame_id) == "base_laser";
      EXPECT_EQ(s.header.stamp.nanosec, 500u);
      EXPECT_FLOAT_EQ(s.angle_increment, 0.6f);
      EXPECT_FLOAT_EQ(s.range_max, 30.0f);
      const auto r = msgs::as_span(s.ranges);
      ASSERT_EQ(r.size(), ranges.size());
      EXPECT_EQ(r[0], 0.5f);
      EXPECT_EQ(r[1], 1.25f);
      EXPECT_EQ(r[2], inf);
      EXPECT_EQ(r[3], -inf);
      EXPECT_TRUE(std::isnan(r[4]));
      EXPECT_EQ(r[5], 3.0f);
      const auto in = msgs::to_vector(s.intensities);
      ASSERT_EQ(in.size(), ranges.size());
      for (size_t k = 0; k < in.size(); ++k) EXPECT_EQ(in[k], static_cast<float>(i * 10 + k));
    });
    return secs.size() >= kScans;
  });
  EXPECT_TRUE(ok) << "frame_id did not survive the round trip";
  ASSERT_EQ(secs.size(), kScans);
  for (uint32_t i = 0; i < kScans; ++i) EXPECT_EQ(secs[i], static_cast<int32_t>(100 + i));
  EXPECT_EQ(reader.take_each([](const msgs::LaserScan&) {}), 0u) << "nothing left to take";
}

TEST(DdsRoundTrip, EmptySequencesAndNullBuffers) {
  dds::Participant pp(kDomain);
  const std::string topic = unique_name("empty");
  dds::Writer<msgs::BranchEvent> writer(pp, topic, dds::QosProfile::event());
  dds::Reader<msgs::BranchEvent> reader(pp, topic, dds::QosProfile::event());
  ASSERT_TRUE(writer.wait_for_matched(1, 10s));
  const std::vector<float> none;
  msgs::BranchEvent e = event_with_seq(3);
  msgs::borrow(e.profile, none);
  EXPECT_EQ(e.profile._buffer, nullptr);
  EXPECT_EQ(e.profile._length, 0u);
  writer.write(e);
  size_t profile_size = 99;
  ASSERT_TRUE(eventually([&] {
    return reader.take_each([&](const msgs::BranchEvent& got) {
      profile_size = msgs::as_span(got.profile).size();
    }) == 1;
  }));
  EXPECT_EQ(profile_size, 0u);
}

TEST(DdsMatched, WaitForMatchedTrueAndFalse) {
  dds::Participant pp(kDomain);
  dds::Participant other(kDomain);
  const std::string topic = unique_name("match");
  dds::Writer<msgs::BranchEvent> writer(pp, topic, dds::QosProfile::event());
  EXPECT_EQ(writer.matched(), 0u);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_FALSE(writer.wait_for_matched(1, 200ms));
  EXPECT_GE(std::chrono::steady_clock::now() - start, 200ms) << "returned before the timeout";

  dds::Reader<msgs::BranchEvent> reader(other, topic, dds::QosProfile::event());
  EXPECT_TRUE(writer.wait_for_matched(1, 10s));
  EXPECT_TRUE(reader.wait_for_matched(1, 10s));
  EXPECT_EQ(writer.matched(), 1u);
  EXPECT_EQ(reader.matched(), 1u);
  EXPECT_FALSE(writer.wait_for_matched(2, 100ms));

  // A reliable reader does not match a best-effort writer (requested > offered).
  const std::string be_topic = unique_name("be");
  dds::Writer<msgs::BranchEvent> be_writer(pp, be_topic, dds::QosProfile::sensor(false));
  dds::Reader<msgs::BranchEvent> reliable_reader(other, be_topic, dds::QosProfile::event());
  EXPECT_FALSE(be_writer.wait_for_matched(1, 300ms));
  EXPECT_EQ(reliable_reader.matched(), 0u);
  // reader_for() of the writer's profile matches it.
  dds::Reader<msgs::BranchEvent> tool_reader(
      other, be_topic, dds::QosProfile::reader_for(dds::QosProfile::sensor(false)));
  EXPECT_TRUE(be_writer.wait_for_matched(1, 10s));
  EXPECT_EQ(be_writer.matched(), 1u);
}

TEST(DdsTopic, SameNameWithDifferentQosInOneParticipant) {
  dds::Participant pp(kDomain);
  const std::string topic = unique_name("mixed");
  // The writer's topic is best-effort; the reader's profile is reliable keep-last 256.
  dds::Writer<msgs::BranchEvent> writer(pp, topic, dds::QosProfile::sensor(false));
  dds::Reader<msgs::BranchEvent> reader(
      pp, topic, dds::QosProfile::reader_for(dds::QosProfile::latched(3)));
  dds_qos_t* qos = dds_create_qos();
  ASSERT_EQ(dds_get_qos(reader.handle(), qos), DDS_RETCODE_OK);
  dds_reliability_kind_t reliability{};
  dds_duration_t blocking = 0;
  EXPECT_TRUE(dds_qget_reliability(qos, &reliability, &blocking));
  EXPECT_EQ(reliability, DDS_RELIABILITY_RELIABLE) << "the reader keeps its own QoS";
  dds_durability_kind_t durability{};
  EXPECT_TRUE(dds_qget_durability(qos, &durability));
  EXPECT_EQ(durability, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_delete_qos(qos);
  // Different QoS on the same topic of one participant: a reliable reader does not match a
  // best-effort writer, the QoS of each endpoint is really its own.
  EXPECT_FALSE(writer.wait_for_matched(1, 200ms));
}

TEST(DdsLatched, LateReaderGetsTheLastDepthSamples) {
  dds::Participant pub(kDomain);
  const std::string topic3 = unique_name("latched3");
  const std::string topic1 = unique_name("latched1");
  dds::Writer<msgs::BranchEvent> writer3(pub, topic3, dds::QosProfile::latched(3));
  dds::Writer<msgs::BranchEvent> writer1(pub, topic1, dds::QosProfile::latched());
  for (uint32_t seq = 1; seq <= 5; ++seq) {
    writer3.write(event_with_seq(seq));  // nobody is listening yet
    writer1.write(event_with_seq(seq));
  }
  EXPECT_EQ(writer3.matched(), 0u);

  dds::Participant sub(kDomain);  // joins after the writes
  dds::Reader<msgs::BranchEvent> reader3(sub, topic3, dds::QosProfile::latched(3));
  dds::Reader<msgs::BranchEvent> reader1(
      sub, topic1, dds::QosProfile::reader_for(dds::QosProfile::latched()));
  ASSERT_TRUE(reader3.wait_for_matched(1, 10s));
  ASSERT_TRUE(reader1.wait_for_matched(1, 10s));
  EXPECT_EQ(take_seqs(reader3, 3), (std::vector<uint32_t>{3, 4, 5}));
  EXPECT_EQ(take_seqs(reader1, 1), (std::vector<uint32_t>{5}));
  // And no more than that arrives.
  std::this_thread::sleep_for(200ms);
  EXPECT_TRUE(take_seqs(reader3, 1, 0ms).empty());
  EXPECT_TRUE(take_seqs(reader1, 1, 0ms).empty());
}

TEST(DdsReader, TakeEachReturnsTheLoanWhenTheCallbackThrows) {
  dds::Participant pp(kDomain);
  const std::string topic = unique_name("throw");
  dds::Writer<msgs::BranchEvent> writer(pp, topic, dds::QosProfile::event());
  dds::Reader<msgs::BranchEvent> reader(pp, topic, dds::QosProfile::event());
  ASSERT_TRUE(writer.wait_for_matched(1, 10s));
  for (uint32_t seq = 0; seq < 3; ++seq) writer.write(event_with_seq(seq));
  ASSERT_TRUE(eventually([&] { return peek_count(reader.handle()) == 3; }));

  int calls = 0;
  const void* loaned = nullptr;
  EXPECT_THROW(reader.take_each([&](const msgs::BranchEvent& e) {
    ++calls;
    loaned = &e;
    throw std::runtime_error("callback failure");
  }),
               std::runtime_error);
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(peek_count(reader.handle()), 0) << "the batch was taken (and dropped)";

  // Cyclone keeps one loan buffer per reader and hands it out again once it is returned;
  // had the loan not been returned, the next take would get a freshly allocated buffer.
  writer.write(event_with_seq(9));
  ASSERT_TRUE(eventually([&] { return peek_count(reader.handle()) == 1; }));
  std::vector<uint32_t> seqs;
  const void* loaned_again = nullptr;
  EXPECT_EQ(reader.take_each([&](const msgs::BranchEvent& e) {
    seqs.push_back(e.seq);
    loaned_again = &e;
  }),
            1u);
  EXPECT_EQ(seqs, std::vector<uint32_t>{9});
  EXPECT_EQ(loaned_again, loaned) << "the loan of the throwing call was not returned";
}

TEST(DdsReader, TakeEachRespectsMaxPerCallAndTakesEverything) {
  dds::Participant pp(kDomain);
  const std::string topic = unique_name("batch");
  dds::Writer<msgs::BranchEvent> writer(pp, topic, dds::QosProfile::event());
  dds::Reader<msgs::BranchEvent> reader(pp, topic, dds::QosProfile::event());
  ASSERT_TRUE(writer.wait_for_matched(1, 10s));
  for (uint32_t seq = 0; seq < 10; ++seq) writer.write(event_with_seq(seq));
  ASSERT_TRUE(eventually([&] { return peek_count(reader.handle()) == 10; }));
  std::vector<uint32_t> seqs;
  EXPECT_EQ(reader.take_each([&](const msgs::BranchEvent& e, const dds_sample_info_t&) {
    seqs.push_back(e.seq);
  }, 3),
            10u);
  EXPECT_EQ(seqs, (std::vector<uint32_t>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9}));
}

// ---- waitset and shutdown

TEST(DdsWaitSet, TimeoutWakeAndData) {
  dds::Participant pp(kDomain);
  dds::WaitSet waitset(pp);

  auto start = std::chrono::steady_clock::now();
  EXPECT_TRUE(waitset.wait(100ms));
  EXPECT_GE(std::chrono::steady_clock::now() - start, 90ms) << "nothing should have woken it";

  // wake() from another thread ends a long wait promptly.
  start = std::chrono::steady_clock::now();
  auto waker = std::async(std::launch::async, [&] {
    std::this_thread::sleep_for(50ms);
    waitset.wake();
  });
  EXPECT_TRUE(waitset.wait(10s));
  EXPECT_LT(std::chrono::steady_clock::now() - start, 5s);
  waker.get();
  // The wake-up was consumed: the next wait times out again.
  start = std::chrono::steady_clock::now();
  EXPECT_TRUE(waitset.wait(50ms));
  EXPECT_GE(std::chrono::steady_clock::now() - start, 40ms);

  // Data on an attached reader ends a wait.
  const std::string topic = unique_name("ws");
  dds::Writer<msgs::BranchEvent> writer(pp, topic, dds::QosProfile::event());
  dds::Reader<msgs::BranchEvent> reader(pp, topic, dds::QosProfile::event());
  waitset.attach(reader);
  ASSERT_TRUE(writer.wait_for_matched(1, 10s));
  start = std::chrono::steady_clock::now();
  auto publisher = std::async(std::launch::async, [&] {
    std::this_thread::sleep_for(50ms);
    writer.write(event_with_seq(42));
  });
  EXPECT_TRUE(waitset.wait(10s));
  EXPECT_LT(std::chrono::steady_clock::now() - start, 5s);
  publisher.get();
  EXPECT_EQ(take_seqs(reader, 1), std::vector<uint32_t>{42});
}

TEST(DdsShutdown, RequestMakesWaitReturnFalsePromptly) {
  dds::ShutdownGuard guard;
  dds::Participant pp(kDomain);
  dds::WaitSet waitset(pp, &guard);
  dds::WaitSet other(pp, &guard);
  EXPECT_FALSE(guard.requested());
  EXPECT_TRUE(waitset.wait(10ms));

  const auto start = std::chrono::steady_clock::now();
  auto requester = std::async(std::launch::async, [&] {
    std::this_thread::sleep_for(50ms);
    guard.request();
  });
  auto other_wait = std::async(std::launch::async, [&] { return other.wait(10s); });
  EXPECT_FALSE(waitset.wait(10s));
  EXPECT_LT(std::chrono::steady_clock::now() - start, 5s);
  EXPECT_FALSE(other_wait.get()) << "every attached WaitSet is woken";
  requester.get();
  EXPECT_TRUE(guard.requested());
  EXPECT_EQ(guard.signal_number(), 0);
  // From now on wait() returns false at once, and so does a WaitSet created afterwards.
  const auto again = std::chrono::steady_clock::now();
  EXPECT_FALSE(waitset.wait(10s));
  dds::WaitSet late(pp, &guard);
  EXPECT_FALSE(late.wait(10s));
  EXPECT_LT(std::chrono::steady_clock::now() - again, 1s);
}

TEST(DdsShutdownDeathTest, SigtermRequestsShutdown) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");  // a fresh process: no DDS threads
  EXPECT_EXIT(
      {
        dds::ShutdownGuard guard;
        dds::Participant pp(kDomain);
        dds::WaitSet waitset(pp, &guard);
        kill(getpid(), SIGTERM);  // the process, not a thread: only the guard's thread takes it
        const auto start = std::chrono::steady_clock::now();
        bool returned_false = false;
        while (std::chrono::steady_clock::now() - start < 5s) {
          if (!waitset.wait(1s)) {
            returned_false = true;
            break;
          }
        }
        std::_Exit(returned_false && guard.requested() && guard.signal_number() == SIGTERM ? 0 : 3);
      },
      ::testing::ExitedWithCode(0), "");
}
