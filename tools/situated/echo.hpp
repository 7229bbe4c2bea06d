#pragma once
// situated echo TOPIC: print the messages of a project topic as JSON lines.

#include <CLI/CLI.hpp>

#include <dds/dds.h>

#include <cstdint>
#include <string>

namespace situated::tools {

struct EchoOptions {
  std::string topic;       // ROS topic name, e.g. "/scan" (see situated/msgs/topics.hpp)
  uint64_t count = 0;      // exit after this many messages; 0: no limit
  double timeout_s = 0.0;  // give up after this many seconds; 0: no timeout
  dds_domainid_t domain = 0;
  std::string ns;          // ROS namespace, e.g. "/robot1"
  bool lockstep = false;   // the topic's lock-step QoS (reliable sensors) instead of real-time
};

// Prints one JSON object per message on stdout, one line each, flushed. Exit status:
//   0    --count N: N messages received. Without --count: stopped by the timeout after at
//        least one message, or by SIGINT/SIGTERM.
//   1    the timeout passed before N messages (without --count: before any message), or a
//        DDS error.
//   2    unknown topic (the message lists the known ones).
//   130  SIGINT/SIGTERM before N messages (--count only).
int run_echo(const EchoOptions& options);

void add_echo_command(CLI::App& app);

}  // namespace situated::tools
