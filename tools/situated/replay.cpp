// `situated replay`: the messages of an MCAP file back onto their topics, with their timing.
#include "record.hpp"

#include "command.hpp"

#include "situated/dds/config.hpp"
#include "situated/dds/participant.hpp"
#include "situated/dds/serialized.hpp"
#include "situated/dds/shutdown.hpp"
#include "situated/dds/waitset.hpp"
#include "situated/mcap/mcap.hpp"
#include "situated/msgs/topics.hpp"

#include <algorithm>
#include <chrono>
#include <exception>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

namespace situated::tools {
namespace {

namespace topics = msgs::topics;
using Clock = std::chrono::steady_clock;

// In --fast mode (rate 0) a reliable writer waits for its readers' acknowledgements after
// every this many messages (or its keep-last depth, if smaller: a latched topic keeps one), so
// a burst never outruns them.
constexpr uint64_t kFastAckEvery = 16;
// How long a burst waits for them: a reader may be busy for a while before it takes again (the
// Kohonen encoder training its map on the first profiles takes tens of seconds under a sanitizer).
constexpr auto kAckTimeout = std::chrono::seconds(60);

const char* const kReplayFooter =
    "Publishes the messages of an MCAP file written by `situated record` (channels with\n"
    "message encoding cdr on registered topics; others are skipped with a note) on their\n"
    "topics, each with the project's QoS for it, keeping the recorded spacing of log times\n"
    "divided by --rate. The whole file is read and checked first (magic, records, CRCs), so a\n"
    "truncated or corrupt file publishes nothing. Each message is checked against its type\n"
    "before it is written. With --rate 0 (or --fast) messages go out as fast as the matched\n"
    "reliable readers acknowledge them. Before the first message every topic waits up to\n"
    "--wait-timeout for --wait-readers matched readers, then goes on anyway (with a note).\n"
    "\n"
    "Exit status:\n"
    "  0    every message was published (with --loop: stopped by SIGINT/SIGTERM)\n"
    "  1    the file is missing, truncated or corrupt (the message names the file and byte\n"
    "       offset), a message is not valid CDR of its type, or a DDS error\n"
    "  2    unknown topic in --topics\n"
    "  130  SIGINT/SIGTERM before the end (without --loop)";

struct Replayed {
  std::string ros_topic;  // registry name, "/scan"
  std::string dds_topic;  // "rt/<ns>/scan"
  dds::SerializedWriter writer;
  bool reliable = false;
  uint64_t ack_every = kFastAckEvery;  // --fast: at most the writer's history depth
  uint64_t messages = 0;
};

std::string meta(const mcap::Channel& c, const char* key) {
  const auto it = c.metadata.find(key);
  return it == c.metadata.end() ? std::string() : it->second;
}

// Reads the whole file once: checks every record and CRC, and returns the channels (the
// summary's, completed by those found in the data).
std::map<uint16_t, mcap::Channel> scan_file(const std::string& path, uint64_t& messages) {
  mcap::Reader reader(path);
  mcap::Message m;
  messages = 0;
  while (reader.next(m)) ++messages;
  return reader.channels();
}

void print_counts(const char* what, const std::map<uint16_t, std::unique_ptr<Replayed>>& writers,
                  double seconds) {
  uint64_t total = 0;
  std::ostringstream s;
  for (const auto& [id, w] : writers) {
    total += w->messages;
    if (w->messages > 0) s << ' ' << w->ros_topic << ' ' << w->messages;
  }
  std::cerr << "situated replay: " << what << ' ' << total << " message" << (total == 1 ? "" : "s")
            << " in " << std::fixed << std::setprecision(1) << seconds << " s" << (total > 0 ? ":" : "")
            << s.str() << '\n';
}

}  // namespace

int run_replay(const ReplayOptions& o) {
  try {
    dds::ShutdownGuard guard;  // first, before DDS starts any thread

    std::vector<std::string> wanted;
    for (const std::string& t : o.topics) wanted.push_back(std::string(topics::get(t).name));

    uint64_t file_messages = 0;
    const std::map<uint16_t, mcap::Channel> channels = scan_file(o.input, file_messages);

    const dds::Participant participant(o.domain);
    std::map<uint16_t, std::unique_ptr<Replayed>> writers;  // by channel id
    for (const auto& [id, channel] : channels) {
      const std::string recorded_name = meta(channel, kMetaRosTopic);
      const std::string ros_topic = topics::canonical_name(recorded_name.empty() ? channel.topic : recorded_name);
      const std::optional<topics::Info> info = topics::find(ros_topic);
      if (!info || channel.message_encoding != "cdr") {
        std::cerr << "situated replay: " << o.input << ": skipping channel " << id << " ("
                  << channel.topic << ", encoding '" << channel.message_encoding
                  << "'): not a registered topic with cdr messages\n";
        continue;
      }
      if (!wanted.empty() && std::find(wanted.begin(), wanted.end(), info->name) == wanted.end()) continue;
      const std::string recorded_type = meta(channel, kMetaDdsType);
      if (!recorded_type.empty() && recorded_type != info->type_name) {
        std::cerr << "situated replay: " << o.input << ": channel " << id << " (" << channel.topic
                  << ") carries " << recorded_type << ", but " << info->name << " is "
                  << info->type_name << " in this build\n";
        return kExitFailure;
      }
      const std::string ns = o.ns ? *o.ns : meta(channel, kMetaNamespace);
      const dds::QosProfile qos = info->qos(o.lockstep);
      const std::string dds_topic = dds::ros_topic_name(ns, info->name);
      auto w = std::make_unique<Replayed>(Replayed{
          std::string(info->name), dds_topic,
          dds::SerializedWriter(participant, info->descriptor, dds_topic, qos),
          qos.reliability == dds::Reliability::Reliable,
          std::clamp<uint64_t>(static_cast<uint64_t>(std::max(qos.depth, 1)), 1, kFastAckEvery)});
      writers.emplace(id, std::move(w));
    }
    if (writers.empty()) {
      std::cerr << "situated replay: " << o.input << ": nothing to replay (" << file_messages
                << " messages on " << channels.size() << " channels, none selected)\n";
      return 0;
    }

    // Discovery: give the readers the time to match.
    const auto wait_deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                  std::chrono::duration<double>(o.wait_timeout_s));
    for (const auto& [id, w] : writers) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          std::max(wait_deadline - Clock::now(), Clock::duration::zero()));
      if (o.wait_readers > 0 && !w->writer.wait_for_matched(o.wait_readers, left)) {
        std::cerr << "situated replay: " << w->dds_topic << ": " << w->writer.matched() << " of "
                  << o.wait_readers << " readers matched after " << o.wait_timeout_s
                  << " s; publishing anyway\n";
      }
      if (guard.requested()) return kExitInterrupted;
    }

    dds::WaitSet sleeper(participant, &guard);  // no readers: an interruptible sleep
    const bool fast = o.rate <= 0.0;
    const auto start = Clock::now();
    const auto seconds = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
    uint64_t published = 0;
    bool interrupted = false;
    do {
      mcap::Reader reader(o.input);
      mcap::Message m;
      std::optional<uint64_t> first_log_time;
      const auto loop_start = Clock::now();
      while (!interrupted && reader.next(m)) {
        const auto it = writers.find(m.channel_id);
        if (it == writers.end()) continue;
        Replayed& w = *it->second;
        if (!first_log_time) first_log_time = m.log_time_ns;
        if (!fast) {
          const double offset_s =
              static_cast<double>(m.log_time_ns >= *first_log_time ? m.log_time_ns - *first_log_time : 0) *
              1e-9 / o.rate;
          const auto due = loop_start + std::chrono::duration_cast<Clock::duration>(
                                            std::chrono::duration<double>(offset_s));
          while (!interrupted && Clock::now() < due) {
            if (!sleeper.wait(due - Clock::now())) interrupted = true;
          }
          if (interrupted) break;
        }
        try {
          w.writer.write(m.data);
        } catch (const std::invalid_argument& e) {
          throw std::runtime_error(o.input + ": channel " + std::to_string(m.channel_id) +
                                   ", message sequence " + std::to_string(m.sequence) +
                                   ", log time " + std::to_string(m.log_time_ns) + ": " + e.what());
        }
        ++w.messages;
        ++published;
        if (fast && w.reliable && w.messages % w.ack_every == 0 && !w.writer.wait_for_acks(kAckTimeout)) {
          std::cerr << "situated replay: " << w.dds_topic << ": readers did not acknowledge within "
                    << kAckTimeout.count() << " s\n";
          return kExitFailure;
        }
        if (guard.requested()) interrupted = true;
      }
    } while (o.loop && !interrupted && !guard.requested());

    // Let the reliable readers have everything before the writers go.
    for (const auto& [id, w] : writers) {
      if (w->reliable) w->writer.wait_for_acks(kAckTimeout);
    }
    if (interrupted && !o.loop) {
      print_counts("interrupted after", writers, seconds());
      return kExitInterrupted;
    }
    print_counts(interrupted ? "stopped, published" : "done, published", writers, seconds());
    return 0;
  } catch (const topics::UnknownTopic& e) {
    std::cerr << "situated replay: " << e.what() << '\n';
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "situated replay: " << e.what() << '\n';
    return kExitFailure;
  }
}

