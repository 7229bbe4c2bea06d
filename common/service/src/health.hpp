#pragma once
// The skeleton's /health publisher: the service's state on every change and as a heartbeat
// every kHeartbeat, from its own thread, until destroyed.
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

#include "situated/dds/dds.hpp"
#include "situated/msgs/types.hpp"

namespace situated::service {

class Health {
 public:
  static constexpr std::chrono::milliseconds kHeartbeat{1000};  // `situated status` calls a service lost after 3 missed

  Health(const dds::Participant& participant, std::string service, std::string ns);
  ~Health();
  Health(const Health&) = delete;
  Health& operator=(const Health&) = delete;

  void set(uint8_t state, const std::string& detail);
  // The identity of this run of the service on /health: 16 random hex digits, new at every start.
  const std::string& instance() const { return instance_; }

 private:
  void publish_locked();
  dds::Writer<msgs::Health> writer_;
  std::string service_, ns_, host_, instance_, detail_;
  uint8_t state_ = msgs::health::kStarting;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::mutex mu_;
  std::condition_variable cv_;
  bool stopping_ = false;
  std::thread beat_;
};

}  // namespace situated::service
