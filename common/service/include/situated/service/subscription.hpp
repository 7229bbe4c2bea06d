#pragma once
// One subscription of a service: a reader of a registered topic in the service's namespace,
// with the registry's QoS, whose messages go one by one to a handler under the service's lock.
// A handler that throws drops that message only: it is counted and logged as
// "dropped <what>: <reason>", and the service goes on. Messages reach the handler once start()
// is called; the destructor detaches it before the reader goes.
#include "situated/dds/reader.hpp"
#include "situated/msgs/topics.hpp"
#include "situated/service/service.hpp"

#include <spdlog/spdlog.h>

#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace situated::service {

// Thrown by a handler for a message it refuses; what() is the reason logged.
class Dropped : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

template <class T>
class Subscription {
 public:
  using Handler = std::function<void(const T&)>;

  // `what` names one message in the log ("a scan"). QoS: the registry's (writer side).
  Subscription(Context& ctx, std::string_view ros_topic, std::string what, std::mutex& mu, Handler fn)
      : Subscription(ctx, ros_topic, std::move(what), mu, std::move(fn),
                     msgs::topics::qos(ros_topic, ctx.lockstep)) {}
  // The same with an explicit QoS (e.g. dds::QosProfile::reader_for of the registry's).
  Subscription(Context& ctx, std::string_view ros_topic, std::string what, std::mutex& mu, Handler fn,
               const dds::QosProfile& qos)
      : ctx_(ctx), what_(std::move(what)), mu_(mu), fn_(std::move(fn)),
        reader_(ctx.participant, ctx.topic(checked(ros_topic)), qos) {}
  ~Subscription() { reader_.on_data_available([] {}); }
  Subscription(const Subscription&) = delete;
  Subscription& operator=(const Subscription&) = delete;

  // Hands every message that arrives from now on to the handler (in Cyclone's delivery thread),
  // then, still under the lock, calls after_batch (if given) once per batch taken.
  void start(std::function<void()> after_batch = {}) {
    after_batch_ = std::move(after_batch);
    reader_.on_data_available([this] {
      std::lock_guard<std::mutex> lock(mu_);
      take_all();
      if (after_batch_) after_batch_();
    });
  }
  // Takes what is there now (at most max_per_call samples per DDS take), in the caller's thread;
  // the caller holds the lock.
  size_t take_all(size_t max_per_call = 64) {
    return reader_.take_each([this](const T& m) {
      try {
        fn_(m);
      } catch (const std::exception& e) {
        ++dropped_;
        ctx_.log->warn("dropped {}: {}", what_, e.what());
      }
    }, max_per_call);
  }

  uint64_t dropped() const { return dropped_; }  // read under the lock
  const std::string& topic_name() const { return reader_.topic_name(); }
  dds::Reader<T>& reader() { return reader_; }

 private:
  static std::string_view checked(std::string_view ros_topic) {
    msgs::topics::check_type(msgs::topics::get(ros_topic), dds::TopicType<T>::descriptor());
    return ros_topic;
  }

  Context& ctx_;
  std::string what_;
  std::mutex& mu_;
  Handler fn_;
  std::function<void()> after_batch_;
  dds::Reader<T> reader_;
  uint64_t dropped_ = 0;
};

}  // namespace situated::service
