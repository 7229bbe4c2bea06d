#pragma once
// MCAP's primitive encodings (little-endian integers; strings and byte arrays with a uint32
// length prefix; maps and arrays with a uint32 byte-length prefix), shared by writer and reader.

#include "situated/mcap/mcap.hpp"

#include <cstring>
#include <span>
#include <string>

namespace situated::mcap::detail {

// Opcode (1 byte) + record content length (uint64).
inline constexpr size_t kRecordPrefixBytes = 9;
// Footer content: summary_start, summary_offset_start (uint64 each), summary_crc (uint32).
inline constexpr uint64_t kFooterContentBytes = 20;
inline constexpr uint64_t kFooterRecordBytes = kRecordPrefixBytes + kFooterContentBytes;

// Appends encoded fields to a byte buffer.
class Builder {
 public:
  explicit Builder(Bytes& out) : out_(out) {}

  void u8(uint8_t v) { out_.push_back(v); }
  void u16(uint16_t v) { le(v, 2); }
  void u32(uint32_t v) { le(v, 4); }
  void u64(uint64_t v) { le(v, 8); }
  // resize + memcpy rather than insert: GCC 12 warns falsely (-Wstringop-overflow) on
  // inserting into an empty vector at -O3.
  void raw(std::span<const uint8_t> bytes) {
    if (bytes.empty()) return;
    const size_t at = out_.size();
    out_.resize(at + bytes.size());
    std::memcpy(out_.data() + at, bytes.data(), bytes.size());
  }
  void str(const std::string& s) {
    u32(static_cast<uint32_t>(s.size()));
    raw({reinterpret_cast<const uint8_t*>(s.data()), s.size()});
  }
  void bytes(std::span<const uint8_t> b) {
    u32(static_cast<uint32_t>(b.size()));
    raw(b);
  }
  // Starts a uint32 byte-length prefix (of a map or array); end_prefix fills it in.
  size_t begin_prefix() {
    const size_t at = out_.size();
    u32(0);
    return at;
  }
  void end_prefix(size_t at) {
    const uint64_t n = out_.size() - at - 4;
    for (size_t i = 0; i < 4; ++i) out_[at + i] = static_cast<uint8_t>(n >> (8 * i));
  }
  // Starts a record: opcode and a uint64 length that end_record fills in.
  size_t begin_record(Opcode op) {
    u8(static_cast<uint8_t>(op));
    const size_t at = out_.size();
    u64(0);
    return at;
  }
  void end_record(size_t at) {
    const uint64_t n = out_.size() - at - 8;
    for (size_t i = 0; i < 8; ++i) out_[at + i] = static_cast<uint8_t>(n >> (8 * i));
  }
  void string_map(const StringMap& m) {
    const size_t at = begin_prefix();
    for (const auto& [k, v] : m) {
      str(k);
      str(v);
    }
    end_prefix(at);
  }

 private:
  void le(uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_.push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
  Bytes& out_;
};

inline uint64_t get_le(const uint8_t* p, int n) {
  uint64_t v = 0;
  for (int i = 0; i < n; ++i) v |= static_cast<uint64_t>(p[i]) << (8 * i);
  return v;
}

// Reads fields from one record's content; a field that runs past the end throws FormatError
// naming the file, the record's offset, the record and the field.
class Cursor {
 public:
  Cursor(std::span<const uint8_t> content, const std::string& path, uint64_t record_offset,
         const char* record)
      : data_(content), path_(path), offset_(record_offset), record_(record) {}

  uint8_t u8(const char* field) { return static_cast<uint8_t>(get_le(take(1, field), 1)); }
  uint16_t u16(const char* field) { return static_cast<uint16_t>(get_le(take(2, field), 2)); }
  uint32_t u32(const char* field) { return static_cast<uint32_t>(get_le(take(4, field), 4)); }
  uint64_t u64(const char* field) { return get_le(take(8, field), 8); }
  std::span<const uint8_t> span(uint64_t n, const char* field) {
    const uint8_t* p = take(n, field);
    return {p, static_cast<size_t>(n)};
  }
  std::string str(const char* field) {
    const uint32_t n = u32(field);
    const std::span<const uint8_t> s = span(n, field);
    return {reinterpret_cast<const char*>(s.data()), s.size()};
  }
  Bytes bytes(const char* field) {
    const uint32_t n = u32(field);
    const std::span<const uint8_t> s = span(n, field);
    return {s.begin(), s.end()};
  }
  StringMap string_map(const char* field) {
    const uint32_t n = u32(field);
    Cursor inner(span(n, field), path_, offset_, record_);
    StringMap m;
    while (!inner.at_end()) {
      std::string k = inner.str(field);
      m[std::move(k)] = inner.str(field);
    }
    return m;
  }
  template <class V>
  std::map<uint16_t, V> u16_map(const char* field) {
    const uint32_t n = u32(field);
    Cursor inner(span(n, field), path_, offset_, record_);
    std::map<uint16_t, V> m;
    while (!inner.at_end()) {
      const uint16_t k = inner.u16(field);
      m[k] = static_cast<V>(get_le(inner.take(sizeof(V), field), sizeof(V)));
    }
    return m;
  }
  std::span<const uint8_t> rest() {
    const std::span<const uint8_t> r = data_.subspan(pos_);
    pos_ = data_.size();
    return r;
  }
  bool at_end() const { return pos_ >= data_.size(); }

 private:
  const uint8_t* take(uint64_t n, const char* field) {
    if (n > data_.size() - pos_) {
      throw FormatError(path_ + ": offset " + std::to_string(offset_) + ": " + record_ +
                        " record: field '" + field + "' needs " + std::to_string(n) +
                        " bytes, only " + std::to_string(data_.size() - pos_) +
                        " left in the record (corrupt length)");
    }
    const uint8_t* p = data_.data() + pos_;
    pos_ += static_cast<size_t>(n);
    return p;
  }

  std::span<const uint8_t> data_;
  size_t pos_ = 0;
  const std::string& path_;
  uint64_t offset_;
  const char* record_;
};

}  // namespace situated::mcap::detail
