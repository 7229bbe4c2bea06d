#include "situated/dds/endpoint.hpp"

#include "situated/dds/error.hpp"
#include "situated/dds/participant.hpp"

#include <algorithm>
#include <cstdio>
#include <thread>
#include <utility>

namespace situated::dds::detail {
namespace {

template <class GetCount>
bool poll_matched(uint32_t n, std::chrono::milliseconds timeout, GetCount get_count) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    if (get_count() >= n) return true;
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) return false;
    std::this_thread::sleep_for(
        std::min<std::chrono::steady_clock::duration>(std::chrono::milliseconds(5), deadline - now));
  }
}

}  // namespace

// ---- WriterBase

WriterBase::WriterBase(const Participant& participant, const dds_topic_descriptor_t* descriptor,
                       const std::string& dds_name, const QosProfile& profile)
    : topic_(participant, descriptor, dds_name, profile) {
  const Qos qos(profile);
  writer_ = check(dds_create_writer(participant.handle(), topic_.handle(), qos.get(), nullptr),
                  "dds_create_writer(" + dds_name + ")");
}

WriterBase::~WriterBase() {
  if (writer_ > 0) dds_delete(writer_);
}

WriterBase::WriterBase(WriterBase&& other) noexcept
    : topic_(std::move(other.topic_)), writer_(std::exchange(other.writer_, 0)) {}

WriterBase& WriterBase::operator=(WriterBase&& other) noexcept {
  if (this != &other) {
    if (writer_ > 0) dds_delete(writer_);
    writer_ = std::exchange(other.writer_, 0);
    topic_ = std::move(other.topic_);
  }
  return *this;
}

void WriterBase::write_raw(const void* sample) {
  const dds_return_t rc = dds_write(writer_, sample);
  if (rc < 0) check(rc, "dds_write(" + topic_.name() + ")");  // message built on failure only
}

uint32_t WriterBase::matched() const {
  dds_publication_matched_status_t status{};
  const dds_return_t rc = dds_get_publication_matched_status(writer_, &status);
  if (rc < 0) check(rc, "dds_get_publication_matched_status(" + topic_.name() + ")");
  return status.current_count;
}

bool WriterBase::wait_for_matched(uint32_t n, std::chrono::milliseconds timeout) const {
  return poll_matched(n, timeout, [this] { return matched(); });
}

bool WriterBase::wait_for_acks(std::chrono::nanoseconds timeout) const {
  const dds_return_t rc = dds_wait_for_acks(writer_, static_cast<dds_duration_t>(timeout.count()));
  if (rc == DDS_RETCODE_TIMEOUT) return false;
  if (rc < 0) check(rc, "dds_wait_for_acks(" + topic_.name() + ")");
  return true;
}

// ---- ReaderBase

ReaderBase::ReaderBase(const Participant& participant, const dds_topic_descriptor_t* descriptor,
                       const std::string& dds_name, const QosProfile& profile)
    : topic_(participant, descriptor, dds_name, profile) {
  const Qos qos(profile);
  reader_ = check(dds_create_reader(participant.handle(), topic_.handle(), qos.get(), nullptr),
                  "dds_create_reader(" + dds_name + ")");
}

ReaderBase::~ReaderBase() {
  // Deleting the reader waits for a running listener callback to return.
  if (reader_ > 0) dds_delete(reader_);
}

namespace {
void data_available_trampoline(dds_entity_t, void* arg) {
  try {
    (*static_cast<std::function<void()>*>(arg))();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "situated_dds: data-available callback threw: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "situated_dds: data-available callback threw\n");
  }
}
}  // namespace

void ReaderBase::on_data_available(std::function<void()> fn) {
  auto holder = std::make_unique<std::function<void()>>(std::move(fn));
  dds_listener_t* listener = dds_create_listener(holder.get());
  dds_lset_data_available(listener, data_available_trampoline);
  const dds_return_t rc = dds_set_listener(reader_, listener);
  dds_delete_listener(listener);
  check(rc, "dds_set_listener(" + topic_.name() + ")");
  on_data_ = std::move(holder);
  // Data that arrived before the listener was set raises no new event: deliver it now.
  (*on_data_)();
}

ReaderBase::ReaderBase(ReaderBase&& other) noexcept
    : topic_(std::move(other.topic_)),
      reader_(std::exchange(other.reader_, 0)),
      buffers_(std::move(other.buffers_)),
      infos_(std::move(other.infos_)),
      on_data_(std::move(other.on_data_)) {}

ReaderBase& ReaderBase::operator=(ReaderBase&& other) noexcept {
  if (this != &other) {
    if (reader_ > 0) dds_delete(reader_);
    reader_ = std::exchange(other.reader_, 0);
    topic_ = std::move(other.topic_);
    buffers_ = std::move(other.buffers_);
    infos_ = std::move(other.infos_);
    on_data_ = std::move(other.on_data_);
  }
  return *this;
}

uint32_t ReaderBase::matched() const {
  dds_subscription_matched_status_t status{};
  const dds_return_t rc = dds_get_subscription_matched_status(reader_, &status);
  if (rc < 0) check(rc, "dds_get_subscription_matched_status(" + topic_.name() + ")");
  return status.current_count;
}

bool ReaderBase::wait_for_matched(uint32_t n, std::chrono::milliseconds timeout) const {
  return poll_matched(n, timeout, [this] { return matched(); });
}

size_t ReaderBase::take_raw(size_t max_per_call, SampleFn fn, void* context) {
  const size_t max = std::clamp<size_t>(max_per_call, 1, kMaxPerCall);
  // A loaned dds_take fills as many pointers as the largest loan ever made on this reader
  // (Cyclone 0.10 reuses the loan buffer and "initialises" all of buf), whoever made it: the
  // pointer array always has room for the largest loan allowed.
  if (buffers_.size() < kMaxPerCall) buffers_.resize(kMaxPerCall);
  if (infos_.size() < max) infos_.resize(max);
  // Returns the loan of one dds_take, also when fn throws.
  struct Loan {
    dds_entity_t reader;
    void** buffers;
    int32_t count;
    ~Loan() {
      if (count > 0) dds_return_loan(reader, buffers, count);
    }
  };
  size_t valid = 0;
  for (;;) {
    buffers_[0] = nullptr;  // a null first pointer asks dds_take for a loan
    const int32_t n =
        dds_take(reader_, buffers_.data(), infos_.data(), max, static_cast<uint32_t>(max));
    if (n < 0) check(n, "dds_take(" + topic_.name() + ")");
    if (n <= 0) break;
    const Loan loan{reader_, buffers_.data(), n};
    for (int32_t i = 0; i < n; ++i) {
      if (!infos_[static_cast<size_t>(i)].valid_data) continue;
      fn(context, buffers_[static_cast<size_t>(i)], infos_[static_cast<size_t>(i)]);
      ++valid;
    }
    if (static_cast<size_t>(n) < max) break;
  }
  return valid;
}

}  // namespace situated::dds::detail
