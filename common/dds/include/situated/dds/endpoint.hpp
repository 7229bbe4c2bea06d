#pragma once
// The type-independent part of Writer<T> and Reader<T>, compiled once in situated_dds.

#include "situated/dds/qos.hpp"
#include "situated/dds/topic.hpp"

#include <dds/dds.h>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace situated::dds {

class Participant;

namespace detail {

class WriterBase {
 public:
  uint32_t matched() const;  // current publication-matched count
  // Polls the publication-matched status; true as soon as it is >= n, false at the timeout.
  // Wait for it before a write that must arrive. (Across processes the remote reader matches
  // this writer at about the same time; on loopback, samples written right after this
  // returned have always arrived in the tests, but a volatile sample written while the remote
  // side has not matched yet would be missed. Latched topics don't have that problem.)
  bool wait_for_matched(uint32_t n, std::chrono::milliseconds timeout) const;
  // Blocks until every matched reliable reader has acknowledged every sample written so far
  // (dds_wait_for_acks); true if they did, false at the timeout. Best-effort readers don't count.
  bool wait_for_acks(std::chrono::nanoseconds timeout) const;
  dds_entity_t handle() const { return writer_; }
  const std::string& topic_name() const { return topic_.name(); }

 protected:
  WriterBase(const Participant& participant, const dds_topic_descriptor_t* descriptor,
             const std::string& dds_name, const QosProfile& profile);
  ~WriterBase();
  WriterBase(WriterBase&& other) noexcept;
  WriterBase& operator=(WriterBase&& other) noexcept;
  WriterBase(const WriterBase&) = delete;
  WriterBase& operator=(const WriterBase&) = delete;

  void write_raw(const void* sample);

 private:
  Topic topic_;  // declared first: deleted after the writer
  dds_entity_t writer_ = 0;
};

class ReaderBase {
 public:
  uint32_t matched() const;  // current subscription-matched count
  bool wait_for_matched(uint32_t n, std::chrono::milliseconds timeout) const;
  dds_entity_t handle() const { return reader_; }
  const std::string& topic_name() const { return topic_.name(); }

  // Calls fn from Cyclone's delivery thread as soon as data arrives (a DATA_AVAILABLE
  // listener): the lowest-latency way to react, with no wake-up of another thread. fn runs
  // concurrently with the caller's threads (guard shared state) and must not throw: an
  // exception is caught and reported on stderr. Replaces any earlier callback.
  void on_data_available(std::function<void()> fn);

 protected:
  using SampleFn = void (*)(void* context, const void* sample, const dds_sample_info_t& info);

  ReaderBase(const Participant& participant, const dds_topic_descriptor_t* descriptor,
             const std::string& dds_name, const QosProfile& profile);
  ~ReaderBase();
  ReaderBase(ReaderBase&& other) noexcept;
  ReaderBase& operator=(ReaderBase&& other) noexcept;
  ReaderBase(const ReaderBase&) = delete;
  ReaderBase& operator=(const ReaderBase&) = delete;

  // Takes all available samples with a loan, max_per_call (clamped to [1, kMaxPerCall]) per
  // dds_take, calls fn for each valid one and returns their number. The loan is returned
  // even if fn throws.
  size_t take_raw(size_t max_per_call, SampleFn fn, void* context);
  static constexpr size_t kMaxPerCall = 1024;

 private:
  Topic topic_;  // declared first: deleted after the reader
  dds_entity_t reader_ = 0;
  std::vector<void*> buffers_;  // reused by take_raw: kMaxPerCall loan pointers
  std::vector<dds_sample_info_t> infos_;
  std::unique_ptr<std::function<void()>> on_data_;  // stable address for the C listener
};

}  // namespace detail
}  // namespace situated::dds
