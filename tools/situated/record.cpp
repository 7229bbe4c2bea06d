// `situated record`: registered topics to an MCAP file, as the CDR bytes DDS carries.
#include "record.hpp"

#include "command.hpp"

#include "situated/dds/config.hpp"
#include "situated/dds/participant.hpp"
#include "situated/dds/serialized.hpp"
#include "situated/dds/shutdown.hpp"
#include "situated/dds/waitset.hpp"
#include "situated/mcap/mcap.hpp"
#include "situated/msgs/schema.hpp"
#include "situated/msgs/topics.hpp"

#include <algorithm>
#include <chrono>
#include <exception>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

namespace situated::tools {
namespace {

namespace topics = msgs::topics;
using Clock = std::chrono::steady_clock;

// The MCAP message encoding situated writes (schemas: msgs::schema_of, ros2msg or omgidl).
constexpr const char* kMessageEncoding = "cdr";

const char* const kRecordFooter =
    "Writes an MCAP file (https://mcap.dev): one channel per topic, named with its full ROS\n"
    "name (/robot1/scan), message encoding cdr (the XCDR1 bytes DDS carries, with their 4-byte\n"
    "encapsulation header); schemas: the standard ROS types as ros2msg (sensor_msgs/msg/LaserScan),\n"
    "the project's own as omgidl (its IDL, idl/*.idl, named by the DDS type). Each reader\n"
    "uses the topic's QoS reliability and durability, so it matches every writer and gets the\n"
    "history of latched topics. log_time is the time of recording, publish_time the DDS source\n"
    "timestamp. Progress (messages per topic) goes to stderr; the file is closed cleanly at the\n"
    "end of --duration or on SIGINT/SIGTERM.\n"
    "\n"
    "Exit status:\n"
    "  0  the file was written and closed\n"
    "  1  the file could not be written, or a DDS error\n"
    "  2  unknown topic";

std::string qos_text(const dds::QosProfile& q) {
  std::ostringstream s;
  s << (q.reliability == dds::Reliability::Reliable ? "reliable" : "best-effort") << ' '
    << (q.durability == dds::Durability::TransientLocal ? "transient-local" : "volatile") << ' ';
  if (q.depth <= 0) {
    s << "keep-all";
  } else {
    s << "keep-last " << q.depth;
  }
  return s.str();
}

uint64_t now_ns() {
  return static_cast<uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                   std::chrono::system_clock::now().time_since_epoch())
                                   .count());
}

struct Recorded {
  std::string ros_name;  // with the namespace: "/robot1/scan"
  dds::SerializedReader reader;
  uint16_t channel;
  uint32_t sequence = 0;
  uint64_t messages = 0;
};

void print_progress(const char* what, const std::vector<std::unique_ptr<Recorded>>& recorded,
                    double seconds) {
  uint64_t total = 0;
  std::ostringstream s;
  for (const auto& r : recorded) {
    total += r->messages;
    if (r->messages > 0) s << ' ' << r->ros_name << ' ' << r->messages;
  }
  std::cerr << "situated record: " << what << ' ' << std::fixed << std::setprecision(1) << seconds
            << " s: " << total << " message" << (total == 1 ? "" : "s") << (total > 0 ? ":" : "")
            << s.str() << '\n';
}

}  // namespace

