#pragma once
// situated_mcap: a small, self-contained writer and reader of MCAP files (https://mcap.dev/spec,
// major version 0). Messages are opaque bytes here: no DDS, no message types.
//
//   mcap::Writer out("run.mcap", {.profile = ""});
//   const uint16_t schema = out.add_schema("pkg::Foo", "omgidl", idl_bytes);
//   const uint16_t channel = out.add_channel(schema, "/foo", "cdr");
//   out.write(channel, sequence, log_time_ns, publish_time_ns, bytes);
//   out.close();                                   // summary, footer, trailing magic
//
//   mcap::Reader in("run.mcap");                   // checks magic, footer, summary CRC
//   mcap::Message m;
//   while (in.next(m)) { ... in.channels().at(m.channel_id) ... }
//
// The writer writes uncompressed chunks, each followed by its Message Index records, then a
// Data End record with the data-section CRC, a summary (Schema, Channel, Statistics and Chunk
// Index records), Summary Offset records and the Footer with the summary CRC. The reader reads
// any MCAP file whose chunks are uncompressed, checking every CRC that is not zero. See
// README.md next to this library.

#include <array>
#include <cstdint>
#include <cstdio>
#include <map>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace situated::mcap {

inline constexpr std::array<uint8_t, 8> kMagic = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

enum class Opcode : uint8_t {
  Header = 0x01,
  Footer = 0x02,
  Schema = 0x03,
  Channel = 0x04,
  Message = 0x05,
  Chunk = 0x06,
  MessageIndex = 0x07,
  ChunkIndex = 0x08,
  Attachment = 0x09,
  AttachmentIndex = 0x0A,
  Statistics = 0x0B,
  Metadata = 0x0C,
  MetadataIndex = 0x0D,
  SummaryOffset = 0x0E,
  DataEnd = 0x0F,
};

const char* opcode_name(uint8_t opcode);  // "Message", or "unknown" (opcodes >= 0x80 are private)

using Bytes = std::vector<uint8_t>;
using StringMap = std::map<std::string, std::string>;

struct Header {
  std::string profile;  // "" (none), "ros1", "ros2", ...
  std::string library;
};

struct Schema {
  uint16_t id = 0;  // 1..65535; 0 means "no schema" in a Channel
  std::string name;
  std::string encoding;  // "omgidl", "ros2msg", ...
  Bytes data;
};

struct Channel {
  uint16_t id = 0;
  uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;  // "cdr", ...
  StringMap metadata;
};

struct Message {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time_ns = 0;      // when it was recorded
  uint64_t publish_time_ns = 0;  // when it was published (the DDS source timestamp)
  Bytes data;
};

struct Statistics {
  uint64_t message_count = 0;
  uint16_t schema_count = 0;
  uint32_t channel_count = 0;
  uint32_t attachment_count = 0;
  uint32_t metadata_count = 0;
  uint32_t chunk_count = 0;
  uint64_t message_start_time_ns = 0;  // earliest log time; 0 if no message
  uint64_t message_end_time_ns = 0;    // latest log time; 0 if no message
  std::map<uint16_t, uint64_t> channel_message_counts;
};

// A malformed, truncated or corrupt file, or an I/O failure: what() names the file and, for
// format errors, the byte offset ("run.mcap: offset 1234: ...").
class FormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct WriterOptions {
  std::string profile;                                // Header.profile; "" for none
  std::string library = "situated_mcap";              // Header.library
  uint64_t chunk_bytes = uint64_t{1} << 20;           // a chunk is closed once its records reach this
};

// Writes one MCAP file. Not thread-safe; neither copyable nor movable.
class Writer {
 public:
  // Creates (truncates) path and writes the magic and the Header. Throws FormatError.
  explicit Writer(const std::string& path, WriterOptions options = {});
  // Closes the file if close() was not called; errors are then only printed on stderr.
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Ids are assigned in order: schemas from 1, channels from 0. Throws std::invalid_argument
  // for an unknown schema id, std::length_error when the ids run out.
  uint16_t add_schema(const std::string& name, const std::string& encoding, std::span<const uint8_t> data);
  uint16_t add_channel(uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                       const StringMap& metadata = {});