void add_replay_command(CLI::App& app) {
  auto options = std::make_shared<ReplayOptions>();
  CLI::App* sub = app.add_subcommand("replay", "Publish the messages of an MCAP file recorded by `situated record`");
  sub->add_option("file", options->input, "The MCAP file")->required();
  sub->add_option("-r,--rate", options->rate,
                  "Speed factor of the recorded timing (default 1; 0: as fast as possible)")
      ->check(CLI::NonNegativeNumber);
  sub->add_flag_callback("--fast", [options] { options->rate = 0.0; }, "The same as --rate 0");
  sub->add_flag("-l,--loop", options->loop, "Start again at the end, until SIGINT/SIGTERM");
  add_domain_option(*sub, options->domain);
  sub->add_option("--namespace", options->ns,
                  "ROS namespace to publish in (default: the one recorded)");
  sub->add_option("--topics", options->topics,
                  "Only these ROS topics (names without namespace, e.g. /scan)");
  sub->add_flag("--lockstep", options->lockstep,
                "Use the sensor topics' lock-step QoS (reliable) instead of real-time");
  sub->add_option("--wait-readers", options->wait_readers,
                  "Matched readers each topic waits for before the first message (default 1)");
  sub->add_option("--wait-timeout", options->wait_timeout_s,
                  "Seconds to wait for them (default 2)")
      ->check(CLI::NonNegativeNumber);
  sub->footer(kReplayFooter);
  set_action(*sub, [options] { return run_replay(*options); });
}

}  // namespace situated::tools
