#include "echo.hpp"

#include "command.hpp"

#include "situated/dds/error.hpp"
#include "situated/dds/participant.hpp"
#include "situated/dds/shutdown.hpp"
#include "situated/dds/waitset.hpp"
#include "situated/msgs/json.hpp"
#include "situated/msgs/topics.hpp"

#include <algorithm>
#include <chrono>
#include <exception>
#include <iostream>
#include <memory>

namespace situated::tools {
namespace {

using Clock = std::chrono::steady_clock;

const char* const kEchoFooter =
    "Prints one JSON object per message on stdout, one line each (ROS field names; NaN and\n"
    "infinities as null). The reader uses the topic's QoS reliability and durability, so it\n"
    "matches every writer and gets the history of latched topics.\n"
    "\n"
    "Exit status:\n"
    "  0    with --count N: N messages received; without --count: stopped by --timeout after\n"
    "       at least one message, or by SIGINT/SIGTERM\n"
    "  1    --timeout passed before N messages (without --count: before any message), or a\n"
    "       DDS error\n"
    "  2    unknown topic\n"
    "  130  SIGINT/SIGTERM before N messages (with --count)";

void print_summary_error(const EchoOptions& o, const msgs::AnyTopicReader& reader,
                         uint64_t received, const char* what) {
  std::cerr << "situated echo: " << what << ": received " << received;
  if (o.count > 0) std::cerr << " of " << o.count;
  std::cerr << " message" << ((o.count > 0 ? o.count : received) == 1 ? "" : "s") << " on "
            << reader.ros_name() << " (DDS topic " << reader.dds_name() << ", domain "
            << o.domain << ", " << reader.matched() << " matched writer"
            << (reader.matched() == 1 ? "" : "s") << ")\n";
}

}  // namespace

int run_echo(const EchoOptions& o) {
  try {
    // First, before DDS starts any thread: SIGINT/SIGTERM end the loop below cleanly.
    dds::ShutdownGuard guard;

    if (!msgs::topics::find(o.topic)) {
      std::cerr << "situated echo: " << msgs::topics::UnknownTopic(o.topic).what() << '\n';
      return kExitUsage;
    }

    const dds::Participant participant(o.domain);
    msgs::AnyTopicReader reader(participant, o.topic, o.ns, o.lockstep);
    dds::WaitSet waitset(participant, &guard);
    reader.attach_to(waitset);
    // On stderr, so stdout stays one message per line: the reader is on the domain now.
    std::cerr << "situated echo: listening on " << reader.ros_name() << " (DDS topic " << reader.dds_name()
              << ", domain " << o.domain << ")" << std::endl;

    const bool has_timeout = o.timeout_s > 0.0;
    const auto deadline =
        has_timeout ? Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                         std::chrono::duration<double>(o.timeout_s))
                    : Clock::time_point::max();
    uint64_t received = 0;
    const auto done = [&] { return o.count > 0 && received >= o.count; };

    while (!done()) {
      reader.take_each([&](const nlohmann::json& message, const dds_sample_info_t&) {
        if (done()) return;  // a burst beyond --count
        std::cout << message.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace)
                  << '\n';
        std::cout.flush();
        ++received;
      });
      if (done()) break;
      if (guard.requested()) break;
      const auto now = Clock::now();
      if (now >= deadline) break;
      // Wake up at least once a second: a guard condition set by a signal is the normal
      // wake-up, this only bounds the damage of a missed one.
      const auto slice = std::min<Clock::duration>(deadline - now, std::chrono::seconds(1));
      if (!waitset.wait(slice)) break;  // shutdown requested
    }

    if (done()) return 0;
    if (guard.requested()) {
      if (o.count == 0) return 0;
      print_summary_error(o, reader, received, "interrupted");
      return kExitInterrupted;
    }
    // The timeout passed.
    if (o.count == 0 && received > 0) return 0;
    print_summary_error(o, reader, received, "timeout");
    return kExitFailure;
  } catch (const msgs::topics::UnknownTopic& e) {
    std::cerr << "situated echo: " << e.what() << '\n';
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "situated echo: " << e.what() << '\n';
    return kExitFailure;
  }
}

void add_echo_command(CLI::App& app) {
  auto options = std::make_shared<EchoOptions>();
  CLI::App* sub = app.add_subcommand("echo", "Print the messages of a topic as JSON lines");
  sub->add_option("topic", options->topic,
                  "ROS topic name, one of: " + msgs::topics::known_names())
      ->required();
  sub->add_option("-n,--count", options->count, "Exit 0 after N messages")
      ->check(CLI::PositiveNumber);
  sub->add_option("-t,--timeout", options->timeout_s,
                  "Give up after S seconds (default: wait forever)")
      ->check(CLI::PositiveNumber);
  add_domain_option(*sub, options->domain);
  sub->add_option("--namespace", options->ns, "ROS namespace of the topic, e.g. /robot1");
  sub->add_flag("--lockstep", options->lockstep,
                "Use the topic's lock-step QoS (reliable sensor topics) instead of real-time");
  sub->footer(kEchoFooter);
  set_action(*sub, [options] { return run_echo(*options); });
}

}  // namespace situated::tools
