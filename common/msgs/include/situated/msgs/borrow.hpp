#pragma once
// Writing a generated C struct whose sequences and strings point into caller-owned memory
// (std::vector, std::array, std::string, ...), without copying, and viewing received ones.
//
//   msgs::LaserScan scan{};
//   std::vector<float> ranges = ...;
//   std::string frame = "laser";
//   msgs::borrow(scan.ranges, ranges);           // _buffer = ranges.data(), _release = false
//   msgs::borrow(scan.header.frame_id, frame);
//   writer.write(scan);                          // serialises; nothing is freed
//
// The borrowed memory must stay alive and unchanged until the last write() of the sample.
// Never pass a struct with borrowed members to dds_sample_free() or *_free().

#include <cstdint>
#include <iterator>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace situated::msgs {

// A generated sequence struct: dds_sequence_float, dds_sequence_int32, ...
template <class Seq>
concept DdsSequence = requires(Seq s) {
  s._maximum;
  s._length;
  s._buffer;
  s._release;
};

template <DdsSequence Seq>
using SequenceElement = std::remove_pointer_t<decltype(Seq::_buffer)>;

// Points seq at the contiguous elements of v (std::vector, std::array, std::span, C array):
// _buffer = data, _length = _maximum = size, _release = false. v may be const: Cyclone only
// reads a sample it writes. Temporaries are rejected, they would dangle.
template <DdsSequence Seq, class V>
void borrow(Seq& seq, V& v) {
  using Element = SequenceElement<Seq>;
  static_assert(std::is_same_v<Element, std::remove_cvref_t<decltype(*std::data(v))>>,
                "borrow: the container's element type differs from the sequence's");
  const auto size = std::size(v);
  if (size > std::numeric_limits<uint32_t>::max()) {
    throw std::length_error("borrow: more than 2^32-1 elements");
  }
  seq._buffer = size == 0 ? nullptr : const_cast<Element*>(std::data(v));
  seq._length = static_cast<uint32_t>(size);
  seq._maximum = static_cast<uint32_t>(size);
  seq._release = false;
}
template <DdsSequence Seq, class V>
void borrow(Seq& seq, const V&& v) = delete;

// Points a generated string member (char*) at s. Temporaries are rejected.
inline void borrow(char*& field, const std::string& s) { field = const_cast<char*>(s.c_str()); }
inline void borrow(char*& field, const char* s) { field = const_cast<char*>(s != nullptr ? s : ""); }
void borrow(char*& field, std::string&& s) = delete;

// Views of received samples (valid as long as the sample, e.g. inside take_each).
template <DdsSequence Seq>
std::span<const SequenceElement<Seq>> as_span(const Seq& seq) {
  if (seq._buffer == nullptr) return {};
  return {seq._buffer, seq._length};
}
template <DdsSequence Seq>
std::vector<SequenceElement<Seq>> to_vector(const Seq& seq) {
  const auto s = as_span(seq);
  return {s.begin(), s.end()};
}
inline std::string_view as_string_view(const char* s) { return s != nullptr ? s : ""; }

}  // namespace situated::msgs
