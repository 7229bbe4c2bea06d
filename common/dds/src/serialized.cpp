#include "situated/dds/serialized.hpp"

#include "situated/dds/error.hpp"

#include <dds/ddsi/ddsi_cdrstream.h>
#include <dds/ddsi/ddsi_serdata.h>

#include <array>
#include <bit>
#include <cstdlib>
#include <cstring>
#include <new>
#include <stdexcept>

namespace situated::dds {
namespace {

// The encapsulation header: a big-endian representation identifier and 2 option bytes.
constexpr size_t kEncapsulationBytes = 4;
// Representation identifiers (DDS-XTypes 1.3, 7.6.3.1.2) of the plain encodings of
// non-mutable types: XCDR1 and XCDR2 (final), XCDR2 delimited (appendable).
constexpr uint16_t kCdrBe = 0x0000;
constexpr uint16_t kCdrLe = 0x0001;
constexpr uint16_t kCdr2Be = 0x0006;
constexpr uint16_t kCdr2Le = 0x0007;
constexpr uint16_t kDCdr2Be = 0x0008;
constexpr uint16_t kDCdr2Le = 0x0009;
constexpr uint32_t kXcdr1 = 1;  // CDR_ENC_VERSION_1
constexpr uint32_t kXcdr2 = 2;  // CDR_ENC_VERSION_2

// Releases the serdata of one dds_takecdr, also when the callback throws.
struct SerdataBatch {
  std::array<ddsi_serdata*, 64> data{};
  int32_t count = 0;
  ~SerdataBatch() {
    for (int32_t i = 0; i < count; ++i) ddsi_serdata_unref(data[static_cast<size_t>(i)]);
  }
};

// A sample of `descriptor` decoded by dds_stream_read, freed with its contents.
struct DecodedSample {
  const dds_topic_descriptor_t* descriptor;
  void* sample;
  explicit DecodedSample(const dds_topic_descriptor_t* d) : descriptor(d), sample(std::calloc(1, d->m_size)) {
    if (sample == nullptr) throw std::bad_alloc();
  }
  ~DecodedSample() {
    dds_sample_free(sample, descriptor, DDS_FREE_CONTENTS);
    std::free(sample);
  }
  DecodedSample(const DecodedSample&) = delete;
  DecodedSample& operator=(const DecodedSample&) = delete;
};

}  // namespace

size_t SerializedReader::take_serialized(BytesFn fn, void* context) {
  static_assert(kMaxPerTake == std::tuple_size_v<decltype(SerdataBatch::data)>);
  std::array<dds_sample_info_t, kMaxPerTake> infos{};
  size_t valid = 0;
  for (;;) {
    SerdataBatch batch;
    const int32_t n = dds_takecdr(handle(), batch.data.data(), kMaxPerTake, infos.data(), DDS_ANY_STATE);
    if (n < 0) check(n, "dds_takecdr(" + topic_name() + ")");
    if (n <= 0) break;
    batch.count = n;
    for (int32_t i = 0; i < n; ++i) {
      const dds_sample_info_t& info = infos[static_cast<size_t>(i)];
      if (!info.valid_data) continue;
      const ddsi_serdata* d = batch.data[static_cast<size_t>(i)];
      const uint32_t size = ddsi_serdata_size(d);
      scratch_.resize(size);
      ddsi_serdata_to_ser(d, 0, size, scratch_.data());
      fn(context, std::span<const uint8_t>(scratch_.data(), size), info);
      ++valid;
    }
    if (static_cast<uint32_t>(n) < kMaxPerTake) break;
  }
  return valid;
}

void SerializedWriter::write(std::span<const uint8_t> cdr, const std::function<void(const void* sample)>& check) {
  const std::string what = "serialized sample of " + std::string(descriptor_->m_typename) +
                           " for " + topic_name();
  if (cdr.size() < kEncapsulationBytes) {
    throw std::invalid_argument(what + ": " + std::to_string(cdr.size()) +
                                " bytes, shorter than the 4-byte encapsulation header");
  }
  const uint16_t id = static_cast<uint16_t>(cdr[0] << 8 | cdr[1]);
  bool little_endian = false;
  uint32_t xcdr_version = 0;
  switch (id) {
    case kCdrBe: xcdr_version = kXcdr1; break;
    case kCdrLe: xcdr_version = kXcdr1; little_endian = true; break;
    case kCdr2Be: case kDCdr2Be: xcdr_version = kXcdr2; break;
    case kCdr2Le: case kDCdr2Le: xcdr_version = kXcdr2; little_endian = true; break;
    default:
      throw std::invalid_argument(what + ": unsupported encapsulation identifier " +
                                  std::to_string(id) + " (expected CDR or CDR2)");
  }
  const bool bswap = little_endian != (std::endian::native == std::endian::little);
  const size_t payload = cdr.size() - kEncapsulationBytes;
  if (payload > UINT32_MAX) throw std::invalid_argument(what + ": too large");
  scratch_.assign(cdr.begin() + kEncapsulationBytes, cdr.end());
  uint32_t offset = 0;
  if (dds_stream_normalize_data(reinterpret_cast<char*>(scratch_.data()), &offset,
                                static_cast<uint32_t>(payload), bswap, xcdr_version,
                                descriptor_->m_ops) == nullptr) {
    throw std::invalid_argument(what + ": the " + std::to_string(cdr.size()) +
                                " bytes are not a valid sample of the type (corrupt or another type)");
  }
  const DecodedSample sample(descriptor_);
  dds_istream_t is;
  dds_istream_init(&is, static_cast<uint32_t>(payload), scratch_.data(), xcdr_version);
  dds_stream_read(&is, static_cast<char*>(sample.sample), descriptor_->m_ops);
  dds_istream_fini(&is);
  if (check) check(sample.sample);
  write_raw(sample.sample);
}

}  // namespace situated::dds
