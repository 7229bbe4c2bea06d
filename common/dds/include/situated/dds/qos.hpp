#pragma once
// QoS profiles: the few combinations situated uses, and an RAII dds_qos_t built from one.

#include <dds/dds.h>

#include <cstdint>

namespace situated::dds {

enum class Reliability { BestEffort, Reliable };
enum class Durability { Volatile, TransientLocal };

struct QosProfile {
  Reliability reliability = Reliability::Reliable;
  Durability durability = Durability::Volatile;
  int32_t depth = 1;  // keep-last depth; <= 0 means keep-all

  // Sensor streams. Real time: best-effort keep-last 5 (a late sample is worthless);
  // lock-step: reliable keep-last 64 (every sample of a step must arrive).
  static QosProfile sensor(bool lockstep);
  // Discrete events that must not be lost: reliable, volatile, keep-last 256.
  static QosProfile event();
  // Latched state: reliable, transient-local, keep-last depth; the durability-service history
  // is keep-last depth too, so a late joiner gets the last `depth` samples.
  static QosProfile latched(int32_t depth = 1);
  // What a generic tool (echo, recorder) uses to read any writer with this writer-side
  // profile: same reliability (best-effort stays best-effort, reliable stays reliable), same
  // durability (transient-local kept, so late joiners get the history), and a reader history
  // of at least kReaderMinDepth (keep-all stays keep-all).
  static QosProfile reader_for(QosProfile writer_side);
  static constexpr int32_t kReaderMinDepth = 256;

  friend bool operator==(const QosProfile&, const QosProfile&) = default;
};

// RAII over dds_qos_t*: reliability (max blocking time 1 s), durability, history and, for
// transient-local, the durability-service history. Move-only.
class Qos {
 public:
  explicit Qos(const QosProfile& profile);
  ~Qos();
  Qos(Qos&& other) noexcept;
  Qos& operator=(Qos&& other) noexcept;
  Qos(const Qos&) = delete;
  Qos& operator=(const Qos&) = delete;

  const dds_qos_t* get() const { return qos_; }

 private:
  dds_qos_t* qos_ = nullptr;
};

}  // namespace situated::dds
