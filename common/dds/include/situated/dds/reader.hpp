#pragma once
// A typed DDS reader.

#include "situated/dds/endpoint.hpp"
#include "situated/dds/topic.hpp"

#include <cstddef>
#include <memory>
#include <string>
#include <type_traits>

namespace situated::dds {

// Reads samples of the generated C type T (declared with SITUATED_DDS_TYPE). Move-only.
template <class T>
class Reader : public detail::ReaderBase {
 public:
  Reader(const Participant& participant, const std::string& dds_name, const QosProfile& profile)
      : detail::ReaderBase(participant, TopicType<T>::descriptor(), dds_name, profile) {}

  // Takes every available sample with a loan and calls f(const T&, const dds_sample_info_t&)
  // (or f(const T&)) for each valid one (info.valid_data); returns the number of valid
  // samples. The sample is only valid during the call. The loan is returned even if f throws;
  // the exception propagates, and the rest of that batch (already taken) is dropped.
  //
  // max_per_call is clamped to [1, 1024]; more samples mean more dds_take calls.
  //
  // Cyclone 0.10 caveat when mixing in raw calls on handle(): a loaned dds_read/dds_take
  // fills as many pointers into buf as the largest loan ever made on the reader, so such a
  // call needs a buf of at least max_per_call slots (and at most 1024 samples per call).
  template <class F>
  size_t take_each(F&& f, size_t max_per_call = 64) {
    using Fn = std::remove_reference_t<F>;
    static_assert(std::is_invocable_v<Fn&, const T&, const dds_sample_info_t&> ||
                      std::is_invocable_v<Fn&, const T&>,
                  "take_each: f must be callable as f(const T&, const dds_sample_info_t&) "
                  "or f(const T&)");
    SampleFn thunk = [](void* context, const void* sample, const dds_sample_info_t& info) {
      Fn& fn = *static_cast<Fn*>(context);
      if constexpr (std::is_invocable_v<Fn&, const T&, const dds_sample_info_t&>) {
        fn(*static_cast<const T*>(sample), info);
      } else {
        fn(*static_cast<const T*>(sample));
      }
    };
    return take_raw(max_per_call, thunk,
                    const_cast<void*>(static_cast<const void*>(std::addressof(f))));
  }

  // Inherited: uint32_t matched() const; bool wait_for_matched(n, timeout) const;
  //            dds_entity_t handle() const; const std::string& topic_name() const;
};

}  // namespace situated::dds
