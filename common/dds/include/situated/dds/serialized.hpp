#pragma once
// Type-erased endpoints that move samples as serialized CDR: the bytes DDS puts on the wire
// (XCDR1 for the project's @final types), starting with the 4-byte encapsulation header. For
// tools that record and replay any topic without naming its C type.

#include "situated/dds/endpoint.hpp"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

namespace situated::dds {

// Reads samples of the type `descriptor` describes as CDR bytes. Move-only.
class SerializedReader : public detail::ReaderBase {
 public:
  SerializedReader(const Participant& participant, const dds_topic_descriptor_t* descriptor,
                   const std::string& dds_name, const QosProfile& profile)
      : detail::ReaderBase(participant, descriptor, dds_name, profile) {}

  // Takes every available sample (dds_takecdr) and calls f(std::span<const uint8_t> cdr,
  // const dds_sample_info_t&) for each valid one; returns their number. The bytes are only
  // valid during the call. Samples are released even if f throws.
  template <class F>
  size_t take_each(F&& f) {
    using Fn = std::remove_reference_t<F>;
    static_assert(std::is_invocable_v<Fn&, std::span<const uint8_t>, const dds_sample_info_t&>,
                  "take_each: f must be callable as f(std::span<const uint8_t>, const "
                  "dds_sample_info_t&)");
    BytesFn thunk = [](void* context, std::span<const uint8_t> cdr, const dds_sample_info_t& info) {
      (*static_cast<Fn*>(context))(cdr, info);
    };
    return take_serialized(thunk, const_cast<void*>(static_cast<const void*>(std::addressof(f))));
  }

 private:
  using BytesFn = void (*)(void* context, std::span<const uint8_t> cdr, const dds_sample_info_t& info);
  size_t take_serialized(BytesFn fn, void* context);
  static constexpr uint32_t kMaxPerTake = 64;
  std::vector<uint8_t> scratch_;  // reused: one sample's bytes
};

// Writes samples of the type `descriptor` describes, given as CDR bytes. write() checks the
// bytes against the type (dds_stream_normalize_data: lengths, bounds, byte order), decodes them
// into a sample and writes it, so what readers receive is the same sample. Move-only.
class SerializedWriter : public detail::WriterBase {
 public:
  SerializedWriter(const Participant& participant, const dds_topic_descriptor_t* descriptor,
                   const std::string& dds_name, const QosProfile& profile)
      : detail::WriterBase(participant, descriptor, dds_name, profile), descriptor_(descriptor) {}

  // Throws std::invalid_argument (saying why) if cdr is not a valid sample of the type, DdsError
  // if the write fails. check, if given, sees the decoded sample (the type's C struct) before it
  // is written and refuses it by throwing.
  void write(std::span<const uint8_t> cdr, const std::function<void(const void* sample)>& check = {});

 private:
  const dds_topic_descriptor_t* descriptor_;
  std::vector<uint8_t> scratch_;  // reused: the payload, normalised in place
};

}  // namespace situated::dds
