#pragma once
// The model trainer's dataset: every accepted sensory-motor sample, appended and fsynced as it
// arrives (common/store record file: a DatasetHeader record, then one Sample record each), so
// that a restart loses nothing already accepted. A torn last record (a crash mid-write) is set
// aside on reopening; anything else malformed is an error naming the file, record and field.
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace situated::store { class RecordWriter; }

namespace situated::model_trainer {

class DatasetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SampleRecord {
  uint32_t seq = 0;          // branch event sequence number
  double stamp = 0.0;        // s
  std::vector<double> p;     // sensory input p_n
  uint8_t x = 0;             // motor command x_n
  uint8_t kind = 0;          // 0 branch, 1 terminal
  uint32_t run = 0;          // wandering run (a new run breaks the sequence)
};

struct LoadedDataset {
  uint32_t p_dim = 0;
  std::vector<SampleRecord> samples;
  std::optional<std::string> torn;  // the file ended inside a record (set aside on reopening)
};

// Throws DatasetError for a missing/corrupt file, a wrong header, or a sample whose p has the
// wrong size, NaN, or whose x is not 0 or 1 (naming the record index and the field).
LoadedDataset load_dataset(const std::string& path);

class DatasetWriter {
 public:
  // Creates the file with its header, or reopens it for appending after checking its header
  // agrees on p_dim.
  DatasetWriter(const std::string& path, uint32_t p_dim);
  ~DatasetWriter();
  // Validates and appends one sample (durable when this returns).
  void append(const SampleRecord& s);
  uint64_t samples() const;
  const std::optional<std::string>& torn_note() const;

 private:
  std::unique_ptr<store::RecordWriter> writer_;
  uint32_t p_dim_;
  std::string path_;
};

// Throws DatasetError naming `where` and the field when a sample is unusable.
void validate_sample(const SampleRecord& s, uint32_t p_dim, const std::string& where);

}  // namespace situated::model_trainer
