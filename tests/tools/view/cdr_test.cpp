#include "situated/view/cdr.hpp"

#include <gtest/gtest.h>

#include <cstring>

namespace situated::view {
namespace {

template <class T>
T at(const std::vector<uint8_t>& b, size_t offset) {
  T v;
  std::memcpy(&v, b.data() + offset, sizeof(T));
  return v;
}

TEST(ViewCdr, FieldsAreAlignedFromAfterTheHeader) {
  CdrWriter w;
  w.i8(-3);
  w.u32(7);     // aligned to 4: 3 bytes of padding
  w.f64(0.5);   // aligned to 8 after the header
  w.string("ab");
  const std::vector<uint8_t>& b = w.bytes();
  ASSERT_EQ(b.size(), 4u + 1 + 3 + 4 + 8 + 4 + 3);
  EXPECT_EQ(b[0], 0x00);
  EXPECT_EQ(b[1], 0x01);  // CDR_LE
  EXPECT_EQ(static_cast<int8_t>(b[4]), -3);
  EXPECT_EQ(at<uint32_t>(b, 8), 7u);
  EXPECT_EQ(at<double>(b, 12), 0.5);
  EXPECT_EQ(at<uint32_t>(b, 20), 3u);  // with the NUL
  EXPECT_EQ(b[24], 'a');
  EXPECT_EQ(b[26], 0);
}

TEST(ViewCdr, AnOccupancyGridHasItsInfoThenItsCells) {
  Grid g;
  g.width = 2;
  g.height = 1;
  g.resolution = 0.05;
  g.origin_x = -1.0;
  g.origin_y = 2.0;
  g.data = {0, 100};
  const std::vector<uint8_t> b = occupancy_grid_cdr(g, {12, 34}, "map");
  // header: sec, nanosec, "map\0" (4 + 4 + 4 + 4 bytes after the encapsulation)
  EXPECT_EQ(at<int32_t>(b, 4), 12);
  EXPECT_EQ(at<uint32_t>(b, 8), 34u);
  EXPECT_EQ(at<uint32_t>(b, 12), 4u);
  // info: map_load_time, resolution, width, height, then the pose aligned to 8
  EXPECT_EQ(at<int32_t>(b, 20), 12);
  EXPECT_EQ(at<float>(b, 28), 0.05f);
  EXPECT_EQ(at<uint32_t>(b, 32), 2u);
  EXPECT_EQ(at<uint32_t>(b, 36), 1u);
  // (offset 40 is 36 after the header: 4 bytes of padding)
  EXPECT_EQ(at<double>(b, 44), -1.0);
  EXPECT_EQ(at<double>(b, 52), 2.0);
  EXPECT_EQ(at<double>(b, 92), 1.0);  // the orientation's w
  EXPECT_EQ(at<uint32_t>(b, 100), 2u);
  EXPECT_EQ(b.size(), 106u);
  EXPECT_EQ(static_cast<int8_t>(b[105]), 100);
}

}  // namespace
}  // namespace situated::view
