#include "health.hpp"

#include <unistd.h>

#include <array>
#include <cstdio>
#include <random>

#include "situated/msgs/stamp.hpp"
#include "situated/msgs/topics.hpp"

namespace situated::service {

namespace {
std::string hostname() {
  std::array<char, 256> buf{};
  if (gethostname(buf.data(), buf.size() - 1) != 0) return "";
  return buf.data();
}

// A service is known by this, not by (host, pid): in containers every service is pid 1, with
// the host's name under host networking.
std::string new_instance_id() {
  std::random_device rd;
  const uint64_t v = (static_cast<uint64_t>(rd()) << 32) ^ rd() ^
                     static_cast<uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count());
  std::array<char, 17> buf{};
  std::snprintf(buf.data(), buf.size(), "%016llx", static_cast<unsigned long long>(v));
  return buf.data();
}
}  // namespace

Health::Health(const dds::Participant& participant, std::string service, std::string ns)
    : writer_(participant, dds::ros_topic_name(ns, msgs::topics::kHealth), msgs::topics::qos(msgs::topics::kHealth, false)),
      service_(std::move(service)),
      ns_(std::move(ns)),
      host_(hostname()),
      instance_(new_instance_id()),
      detail_("starting") {
  std::lock_guard<std::mutex> lock(mu_);
  publish_locked();
  beat_ = std::thread([this] {
    std::unique_lock<std::mutex> l(mu_);
    while (!cv_.wait_for(l, kHeartbeat, [this] { return stopping_; })) publish_locked();
  });
}

Health::~Health() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stopping_ = true;
  }
  cv_.notify_one();
  beat_.join();
}

void Health::set(uint8_t state, const std::string& detail) {
  std::lock_guard<std::mutex> lock(mu_);
  state_ = state;
  detail_ = detail;
  publish_locked();
}

void Health::publish_locked() {
  msgs::Health m{};
  m.header.stamp = msgs::to_stamp(std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count());
  m.service = service_.data();
  m.ns = ns_.data();
  m.host = host_.data();
  m.pid = static_cast<uint32_t>(getpid());
  m.instance = instance_.data();
  m.state = state_;
  m.detail = detail_.data();
  m.uptime = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  m.heartbeat_period_ms = static_cast<uint32_t>(kHeartbeat.count());
  try {
    writer_.write(m);
  } catch (const std::exception&) {
    // health is best effort: a failed write must not take the service down
  }
}

}  // namespace situated::service
