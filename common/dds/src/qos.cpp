#include "situated/dds/qos.hpp"

#include <algorithm>
#include <new>
#include <utility>

namespace situated::dds {

QosProfile QosProfile::sensor(bool lockstep) {
  if (lockstep) return {Reliability::Reliable, Durability::Volatile, 64};
  return {Reliability::BestEffort, Durability::Volatile, 5};
}

QosProfile QosProfile::event() { return {Reliability::Reliable, Durability::Volatile, 256}; }

QosProfile QosProfile::latched(int32_t depth) {
  return {Reliability::Reliable, Durability::TransientLocal, depth};
}

QosProfile QosProfile::reader_for(QosProfile writer_side) {
  QosProfile reader = writer_side;
  if (reader.depth > 0) reader.depth = std::max(reader.depth, kReaderMinDepth);
  return reader;
}

Qos::Qos(const QosProfile& profile) : qos_(dds_create_qos()) {
  if (qos_ == nullptr) throw std::bad_alloc();
  const bool keep_all = profile.depth <= 0;
  const dds_history_kind_t history = keep_all ? DDS_HISTORY_KEEP_ALL : DDS_HISTORY_KEEP_LAST;
  const int32_t depth = keep_all ? 1 : profile.depth;
  dds_qset_reliability(qos_,
                       profile.reliability == Reliability::Reliable ? DDS_RELIABILITY_RELIABLE
                                                                    : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_SECS(1));
  dds_qset_history(qos_, history, depth);
  if (profile.durability == Durability::TransientLocal) {
    dds_qset_durability(qos_, DDS_DURABILITY_TRANSIENT_LOCAL);
    // Without this, the writer keeps only one sample for late joiners.
    dds_qset_durability_service(qos_, 0, history, depth, DDS_LENGTH_UNLIMITED,
                                DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  } else {
    dds_qset_durability(qos_, DDS_DURABILITY_VOLATILE);
  }
}

Qos::~Qos() {
  if (qos_ != nullptr) dds_delete_qos(qos_);
}

Qos::Qos(Qos&& other) noexcept : qos_(std::exchange(other.qos_, nullptr)) {}

Qos& Qos::operator=(Qos&& other) noexcept {
  if (this != &other) {
    if (qos_ != nullptr) dds_delete_qos(qos_);
    qos_ = std::exchange(other.qos_, nullptr);
  }
  return *this;
}

}  // namespace situated::dds
