#include "records.hpp"
#include "situated/mcap/mcap.hpp"

#include <cerrno>
#include <cstring>
#include <sstream>

namespace situated::mcap {

using detail::Cursor;
using detail::get_le;
using detail::kFooterRecordBytes;
using detail::kRecordPrefixBytes;

namespace {

// A record longer than this is a corrupt length field, not something to allocate.
constexpr uint64_t kMaxRecordBytes = uint64_t{1} << 32;

std::string hex(std::span<const uint8_t> bytes) {
  std::ostringstream s;
  s << std::hex;
  for (size_t i = 0; i < bytes.size(); ++i) {
    if (i > 0) s << ' ';
    s << (bytes[i] < 16 ? "0" : "") << static_cast<unsigned>(bytes[i]);
  }
  return s.str();
}

std::string hex32(uint32_t v) {
  std::ostringstream s;
  s << "0x" << std::hex << v;
  return s.str();
}

bool is_magic(std::span<const uint8_t> bytes) {
  return bytes.size() == kMagic.size() && std::equal(bytes.begin(), bytes.end(), kMagic.begin());
}

void read_message(Cursor& c, Message& out) {
  out.channel_id = c.u16("channel_id");
  out.sequence = c.u32("sequence");
  out.log_time_ns = c.u64("log_time");
  out.publish_time_ns = c.u64("publish_time");
  const std::span<const uint8_t> data = c.rest();
  out.data.assign(data.begin(), data.end());
}

}  // namespace

Reader::Reader(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "rb");
  if (file_ == nullptr) throw FormatError(path + ": cannot open: " + std::strerror(errno));
  try {
    if (std::fseek(file_, 0, SEEK_END) != 0) fail(0, "cannot seek");
    const long size = std::ftell(file_);
    if (size < 0) fail(0, "cannot tell the size");
    file_size_ = static_cast<uint64_t>(size);

    std::array<uint8_t, kMagic.size()> magic{};
    if (file_size_ < magic.size()) {
      fail(0, "not an MCAP file: " + std::to_string(file_size_) +
                  " bytes, shorter than the 8-byte magic");
    }
    read_at(0, magic.data(), magic.size());
    if (!is_magic(magic)) {
      fail(0, "not an MCAP file: wrong magic " + hex(magic) + " (expected " + hex(kMagic) + ")");
    }
    data_crc_ = crc32(magic);

    // The Header record.
    uint8_t prefix[kRecordPrefixBytes];
    if (file_size_ < magic.size() + kRecordPrefixBytes) {
      fail(magic.size(), "truncated: the file ends before the Header record");
    }
    read_at(magic.size(), prefix, sizeof prefix);
    const uint64_t header_len = get_le(prefix + 1, 8);
    if (prefix[0] != static_cast<uint8_t>(Opcode::Header)) {
      fail(magic.size(), std::string("expected the Header record, found opcode ") +
                             hex({prefix, 1}) + " (" + opcode_name(prefix[0]) + ")");
    }
    const uint64_t header_end = magic.size() + kRecordPrefixBytes + header_len;
    if (header_len > kMaxRecordBytes || header_end > file_size_) {
      fail(magic.size(), "truncated or corrupt: the Header record claims " +
                             std::to_string(header_len) + " bytes, the file has " +
                             std::to_string(file_size_));
    }
    Bytes content(static_cast<size_t>(header_len));
    read_at(magic.size() + kRecordPrefixBytes, content.data(), content.size());
    data_crc_ = crc32({prefix, sizeof prefix}, data_crc_);
    data_crc_ = crc32(content, data_crc_);
    Cursor c(content, path_, magic.size(), "Header");
    header_.profile = c.str("profile");
    header_.library = c.str("library");
    pos_ = header_end;

    read_footer_and_summary();
  } catch (...) {
    std::fclose(file_);
    file_ = nullptr;
    throw;
  }
}

Reader::~Reader() {
  if (file_ != nullptr) std::fclose(file_);
}

void Reader::fail(uint64_t offset, const std::string& what) const {
  throw FormatError(path_ + ": offset " + std::to_string(offset) + ": " + what);
}

void Reader::read_at(uint64_t offset, void* buf, size_t n) {
  if (offset + n > file_size_) {
    fail(offset, "truncated: needs " + std::to_string(n) + " bytes, the file ends at " +
                     std::to_string(file_size_));
  }
  if (std::fseek(file_, static_cast<long>(offset), SEEK_SET) != 0 ||
      std::fread(buf, 1, n, file_) != n) {
    fail(offset, std::string("read failed: ") + std::strerror(errno));
  }
}

