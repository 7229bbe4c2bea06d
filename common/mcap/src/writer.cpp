#include "records.hpp"
#include "situated/mcap/mcap.hpp"

#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <iostream>
#include <limits>
#include <utility>

namespace situated::mcap {

using detail::Builder;

namespace {
// One Schema or Channel record, the same in the data section and in the summary.
void put_schema(Builder& b, const Schema& s) {
  const size_t at = b.begin_record(Opcode::Schema);
  b.u16(s.id);
  b.str(s.name);
  b.str(s.encoding);
  b.bytes(s.data);
  b.end_record(at);
}

void put_channel(Builder& b, const Channel& c) {
  const size_t at = b.begin_record(Opcode::Channel);
  b.u16(c.id);
  b.u16(c.schema_id);
  b.str(c.topic);
  b.str(c.message_encoding);
  b.string_map(c.metadata);
  b.end_record(at);
}
}  // namespace

uint32_t crc32(std::span<const uint8_t> bytes, uint32_t crc) {
  // zlib's crc32 is CRC-32/IEEE (reflected 0xEDB88320, init and final xor 0xFFFFFFFF), the one
  // MCAP specifies; chunks of at most UINT_MAX bytes at a time.
  uLong c = crc;
  size_t done = 0;
  while (done < bytes.size()) {
    const size_t n = std::min<size_t>(bytes.size() - done, std::numeric_limits<uInt>::max());
    c = ::crc32(c, bytes.data() + done, static_cast<uInt>(n));
    done += n;
  }
  return static_cast<uint32_t>(c);
}

const char* opcode_name(uint8_t opcode) {
  switch (static_cast<Opcode>(opcode)) {
    case Opcode::Header: return "Header";
    case Opcode::Footer: return "Footer";
    case Opcode::Schema: return "Schema";
    case Opcode::Channel: return "Channel";
    case Opcode::Message: return "Message";
    case Opcode::Chunk: return "Chunk";
    case Opcode::MessageIndex: return "Message Index";
    case Opcode::ChunkIndex: return "Chunk Index";
    case Opcode::Attachment: return "Attachment";
    case Opcode::AttachmentIndex: return "Attachment Index";
    case Opcode::Statistics: return "Statistics";
    case Opcode::Metadata: return "Metadata";
    case Opcode::MetadataIndex: return "Metadata Index";
    case Opcode::SummaryOffset: return "Summary Offset";
    case Opcode::DataEnd: return "Data End";
  }
  return "unknown";
}

Writer::Writer(const std::string& path, WriterOptions options)
    : path_(path), options_(std::move(options)) {
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) {
    throw FormatError(path + ": cannot create: " + std::strerror(errno));
  }
  Bytes out;
  Builder b(out);
  b.raw(kMagic);
  const size_t at = b.begin_record(Opcode::Header);
  b.str(options_.profile);
  b.str(options_.library);
  b.end_record(at);
  emit(out);
}

Writer::~Writer() {
  if (file_ == nullptr) return;
  try {
    close();
  } catch (const std::exception& e) {
    std::cerr << "situated_mcap: " << e.what() << '\n';
    if (file_ != nullptr) std::fclose(file_);
    file_ = nullptr;
  }
}

void Writer::emit(std::span<const uint8_t> bytes) {
  if (bytes.empty()) return;
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) {
    throw FormatError(path_ + ": offset " + std::to_string(offset_) +
                      ": write failed: " + std::strerror(errno));
  }
  if (in_data_section_) data_crc_ = crc32(bytes, data_crc_);
  offset_ += bytes.size();
}

uint16_t Writer::add_schema(const std::string& name, const std::string& encoding,
                            std::span<const uint8_t> data) {
  if (file_ == nullptr) throw std::logic_error(path_ + ": add_schema after close");
  if (schemas_.size() >= std::numeric_limits<uint16_t>::max()) {
    throw std::length_error(path_ + ": too many schemas (ids are uint16, 0 reserved)");
  }
  Schema s;
  s.id = static_cast<uint16_t>(schemas_.size() + 1);
  s.name = name;
  s.encoding = encoding;
  s.data.assign(data.begin(), data.end());
  Builder b(chunk_);
  put_schema(b, s);
  schemas_.push_back(std::move(s));
  return schemas_.back().id;
}

