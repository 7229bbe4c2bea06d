#include "situated/workspace/map_server.hpp"

#include "situated/workspace/error.hpp"

#include <png.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

namespace situated::workspace {
namespace {

namespace fs = std::filesystem;

// GraphicsMagick's 16-bit quantum: MaxRGB, the value of a full channel (and of opaque alpha).
constexpr double kMaxQuantum = 65535.0;
// An 8-bit sample v becomes the quantum v * 257 (0xFF -> 0xFFFF).
constexpr std::uint32_t kQuantumPer8Bit = 257;
// Largest image accepted, pixels: nav_msgs/OccupancyGrid indexes data with int32.
constexpr std::uint64_t kMaxPixels = 2147483647;

std::string in_quotes(const std::string& s) { return "'" + s + "'"; }

WorkspaceError field_error(const std::string& file, const std::string& field, const std::string& what) {
  return WorkspaceError(file + ": field `" + field + "`: " + what);
}

std::string describe(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// ---------------------------------------------------------------------------------------------
// YAML

const YAML::Node required(const YAML::Node& doc, const std::string& file, const std::string& key) {
  const YAML::Node n = doc[key];
  if (!n.IsDefined()) throw field_error(file, key, "missing (required by map_server)");
  if (n.IsNull()) throw field_error(file, key, "has no value");
  return n;
}

double scalar_double(const YAML::Node& n, const std::string& file, const std::string& field) {
  if (!n.IsScalar()) throw field_error(file, field, "expected a number");
  double v = 0.0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    throw field_error(file, field, "not a number: " + in_quotes(n.Scalar()));
  }
  if (!std::isfinite(v)) throw field_error(file, field, "not a finite number: " + in_quotes(n.Scalar()));
  return v;
}

double required_double(const YAML::Node& doc, const std::string& file, const std::string& key) {
  return scalar_double(required(doc, file, key), file, key);
}

// ---------------------------------------------------------------------------------------------
// PGM / PPM

std::vector<unsigned char> read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw WorkspaceError(path + ": cannot open the image file");
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw WorkspaceError(path + ": error reading the image file");
  return bytes;
}

bool is_space(unsigned char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f'; }

class PnmReader {
 public:
  PnmReader(const std::string& path, const std::vector<unsigned char>& bytes, const char* kind)
      : path_(path), bytes_(bytes), kind_(kind) {}

  // Skip whitespace and '#' comments (to the end of the line).
  void skip_space_and_comments() {
    while (pos_ < bytes_.size()) {
      if (is_space(bytes_[pos_])) {
        ++pos_;
      } else if (bytes_[pos_] == '#') {
        while (pos_ < bytes_.size() && bytes_[pos_] != '\n' && bytes_[pos_] != '\r') ++pos_;
      } else {
        break;
      }
    }
  }

  // The next header integer, in [lo, hi].
  std::uint32_t header_uint(const char* field, std::uint32_t lo, std::uint32_t hi) {
    skip_space_and_comments();
    const std::size_t start = pos_;
    std::uint64_t v = 0;
    while (pos_ < bytes_.size() && bytes_[pos_] >= '0' && bytes_[pos_] <= '9') {
      v = v * 10 + static_cast<std::uint64_t>(bytes_[pos_] - '0');
      if (v > 0xFFFFFFFFull) break;
      ++pos_;
    }
    const bool ended = pos_ >= bytes_.size() || is_space(bytes_[pos_]) || bytes_[pos_] == '#';
    if (pos_ == start || !ended) {
      std::string got;
      for (std::size_t k = start; k < bytes_.size() && k < start + 12 && !is_space(bytes_[k]); ++k) {
        got += static_cast<char>(bytes_[k]);
      }
      throw header_error(field, pos_ >= bytes_.size() && pos_ == start
                                    ? std::string("missing (file ends in the header)")
                                    : "expected an integer, got " + in_quotes(got));
    }
    if (v < lo || v > hi) {
      throw header_error(field, "must be in " + std::to_string(lo) + ".." + std::to_string(hi) +
                                    ", got " + std::to_string(v));
    }
    return static_cast<std::uint32_t>(v);
  }

  WorkspaceError header_error(const std::string& field, const std::string& what) const {
    return WorkspaceError(path_ + ": bad " + kind_ + " header: field `" + field + "`: " + what);
  }

  std::size_t pos_ = 0;

 private:
  const std::string& path_;
  const std::vector<unsigned char>& bytes_;
  const char* kind_;
};

MapImage read_pnm(const std::string& path, const std::vector<unsigned char>& bytes) {
  const char type = static_cast<char>(bytes[1]);
  const bool binary = type == '5' || type == '6';
  const int channels = (type == '3' || type == '6') ? 3 : 1;
  PnmReader r(path, bytes, channels == 1 ? "PGM" : "PPM");
  r.pos_ = 2;
  MapImage img;
  img.width = static_cast<int>(r.header_uint("width", 1, 0x7FFFFFFF));
  img.height = static_cast<int>(r.header_uint("height", 1, 0x7FFFFFFF));
  const std::uint32_t maxval = r.header_uint("maxval", 1, 65535);
  const std::uint64_t pixels = static_cast<std::uint64_t>(img.width) * static_cast<std::uint64_t>(img.height);
  if (pixels > kMaxPixels) throw r.header_error("width", "image too large");
  img.channels = channels;
  img.has_alpha = false;
  const std::size_t count = static_cast<std::size_t>(pixels) * static_cast<std::size_t>(channels);

  // Samples scale to the quantum as GraphicsMagick's PNM reader does: round(v * MaxRGB / maxval).
  auto to_quantum = [maxval](std::uint32_t v) {
    if (maxval == 255) return static_cast<std::uint16_t>(v * kQuantumPer8Bit);
    return static_cast<std::uint16_t>(std::floor(static_cast<double>(v) * kMaxQuantum / maxval + 0.5));
  };

  if (binary) {
    // Exactly one whitespace byte separates maxval from the raster.
    if (r.pos_ >= bytes.size() || !is_space(bytes[r.pos_])) {
      throw r.header_error("maxval", "must be followed by one whitespace byte");
    }
    ++r.pos_;
    const std::size_t bytes_per_sample = maxval < 256 ? 1 : 2;
    const std::size_t need = count * bytes_per_sample;
    const std::size_t have = bytes.size() - r.pos_;
    if (have < need) {
      throw WorkspaceError(path + ": truncated pixel data: " + std::to_string(img.width) + " x " +
                           std::to_string(img.height) + " needs " + std::to_string(need) +
                           " bytes after the header, the file has " + std::to_string(have));
    }
    img.samples.resize(count);  // only now: the header's size is backed by the file's bytes
    const unsigned char* p = bytes.data() + r.pos_;
    for (std::size_t k = 0; k < count; ++k) {
      std::uint32_t v = bytes_per_sample == 1 ? p[k] : (static_cast<std::uint32_t>(p[2 * k]) << 8) | p[2 * k + 1];
      if (v > maxval) {
        throw WorkspaceError(path + ": pixel data: sample " + std::to_string(v) +
                             " exceeds maxval " + std::to_string(maxval));
      }
      img.samples[k] = to_quantum(v);
    }
    return img;
  }
  // ASCII raster: whitespace-separated decimal samples, at least two bytes each but the last, so
  // memory grows with the samples the file really has, not with what its header claims.
  img.samples.reserve(std::min(count, (bytes.size() - r.pos_) / 2 + 1));
  for (std::size_t k = 0; k < count; ++k) {
    r.skip_space_and_comments();
    if (r.pos_ >= bytes.size()) {
      throw WorkspaceError(path + ": truncated pixel data: " + std::to_string(img.width) + " x " +
                           std::to_string(img.height) + " needs " + std::to_string(count) +
                           " samples, the file has " + std::to_string(k));
    }
    std::uint64_t v = 0;
    const std::size_t start = r.pos_;
    while (r.pos_ < bytes.size() && bytes[r.pos_] >= '0' && bytes[r.pos_] <= '9' && v <= 65535) {
      v = v * 10 + static_cast<std::uint64_t>(bytes[r.pos_++] - '0');
    }
    if (r.pos_ == start || (r.pos_ < bytes.size() && !is_space(bytes[r.pos_]) && bytes[r.pos_] != '#')) {
      throw WorkspaceError(path + ": pixel data: sample " + std::to_string(k) + " is not a number");
    }
    if (v > maxval) {
      throw WorkspaceError(path + ": pixel data: sample " + std::to_string(v) + " exceeds maxval " +
                           std::to_string(maxval));
    }
    img.samples.push_back(to_quantum(static_cast<std::uint32_t>(v)));
  }
  return img;
}

// ---------------------------------------------------------------------------------------------
// PNG (libpng; errors come back through setjmp, so the functions that can longjmp hold no C++
// objects with destructors).

struct PngSource {
  const std::vector<unsigned char>* bytes = nullptr;
  std::size_t pos = 0;
};

struct PngState {
  png_structp png = nullptr;
  png_infop info = nullptr;
  char message[256] = {0};
  PngSource source;
  ~PngState() { png_destroy_read_struct(&png, info != nullptr ? &info : nullptr, nullptr); }
};

void png_on_error(png_structp png, png_const_charp msg) {
  PngState* s = static_cast<PngState*>(png_get_error_ptr(png));
  std::snprintf(s->message, sizeof s->message, "%s", msg);
  png_longjmp(png, 1);
}

void png_on_warning(png_structp, png_const_charp) {}

void png_read_from_memory(png_structp png, png_bytep out, png_size_t n) {
  PngState* s = static_cast<PngState*>(png_get_io_ptr(png));
  const std::vector<unsigned char>& b = *s->source.bytes;
  if (b.size() - s->source.pos < n) png_error(png, "truncated pixel data (file ends early)");
  std::copy(b.begin() + static_cast<std::ptrdiff_t>(s->source.pos),
            b.begin() + static_cast<std::ptrdiff_t>(s->source.pos + n), out);
  s->source.pos += n;
}

struct PngHeader {
  png_uint_32 width = 0;
  png_uint_32 height = 0;
  std::size_t file_row_bytes = 0;  // a row as the file holds it (before the expansions below)
  int channels = 0;
  int bit_depth = 0;
  bool alpha = false;
};

// Read the header and set up expansion to 8/16-bit grey, grey + alpha, RGB or RGBA.
bool png_read_header(PngState& s, PngHeader& h) {
  if (setjmp(png_jmpbuf(s.png))) return false;
  png_set_read_fn(s.png, &s, png_read_from_memory);
  png_read_info(s.png, s.info);
  h.file_row_bytes = png_get_rowbytes(s.png, s.info);
  const int color = png_get_color_type(s.png, s.info);
  const int depth = png_get_bit_depth(s.png, s.info);
  if (color == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(s.png);
  if (color == PNG_COLOR_TYPE_GRAY && depth < 8) png_set_expand_gray_1_2_4_to_8(s.png);
  if (png_get_valid(s.png, s.info, PNG_INFO_tRNS) != 0) png_set_tRNS_to_alpha(s.png);
  png_set_interlace_handling(s.png);
  png_read_update_info(s.png, s.info);
  h.width = png_get_image_width(s.png, s.info);
  h.height = png_get_image_height(s.png, s.info);
  h.channels = png_get_channels(s.png, s.info);
  h.bit_depth = png_get_bit_depth(s.png, s.info);
  const int out_color = png_get_color_type(s.png, s.info);
  h.alpha = (out_color & PNG_COLOR_MASK_ALPHA) != 0;
  return true;
}

bool png_read_pixels(PngState& s, png_bytepp rows) {
  if (setjmp(png_jmpbuf(s.png))) return false;
  png_read_image(s.png, rows);
  png_read_end(s.png, nullptr);
  return true;
}

MapImage read_png(const std::string& path, const std::vector<unsigned char>& bytes) {
  PngState s;
  s.source.bytes = &bytes;
  s.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &s, png_on_error, png_on_warning);
  if (s.png == nullptr) throw WorkspaceError(path + ": cannot initialise libpng");
  s.info = png_create_info_struct(s.png);
  if (s.info == nullptr) throw WorkspaceError(path + ": cannot initialise libpng");
  PngHeader h;
  if (!png_read_header(s, h)) throw WorkspaceError(path + ": bad PNG: " + s.message);
  if (static_cast<std::uint64_t>(h.width) * h.height > kMaxPixels) {
    throw WorkspaceError(path + ": bad PNG: image too large");
  }
  // Deflate expands at most about 1032:1: a header whose rows the file's bytes cannot hold is
  // refused before the raster is allocated.
  constexpr std::uint64_t kMaxInflation = 1100;
  if (static_cast<std::uint64_t>(h.file_row_bytes) * h.height > kMaxInflation * bytes.size()) {
    throw WorkspaceError(path + ": bad PNG: " + std::to_string(h.width) + " x " + std::to_string(h.height) +
                         " pixels need more data than a file of " + std::to_string(bytes.size()) + " bytes holds");
  }
  const std::size_t bytes_per_sample = h.bit_depth == 16 ? 2 : 1;
  const std::size_t row_bytes = static_cast<std::size_t>(h.width) * static_cast<std::size_t>(h.channels) * bytes_per_sample;
  std::vector<unsigned char> raster(row_bytes * h.height);
  std::vector<png_bytep> rows(h.height);
  for (png_uint_32 y = 0; y < h.height; ++y) rows[y] = raster.data() + y * row_bytes;
  if (!png_read_pixels(s, rows.data())) throw WorkspaceError(path + ": bad PNG: " + s.message);

  MapImage img;
  img.width = static_cast<int>(h.width);
  img.height = static_cast<int>(h.height);
  img.channels = h.channels;
  img.has_alpha = h.alpha;
  const std::size_t count = static_cast<std::size_t>(h.width) * h.height * static_cast<std::size_t>(h.channels);
  img.samples.resize(count);
  for (std::size_t k = 0; k < count; ++k) {
    img.samples[k] = bytes_per_sample == 1
                         ? static_cast<std::uint16_t>(raster[k] * kQuantumPer8Bit)
                         : static_cast<std::uint16_t>((raster[2 * k] << 8) | raster[2 * k + 1]);
  }
  return img;
}

}  // namespace

MapServerParams parse_map_server_yaml(const std::string& yaml_path) {
  YAML::Node doc;
  try {
    doc = YAML::LoadFile(yaml_path);
  } catch (const YAML::BadFile&) {
    throw WorkspaceError(yaml_path + ": cannot open the file");
  } catch (const YAML::Exception& e) {
    throw WorkspaceError(yaml_path + ": unreadable YAML: " + e.what());
  }
  if (!doc.IsMap()) throw WorkspaceError(yaml_path + ": unreadable YAML: expected a mapping of keys");
  MapServerParams p;

  // image: relative paths are relative to the YAML's directory.
  const YAML::Node image = required(doc, yaml_path, "image");
  if (!image.IsScalar() || image.Scalar().empty()) throw field_error(yaml_path, "image", "expected a file name");
  fs::path image_path(image.Scalar());
  if (!image_path.is_absolute()) image_path = fs::path(yaml_path).parent_path() / image_path;
  p.image = image_path.string();
  std::error_code ec;
  if (!fs::is_regular_file(image_path, ec)) {
    throw field_error(yaml_path, "image", "image file " + in_quotes(p.image) + " does not exist");
  }

  p.resolution = required_double(doc, yaml_path, "resolution");
  if (!(p.resolution > 0.0)) throw field_error(yaml_path, "resolution", "must be positive, got " + describe(p.resolution));

  // origin: [x, y, yaw].
  const YAML::Node origin = required(doc, yaml_path, "origin");
  if (!origin.IsSequence() || origin.size() != 3) {
    throw field_error(yaml_path, "origin", "must be a list of 3 numbers [x, y, yaw]" +
                                               (origin.IsSequence() ? ", has " + std::to_string(origin.size()) : std::string()));
  }
  p.origin.x = scalar_double(origin[0], yaml_path, "origin[0]");
  p.origin.y = scalar_double(origin[1], yaml_path, "origin[1]");
  p.origin.theta = scalar_double(origin[2], yaml_path, "origin[2]");

  p.occupied_thresh = required_double(doc, yaml_path, "occupied_thresh");
  p.free_thresh = required_double(doc, yaml_path, "free_thresh");
  if (p.occupied_thresh < 0.0 || p.occupied_thresh > 1.0) {
    throw field_error(yaml_path, "occupied_thresh", "must be in [0, 1], got " + describe(p.occupied_thresh));
  }
  if (p.free_thresh < 0.0 || p.free_thresh > 1.0) {
    throw field_error(yaml_path, "free_thresh", "must be in [0, 1], got " + describe(p.free_thresh));
  }
  if (!(p.free_thresh < p.occupied_thresh)) {
    throw field_error(yaml_path, "free_thresh", "must be below occupied_thresh (" + describe(p.free_thresh) +
                                                    " >= " + describe(p.occupied_thresh) + ")");
  }

  // mode: optional, trinary by default.
  const YAML::Node mode = doc["mode"];
  if (mode.IsDefined() && !mode.IsNull()) {
    const std::string m = mode.IsScalar() ? mode.Scalar() : std::string("<not a string>");
    if (m == "trinary") p.mode = MapMode::kTrinary;
    else if (m == "scale") p.mode = MapMode::kScale;
    else if (m == "raw") p.mode = MapMode::kRaw;
    else throw field_error(yaml_path, "mode", "unknown mode " + in_quotes(m) + " (trinary, scale or raw)");
  }

  // negate: an integer (non-zero = true) or a boolean, as map_io reads it.
  const YAML::Node negate = required(doc, yaml_path, "negate");
  try {
    p.negate = negate.as<int>() != 0;
  } catch (const YAML::Exception&) {
    try {
      p.negate = negate.as<bool>();
    } catch (const YAML::Exception&) {
      throw field_error(yaml_path, "negate", "expected 0, 1, true or false, got " +
                                                 in_quotes(negate.IsScalar() ? negate.Scalar() : "<not a scalar>"));
    }
  }
  return p;
}

MapImage read_map_image(const std::string& image_path) {
  const std::vector<unsigned char> bytes = read_file(image_path);
  static constexpr unsigned char kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (bytes.size() >= 8 && std::equal(kPngSignature, kPngSignature + 8, bytes.begin())) {
    return read_png(image_path, bytes);
  }
  if (bytes.size() >= 2 && bytes[0] == 'P' &&
      (bytes[1] == '2' || bytes[1] == '5' || bytes[1] == '3' || bytes[1] == '6')) {
    return read_pnm(image_path, bytes);
  }
  if (bytes.empty()) throw WorkspaceError(image_path + ": empty image file");
  throw WorkspaceError(image_path + ": unsupported image format (expected PGM P2/P5, PPM P3/P6 or PNG)");
}

geometry::OccupancyGrid image_to_grid(const MapImage& image, const MapServerParams& params) {
  if (!(params.resolution > 0.0) || !(params.free_thresh < params.occupied_thresh)) {
    throw WorkspaceError(params.image + ": bad map parameters");
  }
  const std::size_t w = static_cast<std::size_t>(image.width);
  const std::size_t h = static_cast<std::size_t>(image.height);
  const std::size_t nc = static_cast<std::size_t>(image.channels);
  if (image.samples.size() != w * h * nc || nc < 1 || nc > 4) {
    throw WorkspaceError(params.image + ": image samples do not match its size");
  }
  geometry::OccupancyGrid grid;
  grid.width = image.width;
  grid.height = image.height;
  grid.resolution = params.resolution;
  grid.origin = params.origin;
  grid.data.resize(w * h);
  const bool colour = nc >= 3;
  const double free_th = params.free_thresh;
  const double occ_th = params.occupied_thresh;
  for (std::size_t y = 0; y < h; ++y) {
    for (std::size_t x = 0; x < w; ++x) {
      const std::uint16_t* px = &image.samples[(y * w + x) * nc];
      const double r = px[0];
      const double g = colour ? px[1] : px[0];
      const double b = colour ? px[2] : px[0];
      const double alpha = image.has_alpha ? px[nc - 1] : kMaxQuantum;
      // shade: mean of R, G, B (and, in trinary mode with an alpha channel, alpha) over MaxRGB.
      double sum = r + g + b;
      double n = 3.0;
      if (params.mode == MapMode::kTrinary && image.has_alpha) {
        sum += alpha;
        n = 4.0;
      }
      const double shade = (sum / n) / kMaxQuantum;
      // occ: how occupied, 0..1; negate swaps dark and light.
      const double occ = params.negate ? shade : 1.0 - shade;
      std::int8_t cell = geometry::kCellUnknown;
      switch (params.mode) {
        case MapMode::kTrinary:
          if (occ_th < occ) cell = geometry::kCellOccupied;
          else if (occ < free_th) cell = geometry::kCellFree;
          else cell = geometry::kCellUnknown;
          break;
        case MapMode::kScale:
          // Any transparency is unknown; in between the thresholds scaled to 0..100.
          if (alpha != kMaxQuantum) cell = geometry::kCellUnknown;
          else if (occ_th < occ) cell = geometry::kCellOccupied;
          else if (occ < free_th) cell = geometry::kCellFree;
          else cell = static_cast<std::int8_t>(std::rint((occ - free_th) / (occ_th - free_th) * 100.0));
          break;
        case MapMode::kRaw: {
          // The 0..255 value itself; values above 100 are unknown.
          const double value = std::round(shade * 255.0);
          cell = (value >= 0.0 && value <= 100.0) ? static_cast<std::int8_t>(value) : geometry::kCellUnknown;
          break;
        }
      }
      grid.data[w * (h - y - 1) + x] = cell;
    }
  }
  return grid;
}

geometry::OccupancyGrid load_map_server_yaml(const std::string& yaml_path) {
  const MapServerParams params = parse_map_server_yaml(yaml_path);
  const MapImage image = read_map_image(params.image);
  return image_to_grid(image, params);
}

}  // namespace situated::workspace