void Reader::read_footer_and_summary() {
  const uint64_t min_size = kMagic.size() * 2 + kFooterRecordBytes;
  std::array<uint8_t, kMagic.size()> magic{};
  if (file_size_ < pos_ + kFooterRecordBytes + kMagic.size()) {
    fail(file_size_, "truncated: no room for the Footer record and the trailing magic (" +
                         std::to_string(file_size_) + " bytes; at least " +
                         std::to_string(min_size) + " needed)");
  }
  const uint64_t magic_at = file_size_ - kMagic.size();
  read_at(magic_at, magic.data(), magic.size());
  if (!is_magic(magic)) {
    fail(magic_at, "truncated or not closed: no trailing magic at the end of the file (found " +
                       hex(magic) + ")");
  }
  const uint64_t footer_at = magic_at - kFooterRecordBytes;
  uint8_t footer[kFooterRecordBytes];
  read_at(footer_at, footer, sizeof footer);
  if (footer[0] != static_cast<uint8_t>(Opcode::Footer) ||
      get_le(footer + 1, 8) != detail::kFooterContentBytes) {
    fail(footer_at, "corrupt: no Footer record (opcode 0x02, length 20) before the trailing magic");
  }
  summary_start_ = get_le(footer + 9, 8);
  const uint64_t summary_offset_start = get_le(footer + 17, 8);
  const uint32_t summary_crc = static_cast<uint32_t>(get_le(footer + 25, 4));
  data_end_ = footer_at;
  if (summary_start_ == 0) return;
  if (summary_start_ < pos_ || summary_start_ > footer_at ||
      (summary_offset_start != 0 &&
       (summary_offset_start < summary_start_ || summary_offset_start > footer_at))) {
    fail(footer_at, "corrupt Footer: summary_start " + std::to_string(summary_start_) +
                        " / summary_offset_start " + std::to_string(summary_offset_start) +
                        " outside the file's records [" + std::to_string(pos_) + ", " +
                        std::to_string(footer_at) + "]");
  }
  data_end_ = summary_start_;

  // The summary and summary offset sections, and the footer up to its CRC field.
  Bytes summary(static_cast<size_t>(footer_at - summary_start_));
  read_at(summary_start_, summary.data(), summary.size());
  if (summary_crc != 0) {
    uint32_t crc = crc32(summary);
    crc = crc32({footer, kFooterRecordBytes - 4}, crc);
    if (crc != summary_crc) {
      fail(summary_start_, "summary CRC mismatch: computed " + hex32(crc) + ", the Footer says " +
                               hex32(summary_crc) + " (corrupt summary)");
    }
  }
  const uint64_t summary_end = summary_offset_start != 0 ? summary_offset_start : footer_at;
  size_t at = 0;
  while (summary_start_ + at < summary_end) {
    const uint64_t offset = summary_start_ + at;
    if (summary_end - offset < kRecordPrefixBytes) {
      fail(offset, "corrupt summary: a partial record prefix before offset " +
                       std::to_string(summary_end));
    }
    const uint8_t op = summary[at];
    const uint64_t len = get_le(summary.data() + at + 1, 8);
    if (len > summary_end - offset - kRecordPrefixBytes) {
      fail(offset, std::string("corrupt summary: ") + opcode_name(op) + " record claims " +
                       std::to_string(len) + " bytes, runs past offset " +
                       std::to_string(summary_end));
    }
    const std::span<const uint8_t> content(summary.data() + at + kRecordPrefixBytes,
                                           static_cast<size_t>(len));
    if (!take_definition(op, content, offset)) {
      if (op == static_cast<uint8_t>(Opcode::Statistics)) {
        Cursor c(content, path_, offset, "Statistics");
        Statistics s;
        s.message_count = c.u64("message_count");
        s.schema_count = c.u16("schema_count");
        s.channel_count = c.u32("channel_count");
        s.attachment_count = c.u32("attachment_count");
        s.metadata_count = c.u32("metadata_count");
        s.chunk_count = c.u32("chunk_count");
        s.message_start_time_ns = c.u64("message_start_time");
        s.message_end_time_ns = c.u64("message_end_time");
        s.channel_message_counts = c.u16_map<uint64_t>("channel_message_counts");
        statistics_ = std::move(s);
      } else if (op == static_cast<uint8_t>(Opcode::ChunkIndex)) {
        ++chunk_index_count_;
      }
    }
    at += static_cast<size_t>(kRecordPrefixBytes + len);
  }
}

bool Reader::take_definition(uint8_t opcode, std::span<const uint8_t> content, uint64_t offset) {
  if (opcode == static_cast<uint8_t>(Opcode::Schema)) {
    Cursor c(content, path_, offset, "Schema");
    Schema s;
    s.id = c.u16("id");
    s.name = c.str("name");
    s.encoding = c.str("encoding");
    s.data = c.bytes("data");
    if (s.id == 0) fail(offset, "Schema record with the reserved id 0");
    schemas_[s.id] = std::move(s);
    return true;
  }
  if (opcode == static_cast<uint8_t>(Opcode::Channel)) {
    Cursor c(content, path_, offset, "Channel");
    Channel ch;
    ch.id = c.u16("id");
    ch.schema_id = c.u16("schema_id");
    ch.topic = c.str("topic");
    ch.message_encoding = c.str("message_encoding");
    ch.metadata = c.string_map("metadata");
    channels_[ch.id] = std::move(ch);
    return true;
  }
  return false;
}