uint16_t Writer::add_channel(uint16_t schema_id, const std::string& topic,
                             const std::string& message_encoding, const StringMap& metadata) {
  if (file_ == nullptr) throw std::logic_error(path_ + ": add_channel after close");
  if (schema_id > schemas_.size()) {
    throw std::invalid_argument(path_ + ": channel " + topic + ": unknown schema id " +
                                std::to_string(schema_id));
  }
  if (channels_.size() > std::numeric_limits<uint16_t>::max()) {
    throw std::length_error(path_ + ": too many channels (ids are uint16)");
  }
  Channel c;
  c.id = static_cast<uint16_t>(channels_.size());
  c.schema_id = schema_id;
  c.topic = topic;
  c.message_encoding = message_encoding;
  c.metadata = metadata;
  Builder b(chunk_);
  put_channel(b, c);
  channels_.push_back(std::move(c));
  return channels_.back().id;
}

void Writer::write(uint16_t channel_id, uint32_t sequence, uint64_t log_time_ns,
                   uint64_t publish_time_ns, std::span<const uint8_t> data) {
  if (file_ == nullptr) throw std::logic_error(path_ + ": write after close");
  if (channel_id >= channels_.size()) {
    throw std::invalid_argument(path_ + ": write: unknown channel id " + std::to_string(channel_id));
  }
  const uint64_t offset_in_chunk = chunk_.size();
  Builder b(chunk_);
  const size_t at = b.begin_record(Opcode::Message);
  b.u16(channel_id);
  b.u32(sequence);
  b.u64(log_time_ns);
  b.u64(publish_time_ns);
  b.raw(data);
  b.end_record(at);
  chunk_index_[channel_id].emplace_back(log_time_ns, offset_in_chunk);
  if (!chunk_has_messages_) {
    chunk_start_ns_ = chunk_end_ns_ = log_time_ns;
    chunk_has_messages_ = true;
  } else {
    chunk_start_ns_ = std::min(chunk_start_ns_, log_time_ns);
    chunk_end_ns_ = std::max(chunk_end_ns_, log_time_ns);
  }
  if (stats_.message_count == 0) {
    stats_.message_start_time_ns = stats_.message_end_time_ns = log_time_ns;
  } else {
    stats_.message_start_time_ns = std::min(stats_.message_start_time_ns, log_time_ns);
    stats_.message_end_time_ns = std::max(stats_.message_end_time_ns, log_time_ns);
  }
  ++stats_.message_count;
  ++stats_.channel_message_counts[channel_id];
  if (chunk_.size() >= options_.chunk_bytes) flush_chunk();
}

void Writer::flush_chunk() {
  if (chunk_.empty()) return;
  ChunkIndex index;
  index.message_start_time_ns = chunk_has_messages_ ? chunk_start_ns_ : 0;
  index.message_end_time_ns = chunk_has_messages_ ? chunk_end_ns_ : 0;
  index.chunk_start_offset = offset_;
  index.records_size = chunk_.size();

  Bytes out;
  Builder b(out);
  const size_t at = b.begin_record(Opcode::Chunk);
  b.u64(index.message_start_time_ns);
  b.u64(index.message_end_time_ns);
  b.u64(chunk_.size());  // uncompressed_size
  b.u32(crc32(chunk_));  // uncompressed_crc
  b.str("");             // compression: none
  b.u64(chunk_.size());
  b.raw(chunk_);
  b.end_record(at);
  index.chunk_length = out.size();

  // One Message Index record per channel with messages in the chunk, in log-time order.
  uint64_t index_offset = offset_ + out.size();
  for (auto& [channel, entries] : chunk_index_) {
    std::stable_sort(entries.begin(), entries.end(),
                     [](const auto& a, const auto& c) { return a.first < c.first; });
    const size_t start = out.size();
    const size_t rec = b.begin_record(Opcode::MessageIndex);
    b.u16(channel);
    const size_t arr = b.begin_prefix();
    for (const auto& [time, offset] : entries) {
      b.u64(time);
      b.u64(offset);
    }
    b.end_prefix(arr);
    b.end_record(rec);
    index.message_index_offsets[channel] = index_offset;
    index_offset += out.size() - start;
    index.message_index_length += out.size() - start;
  }
  emit(out);
  chunk_indexes_.push_back(std::move(index));
  ++stats_.chunk_count;
  chunk_.clear();
  chunk_index_.clear();
  chunk_has_messages_ = false;
}

