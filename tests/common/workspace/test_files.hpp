// Temporary files for the workspace tests.
#pragma once

#include <png.h>

#include "temp_dir.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace situated::workspace::test {

using TempDir = situated::test::TempDir;

// A binary PGM (P5, maxval 255) with a comment line in the header.
inline std::string pgm_p5(int width, int height, const std::vector<int>& pixels) {
  std::string s = "P5\n# CREATOR: situated test\n" + std::to_string(width) + " " +
                  std::to_string(height) + "\n255\n";
  for (int v : pixels) s.push_back(static_cast<char>(static_cast<unsigned char>(v)));
  return s;
}

// A map_server YAML.
inline std::string map_yaml(const std::string& image, const std::string& extra,
                            const std::string& thresholds = "occupied_thresh: 0.65\nfree_thresh: 0.196\n") {
  return "image: " + image + "\nresolution: 0.05\norigin: [-1.0, 2.0, 0.0]\n" + thresholds + extra;
}

// A PNG; color_type one of PNG_COLOR_TYPE_{GRAY, GRAY_ALPHA, RGB, RGB_ALPHA}; samples top row
// first, channels interleaved, each 8 or 16 bits per bit_depth.
inline void write_png(const std::string& path, int width, int height, int color_type,
                      int bit_depth, const std::vector<std::uint16_t>& samples) {
  FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
    FAIL() << "libpng write error";
  }
  png_init_io(png, f);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height),
               bit_depth, color_type, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  const int channels = color_type == PNG_COLOR_TYPE_GRAY ? 1
                       : color_type == PNG_COLOR_TYPE_GRAY_ALPHA ? 2
                       : color_type == PNG_COLOR_TYPE_RGB ? 3 : 4;
  const std::size_t per_row = static_cast<std::size_t>(width * channels);
  std::vector<unsigned char> row(per_row * (bit_depth == 16 ? 2 : 1));
  for (int y = 0; y < height; ++y) {
    for (std::size_t k = 0; k < per_row; ++k) {
      const std::uint16_t v = samples[static_cast<std::size_t>(y) * per_row + k];
      if (bit_depth == 16) {
        row[2 * k] = static_cast<unsigned char>(v >> 8);
        row[2 * k + 1] = static_cast<unsigned char>(v & 0xFF);
      } else {
        row[k] = static_cast<unsigned char>(v);
      }
    }
    png_write_row(png, row.data());
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(f);
}

}  // namespace situated::workspace::test
