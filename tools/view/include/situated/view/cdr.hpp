#pragma once
// CDR for the two messages `situated view` makes itself (no DDS type of the project has them):
// nav_msgs/msg/OccupancyGrid (the workspace) and tf2_msgs/msg/TFMessage (the true pose), as the
// bytes DDS would carry: XCDR1 little-endian after the 4-byte encapsulation header, each field
// aligned to its size counted from after the header.
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace situated::view {

class CdrWriter {
 public:
  CdrWriter();  // the encapsulation header: CDR_LE
  void i8(int8_t v);
  void u32(uint32_t v);
  void i32(int32_t v);
  void f32(float v);
  void f64(double v);
  void string(std::string_view s);  // u32 length with the NUL, the bytes, NUL
  const std::vector<uint8_t>& bytes() const { return out_; }

 private:
  void align(size_t n);
  template <class T>
  void put(T v);
  std::vector<uint8_t> out_;
};

struct Stamp {
  int32_t sec = 0;
  uint32_t nanosec = 0;
};
Stamp stamp_of_ns(uint64_t ns);

struct Grid {
  uint32_t width = 0, height = 0;
  double resolution = 0.0;                   // m per cell
  double origin_x = 0.0, origin_y = 0.0;     // m, the cell (0, 0)'s corner
  double origin_yaw = 0.0;                   // rad
  std::vector<int8_t> data;                  // row-major from the origin, -1 unknown, 0-100
};
std::vector<uint8_t> occupancy_grid_cdr(const Grid& grid, Stamp stamp, std::string_view frame);

struct Transform {
  std::string parent, child;
  double x = 0.0, y = 0.0, z = 0.0;
  double qx = 0.0, qy = 0.0, qz = 0.0, qw = 1.0;
};
std::vector<uint8_t> tf_message_cdr(std::span<const Transform> transforms, Stamp stamp);

}  // namespace situated::view