void Writer::close() {
  if (file_ == nullptr) return;
  flush_chunk();

  Bytes out;
  Builder b(out);
  size_t at = b.begin_record(Opcode::DataEnd);
  b.u32(data_crc_);
  b.end_record(at);
  emit(out);
  in_data_section_ = false;

  // The summary: one group per record type, each located by a Summary Offset record.
  const uint64_t summary_start = offset_;
  out.clear();
  struct Group {
    Opcode op;
    uint64_t start;
    uint64_t length;
  };
  std::vector<Group> groups;
  const auto group = [&](Opcode op, size_t begin) {
    if (out.size() > begin) groups.push_back({op, summary_start + begin, out.size() - begin});
  };
  size_t begin = out.size();
  for (const Schema& s : schemas_) put_schema(b, s);
  group(Opcode::Schema, begin);
  begin = out.size();
  for (const Channel& c : channels_) put_channel(b, c);
  group(Opcode::Channel, begin);

  stats_.schema_count = static_cast<uint16_t>(schemas_.size());
  stats_.channel_count = static_cast<uint32_t>(channels_.size());
  begin = out.size();
  at = b.begin_record(Opcode::Statistics);
  b.u64(stats_.message_count);
  b.u16(stats_.schema_count);
  b.u32(stats_.channel_count);
  b.u32(stats_.attachment_count);
  b.u32(stats_.metadata_count);
  b.u32(stats_.chunk_count);
  b.u64(stats_.message_start_time_ns);
  b.u64(stats_.message_end_time_ns);
  size_t map = b.begin_prefix();
  for (const auto& [channel, count] : stats_.channel_message_counts) {
    b.u16(channel);
    b.u64(count);
  }
  b.end_prefix(map);
  b.end_record(at);
  group(Opcode::Statistics, begin);

  begin = out.size();
  for (const ChunkIndex& c : chunk_indexes_) {
    at = b.begin_record(Opcode::ChunkIndex);
    b.u64(c.message_start_time_ns);
    b.u64(c.message_end_time_ns);
    b.u64(c.chunk_start_offset);
    b.u64(c.chunk_length);
    map = b.begin_prefix();
    for (const auto& [channel, offset] : c.message_index_offsets) {
      b.u16(channel);
      b.u64(offset);
    }
    b.end_prefix(map);
    b.u64(c.message_index_length);
    b.str("");              // compression
    b.u64(c.records_size);  // compressed_size
    b.u64(c.records_size);  // uncompressed_size
    b.end_record(at);
  }
  group(Opcode::ChunkIndex, begin);

  const uint64_t summary_offset_start = summary_start + out.size();
  for (const Group& g : groups) {
    at = b.begin_record(Opcode::SummaryOffset);
    b.u8(static_cast<uint8_t>(g.op));
    b.u64(g.start);
    b.u64(g.length);
    b.end_record(at);
  }
  // Footer; its summary_crc covers the summary, the summary offsets and the footer up to
  // (excluding) the CRC field.
  b.u8(static_cast<uint8_t>(Opcode::Footer));
  b.u64(detail::kFooterContentBytes);
  b.u64(summary_start);
  b.u64(summary_offset_start);
  b.u32(crc32(out));
  b.raw(kMagic);
  emit(out);

  std::FILE* f = std::exchange(file_, nullptr);
  const bool flushed = std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;
  const int err = errno;
  const bool closed = std::fclose(f) == 0;
  if (!flushed || !closed) {
    throw FormatError(path_ + ": closing failed: " + std::strerror(flushed ? errno : err));
  }
}

}  // namespace situated::mcap
