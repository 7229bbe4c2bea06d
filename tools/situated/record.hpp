#pragma once
// `situated record` and `situated replay`: topics to and from MCAP files (see record.cpp).

#include <CLI/CLI.hpp>

#include <dds/dds.h>

#include <optional>
#include <string>
#include <vector>

namespace situated::tools {

struct RecordOptions {
  std::string output;                // the MCAP file to write
  std::vector<std::string> topics;   // ROS names; empty: every registered topic
  dds_domainid_t domain = 0;
  std::string ns;                    // ROS namespace of the topics
  double duration_s = 0.0;           // 0: until SIGINT/SIGTERM
  bool lockstep = false;             // the sensor topics' lock-step (reliable) QoS
  double progress_interval_s = 1.0;  // how often the message counts go to stderr
};

struct ReplayOptions {
  std::string input;                 // the MCAP file to read
  double rate = 1.0;                 // 2: twice as fast; 0: as fast as the readers take them
  bool loop = false;
  dds_domainid_t domain = 0;
  std::optional<std::string> ns;     // unset: the namespace the file was recorded in
  std::vector<std::string> topics;   // ROS names (without namespace); empty: all
  bool lockstep = false;
  uint32_t wait_readers = 1;         // readers every topic waits for before the first message
  double wait_timeout_s = 2.0;       // how long it waits for them (then goes on, with a note)
};

// The MCAP channel metadata keys situated writes (and replay reads).
inline constexpr const char* kMetaRosTopic = "ros_topic";    // registry name, "/scan"
inline constexpr const char* kMetaNamespace = "namespace";   // "/robot1" or ""
inline constexpr const char* kMetaDdsTopic = "dds_topic";    // "rt/robot1/scan"
inline constexpr const char* kMetaDdsType = "dds_type";      // "sensor_msgs::msg::dds_::LaserScan_"
inline constexpr const char* kMetaQos = "qos";               // "reliable volatile keep-last 256"

int run_record(const RecordOptions& options);
int run_replay(const ReplayOptions& options);

void add_record_command(CLI::App& app);
void add_replay_command(CLI::App& app);

}  // namespace situated::tools
