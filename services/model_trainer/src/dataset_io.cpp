#include "situated/model_trainer/dataset_io.hpp"

#include <cmath>
#include <fstream>

#include "learning.pb.h"
#include "situated/store/record_file.hpp"

namespace situated::model_trainer {

namespace {
constexpr const char* kFormat = "situated.dataset.v1";

SampleRecord from_proto(const proto::Sample& m) {
  SampleRecord s;
  s.seq = m.seq();
  s.stamp = m.stamp();
  s.p.assign(m.p().begin(), m.p().end());
  s.x = static_cast<uint8_t>(m.x() > 255 ? 255 : m.x());
  s.kind = static_cast<uint8_t>(m.kind() > 255 ? 255 : m.kind());
  s.run = m.run();
  return s;
}
}  // namespace

void validate_sample(const SampleRecord& s, uint32_t p_dim, const std::string& where) {
  if (s.p.size() != p_dim)
    throw DatasetError(where + ": field 'p' has " + std::to_string(s.p.size()) + " units, the dataset " + std::to_string(p_dim));
  for (size_t i = 0; i < s.p.size(); ++i)
    if (!std::isfinite(s.p[i])) throw DatasetError(where + ": field 'p' holds NaN or infinity at unit " + std::to_string(i));
  if (s.x > 1) throw DatasetError(where + ": field 'x' must be 0 or 1, got " + std::to_string(s.x));
  if (s.kind > 1) throw DatasetError(where + ": field 'kind' must be 0 or 1, got " + std::to_string(s.kind));
  if (!std::isfinite(s.stamp)) throw DatasetError(where + ": field 'stamp' is not finite");
}

LoadedDataset load_dataset(const std::string& path) {
  store::ReadResult r;
  try {
    r = store::read_records(path);
  } catch (const store::StoreError& e) {
    throw DatasetError(e.what());
  }
  if (r.records.empty()) throw DatasetError(path + ": no header record");
  proto::DatasetHeader h;
  if (!h.ParseFromString(r.records[0]) || h.format() != kFormat)
    throw DatasetError(path + ": record 0 is not a " + std::string(kFormat) + " header");
  if (h.p_dim() < 1 || h.p_dim() > 64) throw DatasetError(path + ": header field 'p_dim' must be 1..64");
  LoadedDataset d;
  d.p_dim = h.p_dim();
  d.torn = r.torn;
  for (size_t i = 1; i < r.records.size(); ++i) {
    proto::Sample m;
    const std::string where = path + ": record " + std::to_string(i);
    if (!m.ParseFromString(r.records[i])) throw DatasetError(where + ": not a situated.proto.Sample");
    if (m.x() > 1) throw DatasetError(where + ": field 'x' must be 0 or 1, got " + std::to_string(m.x()));
    if (m.kind() > 1) throw DatasetError(where + ": field 'kind' must be 0 or 1, got " + std::to_string(m.kind()));
    SampleRecord s = from_proto(m);
    validate_sample(s, d.p_dim, where);
    d.samples.push_back(std::move(s));
  }
  return d;
}

DatasetWriter::DatasetWriter(const std::string& path, uint32_t p_dim) : p_dim_(p_dim), path_(path) {
  if (p_dim < 1) throw DatasetError(path + ": p_dim must be >= 1");
  bool exists = false;
  try {
    const LoadedDataset d = load_dataset(path);  // validates everything already accepted
    exists = true;
    if (d.p_dim != p_dim)
      throw DatasetError(path + ": header field 'p_dim' is " + std::to_string(d.p_dim) + ", this trainer uses " +
                         std::to_string(p_dim));
  } catch (const DatasetError&) {
    if (std::ifstream(path).good()) throw;  // an existing file that is bad: never overwrite it
  }
  try {
    writer_ = std::make_unique<store::RecordWriter>(path);
  } catch (const store::StoreError& e) {
    throw DatasetError(e.what());
  }
  if (!exists) {
    proto::DatasetHeader h;
    h.set_format(kFormat);
    h.set_p_dim(p_dim);
    h.set_created_by("situated model_trainer");
    writer_->append(h.SerializeAsString());
  }
}

DatasetWriter::~DatasetWriter() = default;

void DatasetWriter::append(const SampleRecord& s) {
  validate_sample(s, p_dim_, path_ + ": new sample");
  proto::Sample m;
  m.set_seq(s.seq);
  m.set_stamp(s.stamp);
  for (double v : s.p) m.add_p(v);
  m.set_x(s.x);
  m.set_kind(s.kind);
  m.set_run(s.run);
  try {
    writer_->append(m.SerializeAsString());
  } catch (const store::StoreError& e) {
    throw DatasetError(e.what());
  }
}

uint64_t DatasetWriter::samples() const { return writer_->records() - 1; }
const std::optional<std::string>& DatasetWriter::torn_note() const { return writer_->torn_note(); }

}  // namespace situated::model_trainer
