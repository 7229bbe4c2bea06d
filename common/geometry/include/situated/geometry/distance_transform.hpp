// Exact Euclidean distance transform of a binary image (Felzenszwalb and Huttenlocher,
// "Distance Transforms of Sampled Functions", Theory of Computing 8, 2012).
#pragma once

#include <cstdint>
#include <vector>

namespace situated::geometry {

// For every cell of a width x height row-major image: the squared distance, in cells, from its
// centre to the centre of the nearest cell whose `sites` value is non-zero. Cells with no site
// anywhere in the image get +infinity. O(width * height).
std::vector<double> squared_distance_transform(const std::vector<std::uint8_t>& sites, int width,
                                               int height);

}  // namespace situated::geometry