  // Appends a message; throws std::invalid_argument for an unknown channel, FormatError on I/O
  // failure.
  void write(uint16_t channel_id, uint32_t sequence, uint64_t log_time_ns, uint64_t publish_time_ns,
             std::span<const uint8_t> data);

  // Writes the last chunk, Data End, the summary, the Footer and the trailing magic, flushes
  // and fsyncs. Throws FormatError. Idempotent.
  void close();

  const std::string& path() const { return path_; }
  bool is_open() const { return file_ != nullptr; }
  const Statistics& statistics() const { return stats_; }

 private:
  struct ChunkIndex {
    uint64_t message_start_time_ns = 0;
    uint64_t message_end_time_ns = 0;
    uint64_t chunk_start_offset = 0;
    uint64_t chunk_length = 0;
    std::map<uint16_t, uint64_t> message_index_offsets;
    uint64_t message_index_length = 0;
    uint64_t records_size = 0;
  };

  void emit(std::span<const uint8_t> bytes);  // to the file; the data-section CRC follows it
  void flush_chunk();

  std::string path_;
  WriterOptions options_;
  std::FILE* file_ = nullptr;
  uint64_t offset_ = 0;
  uint32_t data_crc_ = 0;
  bool in_data_section_ = true;
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  Statistics stats_;
  // The open chunk: its records, their time range and the per-channel message index
  // (log time, offset in the chunk's records).
  Bytes chunk_;
  uint64_t chunk_start_ns_ = 0;
  uint64_t chunk_end_ns_ = 0;
  bool chunk_has_messages_ = false;
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> chunk_index_;
  std::vector<ChunkIndex> chunk_indexes_;
};

// Reads one MCAP file sequentially (neither copyable nor movable). The constructor checks the leading magic, the Header,
// the Footer and trailing magic (a file that was not closed, e.g. truncated, is an error naming
// the offset), and reads the summary (schemas, channels, statistics) if there is one; next()
// then walks the data section, descending into chunks. CRCs that are not zero are checked:
// each chunk's when it is read, the data section's at Data End, the summary's on open.
class Reader {
 public:
  explicit Reader(const std::string& path);  // throws FormatError
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  // The next message in file order; false after the data section. Schema and Channel records
  // met on the way are added to schemas()/channels(). Throws FormatError (file and offset) on
  // a malformed or corrupt record, a compressed chunk, or a message of an unknown channel.
  bool next(Message& out);

  const Header& header() const { return header_; }
  // From the summary on open (if any), completed by the records next() meets.
  const std::map<uint16_t, Schema>& schemas() const { return schemas_; }
  const std::map<uint16_t, Channel>& channels() const { return channels_; }
  const std::optional<Statistics>& statistics() const { return statistics_; }  // summary's
  bool has_summary() const { return summary_start_ != 0; }
  size_t chunk_index_count() const { return chunk_index_count_; }
  const std::string& path() const { return path_; }
  uint64_t file_size() const { return file_size_; }

 private:
  void read_at(uint64_t offset, void* buf, size_t n);
  [[noreturn]] void fail(uint64_t offset, const std::string& what) const;
  void read_footer_and_summary();
  // Handles a Schema or Channel record; true if it was one.
  bool take_definition(uint8_t opcode, std::span<const uint8_t> content, uint64_t offset);

  std::string path_;
  std::FILE* file_ = nullptr;
  uint64_t file_size_ = 0;
  Header header_;
  std::map<uint16_t, Schema> schemas_;
  std::map<uint16_t, Channel> channels_;
  std::optional<Statistics> statistics_;
  size_t chunk_index_count_ = 0;
  uint64_t summary_start_ = 0;
  uint64_t data_end_ = 0;  // offset where the data section ends (summary or footer)
  uint64_t pos_ = 0;       // next record in the data section
  uint32_t data_crc_ = 0;  // CRC of the data section read so far
  bool done_ = false;
  // The chunk being walked: its records, their file offset (for errors) and the position.
  Bytes chunk_;
  uint64_t chunk_offset_ = 0;
  size_t chunk_pos_ = 0;
};

uint32_t crc32(std::span<const uint8_t> bytes, uint32_t crc = 0);  // CRC-32 (IEEE), as MCAP

}  // namespace situated::mcap
