#pragma once
// Durable record files for the learning artefacts: an 8-byte magic, then records of
// [uint32 length][uint32 CRC-32 of the payload][payload], little-endian. Appending writes one
// record and fsyncs it, so a sample is on disk before it counts as accepted; reading checks
// every CRC, so truncation and corruption are found and named (file and byte offset).
//
// A torn last record (the process died while writing it) is recovered on open for appending:
// the torn bytes are moved to "<file>.torn-<offset>" and the file is cut back to its last whole
// record. Corruption before the last record is never "repaired": opening fails and nothing is
// touched.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace situated::store {

class StoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ReadResult {
  std::vector<std::string> records;  // payloads of every whole, valid record, in order
  uint64_t valid_bytes = 0;          // file offset just past the last valid record
  std::optional<std::string> torn;   // set when the file ends inside a record: what and where
};

// Reads a record file. Throws StoreError (naming the file and offset) for a missing or
// unreadable file, a wrong magic, or a CRC or length mismatch that is not at the very end.
ReadResult read_records(const std::string& path);

class RecordWriter {
 public:
  // Opens for appending, creating the file (with its magic) if needed. An existing file is
  // read first: a torn tail is moved aside as described above (torn_note() says so).
  explicit RecordWriter(const std::string& path);
  ~RecordWriter();
  RecordWriter(const RecordWriter&) = delete;
  RecordWriter& operator=(const RecordWriter&) = delete;

  // Appends one record and fsyncs; throws StoreError on any failure (a full disk included),
  // after cutting the file back to its last whole record.
  void append(const std::string& payload);
  uint64_t records() const { return records_; }
  const std::optional<std::string>& torn_note() const { return torn_note_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
  uint64_t records_ = 0;
  uint64_t size_ = 0;      // bytes of the file up to its last whole record
  bool broken_ = false;    // a failed append could not be cut back
  std::optional<std::string> torn_note_;
};

// Single-message files (checkpoints, codebooks): one record, written to a temporary file,
// fsynced and renamed over the target, so a reader sees the old or the new file, never half.
void write_single(const std::string& path, const std::string& payload);
std::string read_single(const std::string& path);  // throws StoreError unless exactly one valid record

uint32_t crc32(const std::string& bytes);

}  // namespace situated::store