int run_record(const RecordOptions& o) {
  try {
    // First, before DDS starts any thread: SIGINT/SIGTERM end the loop below cleanly.
    dds::ShutdownGuard guard;

    std::vector<topics::Info> selected;
    if (o.topics.empty()) {
      selected = topics::all();
    } else {
      for (const std::string& t : o.topics) {
        const topics::Info& info = topics::get(t);  // throws UnknownTopic
        const bool duplicate = std::any_of(selected.begin(), selected.end(),
                                           [&](const topics::Info& s) { return s.name == info.name; });
        if (!duplicate) selected.push_back(info);
      }
    }

    mcap::Writer file(o.output, {.profile = "", .library = "situated record"});
    const dds::Participant participant(o.domain);
    dds::WaitSet waitset(participant, &guard);

    std::map<std::string_view, uint16_t> schema_of_type;
    std::vector<std::unique_ptr<Recorded>> recorded;
    for (const topics::Info& info : selected) {
      auto [it, added] = schema_of_type.try_emplace(info.type_name, 0);
      if (added) {
        const msgs::Schema schema = msgs::schema_of(info.type_name);
        const std::span<const uint8_t> text(reinterpret_cast<const uint8_t*>(schema.text.data()), schema.text.size());
        it->second = file.add_schema(schema.name, schema.encoding, text);
      }
      const std::string dds_name = dds::ros_topic_name(o.ns, info.name);
      const dds::QosProfile qos = dds::QosProfile::reader_for(info.qos(o.lockstep));
      const std::string ros_name = dds_name.substr(2);  // "rt/robot1/scan" -> "/robot1/scan"
      const uint16_t channel =
          file.add_channel(it->second, ros_name, kMessageEncoding,
                           {{kMetaRosTopic, std::string(info.name)},
                            {kMetaNamespace, topics::canonical_name(o.ns)},
                            {kMetaDdsTopic, dds_name},
                            {kMetaDdsType, std::string(info.type_name)},
                            {kMetaQos, qos_text(info.qos(o.lockstep))}});
      recorded.push_back(std::make_unique<Recorded>(
          Recorded{ros_name, dds::SerializedReader(participant, info.descriptor, dds_name, qos),
                   channel}));
      waitset.attach_reader(recorded.back()->reader.handle());
    }
    std::cerr << "situated record: recording " << recorded.size() << " topic"
              << (recorded.size() == 1 ? "" : "s") << " of domain " << o.domain << " to " << o.output
              << '\n';

    const auto start = Clock::now();
    const auto seconds = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
    const bool has_duration = o.duration_s > 0.0;
    const auto deadline = has_duration ? start + std::chrono::duration_cast<Clock::duration>(
                                                     std::chrono::duration<double>(o.duration_s))
                                       : Clock::time_point::max();
    const auto progress_every = std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(o.progress_interval_s));
    auto next_progress = start + progress_every;

    const auto take_all = [&] {
      for (auto& r : recorded) {
        r->reader.take_each([&](std::span<const uint8_t> cdr, const dds_sample_info_t& info) {
          const uint64_t log_time = now_ns();
          const uint64_t publish_time =
              info.source_timestamp > 0 ? static_cast<uint64_t>(info.source_timestamp) : log_time;
          file.write(r->channel, r->sequence++, log_time, publish_time, cdr);
          ++r->messages;
        });
      }
    };

    for (;;) {
      take_all();
      if (guard.requested()) break;
      const auto now = Clock::now();
      if (now >= deadline) break;
      if (now >= next_progress) {
        print_progress("after", recorded, seconds());
        next_progress += progress_every;
      }
      const auto slice = std::min({deadline - now, next_progress - now,
                                   std::chrono::duration_cast<Clock::duration>(std::chrono::seconds(1))});
      if (!waitset.wait(std::max(slice, Clock::duration::zero()))) break;  // shutdown requested
    }
    take_all();  // what arrived meanwhile
    file.close();
    print_progress(guard.requested() ? "interrupted, file closed after" : "done, file closed after", recorded,
                   seconds());
    return 0;
  } catch (const topics::UnknownTopic& e) {
    std::cerr << "situated record: " << e.what() << '\n';
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "situated record: " << e.what() << '\n';
    return kExitFailure;
  }
}

void add_record_command(CLI::App& app) {
  auto options = std::make_shared<RecordOptions>();
  CLI::App* sub = app.add_subcommand("record", "Record topics to an MCAP file");
  sub->add_option("-o,--output", options->output, "The MCAP file to write")->required();
  sub->add_option("topics", options->topics,
                  "ROS topic names (default: every registered topic), of: " + topics::known_names());
  add_domain_option(*sub, options->domain);
  sub->add_option("--namespace", options->ns, "ROS namespace of the topics, e.g. /robot1");
  sub->add_option("-d,--duration", options->duration_s,
                  "Stop after S seconds (default 0: until SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber);
  sub->add_flag("--lockstep", options->lockstep,
                "Use the sensor topics' lock-step QoS (reliable) instead of real-time");
  sub->add_option("--progress", options->progress_interval_s,
                  "Seconds between progress lines on stderr (default 1)")
      ->check(CLI::PositiveNumber);
  sub->footer(kRecordFooter);
  set_action(*sub, [options] { return run_record(*options); });
}

}  // namespace situated::tools