bool Reader::next(Message& out) {
  for (;;) {
    // Records of the chunk being walked.
    if (chunk_pos_ < chunk_.size()) {
      const uint64_t offset = chunk_offset_ + chunk_pos_;  // for errors: the chunk's file offset + position
      const size_t left = chunk_.size() - chunk_pos_;
      if (left < kRecordPrefixBytes) {
        fail(chunk_offset_, "corrupt chunk: a partial record prefix at position " +
                                std::to_string(chunk_pos_) + " of its records");
      }
      const uint8_t op = chunk_[chunk_pos_];
      const uint64_t len = get_le(chunk_.data() + chunk_pos_ + 1, 8);
      if (len > left - kRecordPrefixBytes) {
        fail(chunk_offset_, std::string("corrupt chunk: ") + opcode_name(op) + " record at position " +
                                std::to_string(chunk_pos_) + " claims " + std::to_string(len) +
                                " bytes, " + std::to_string(left - kRecordPrefixBytes) + " left");
      }
      const std::span<const uint8_t> content(chunk_.data() + chunk_pos_ + kRecordPrefixBytes,
                                             static_cast<size_t>(len));
      chunk_pos_ += static_cast<size_t>(kRecordPrefixBytes + len);
      if (take_definition(op, content, offset)) continue;
      if (op != static_cast<uint8_t>(Opcode::Message)) continue;
      Cursor c(content, path_, offset, "Message");
      read_message(c, out);
      if (channels_.count(out.channel_id) == 0) {
        fail(chunk_offset_, "Message of unknown channel id " + std::to_string(out.channel_id));
      }
      return true;
    }
    chunk_.clear();
    chunk_pos_ = 0;

    if (done_) return false;
    if (pos_ >= data_end_) {
      done_ = true;  // no Data End record: the data section simply ends
      return false;
    }
    const uint64_t offset = pos_;
    if (data_end_ - offset < kRecordPrefixBytes) {
      fail(offset, "truncated or corrupt: " + std::to_string(data_end_ - offset) +
                       " bytes before offset " + std::to_string(data_end_) +
                       ", less than a record prefix");
    }
    uint8_t prefix[kRecordPrefixBytes];
    read_at(offset, prefix, sizeof prefix);
    const uint8_t op = prefix[0];
    const uint64_t len = get_le(prefix + 1, 8);
    if (len > kMaxRecordBytes || len > data_end_ - offset - kRecordPrefixBytes) {
      fail(offset, std::string("truncated or corrupt: ") + opcode_name(op) + " record (opcode " +
                       hex({prefix, 1}) + ") claims " + std::to_string(len) +
                       " bytes, only " + std::to_string(data_end_ - offset - kRecordPrefixBytes) +
                       " remain before offset " + std::to_string(data_end_));
    }
    Bytes content(static_cast<size_t>(len));
    read_at(offset + kRecordPrefixBytes, content.data(), content.size());
    pos_ = offset + kRecordPrefixBytes + len;

    if (op == static_cast<uint8_t>(Opcode::DataEnd)) {
      Cursor c(content, path_, offset, "Data End");
      const uint32_t expected = c.u32("data_section_crc");
      if (expected != 0 && expected != data_crc_) {
        fail(offset, "data section CRC mismatch: computed " + hex32(data_crc_) +
                         ", Data End says " + hex32(expected) + " (corrupt data)");
      }
      done_ = true;
      return false;
    }
    data_crc_ = crc32({prefix, sizeof prefix}, data_crc_);
    data_crc_ = crc32(content, data_crc_);

    if (take_definition(op, content, offset)) continue;
    if (op == static_cast<uint8_t>(Opcode::Message)) {
      Cursor c(content, path_, offset, "Message");
      read_message(c, out);
      if (channels_.count(out.channel_id) == 0) {
        fail(offset, "Message of unknown channel id " + std::to_string(out.channel_id));
      }
      return true;
    }
    if (op == static_cast<uint8_t>(Opcode::Chunk)) {
      Cursor c(content, path_, offset, "Chunk");
      c.u64("message_start_time");
      c.u64("message_end_time");
      const uint64_t uncompressed_size = c.u64("uncompressed_size");
      const uint32_t uncompressed_crc = c.u32("uncompressed_crc");
      const std::string compression = c.str("compression");
      const uint64_t records_len = c.u64("records");
      const std::span<const uint8_t> records = c.span(records_len, "records");
      if (!compression.empty()) {
        fail(offset, "Chunk compressed with '" + compression +
                         "': situated_mcap reads uncompressed chunks only");
      }
      if (uncompressed_size != records.size()) {
        fail(offset, "corrupt Chunk: uncompressed_size " + std::to_string(uncompressed_size) +
                         " but " + std::to_string(records.size()) + " bytes of records");
      }
      if (uncompressed_crc != 0) {
        const uint32_t crc = crc32(records);
        if (crc != uncompressed_crc) {
          fail(offset, "Chunk CRC mismatch: computed " + hex32(crc) + ", the Chunk says " +
                           hex32(uncompressed_crc) + " (corrupt chunk)");
        }
      }
      chunk_.assign(records.begin(), records.end());
      chunk_offset_ = offset;
      chunk_pos_ = 0;
      continue;
    }
    // Message Index, Attachment, Metadata, ...: not needed to read the messages.
  }
}

}  // namespace situated::mcap
