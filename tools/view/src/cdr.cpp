#include "situated/view/cdr.hpp"

#include <bit>
#include <cmath>
#include <cstring>

namespace situated::view {

namespace {
constexpr size_t kHeader = 4;
}

CdrWriter::CdrWriter() : out_{0x00, 0x01, 0x00, 0x00} {}

void CdrWriter::align(size_t n) {
  while ((out_.size() - kHeader) % n != 0) out_.push_back(0);
}

template <class T>
void CdrWriter::put(T v) {
  align(sizeof(T));
  uint8_t b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if constexpr (std::endian::native == std::endian::big)
    for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  out_.insert(out_.end(), b, b + sizeof(T));
}

void CdrWriter::i8(int8_t v) { put(v); }
void CdrWriter::u32(uint32_t v) { put(v); }
void CdrWriter::i32(int32_t v) { put(v); }
void CdrWriter::f32(float v) { put(v); }
void CdrWriter::f64(double v) { put(v); }

void CdrWriter::string(std::string_view s) {
  u32(static_cast<uint32_t>(s.size() + 1));
  out_.insert(out_.end(), s.begin(), s.end());
  out_.push_back(0);
}

Stamp stamp_of_ns(uint64_t ns) {
  return {static_cast<int32_t>(ns / 1000000000ull), static_cast<uint32_t>(ns % 1000000000ull)};
}

namespace {
void header(CdrWriter& w, Stamp stamp, std::string_view frame) {
  w.i32(stamp.sec);
  w.u32(stamp.nanosec);
  w.string(frame);
}
}  // namespace

std::vector<uint8_t> occupancy_grid_cdr(const Grid& g, Stamp stamp, std::string_view frame) {
  CdrWriter w;
  header(w, stamp, frame);
  // info: nav_msgs/MapMetaData
  w.i32(stamp.sec);
  w.u32(stamp.nanosec);
  w.f32(static_cast<float>(g.resolution));
  w.u32(g.width);
  w.u32(g.height);
  for (double v : {g.origin_x, g.origin_y, 0.0}) w.f64(v);
  for (double v : {0.0, 0.0, std::sin(0.5 * g.origin_yaw), std::cos(0.5 * g.origin_yaw)}) w.f64(v);
  w.u32(static_cast<uint32_t>(g.data.size()));
  for (int8_t c : g.data) w.i8(c);
  return w.bytes();
}

std::vector<uint8_t> tf_message_cdr(std::span<const Transform> transforms, Stamp stamp) {
  CdrWriter w;
  w.u32(static_cast<uint32_t>(transforms.size()));
  for (const Transform& t : transforms) {
    header(w, stamp, t.parent);
    w.string(t.child);
    for (double v : {t.x, t.y, t.z}) w.f64(v);
    for (double v : {t.qx, t.qy, t.qz, t.qw}) w.f64(v);
  }
  return w.bytes();
}

}  // namespace situated::view
