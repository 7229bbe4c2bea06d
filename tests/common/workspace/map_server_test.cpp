// map_server maps, checked cell for cell against nav2's map_io (loadMapFromFile). Expected cells
// below are worked out by hand from map_io's formulas:
//   shade = mean(R, G, B[, alpha in trinary mode if the image has alpha]) / 255
//   occ   = negate ? shade : 1 - shade
//   trinary: occ > occupied_thresh -> 100, occ < free_thresh -> 0, else -1
//   scale:   alpha < 255 -> -1, occ > occupied -> 100, occ < free -> 0,
//            else rint((occ - free) / (occupied - free) * 100)
//   raw:     v = round(shade * 255); 0 <= v <= 100 -> v, else -1
// Images are listed top row first; grid data starts at the bottom row.
#include "situated/workspace/map_server.hpp"
#include "situated/workspace/workspace.hpp"

#include "test_files.hpp"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <zlib.h>

#include <functional>
#include <vector>

namespace situated::workspace {
namespace {

using test::map_yaml;
using test::pgm_p5;
using test::TempDir;
using test::write_png;
using Cells = std::vector<std::int8_t>;

// The 3 x 2 test image: top row 0, 254, 205; bottom row 100, 128, 255.
const std::vector<int> kPixels = {0, 254, 205, 100, 128, 255};

// A PNG as bytes, whatever its header says: the signature, IHDR, one IDAT of `raw` deflated, IEND.
std::string png_bytes(std::uint32_t width, std::uint32_t height, std::uint8_t color, std::uint8_t depth,
                      const std::string& raw) {
  auto be32 = [](std::uint32_t v) {
    return std::string{static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8), static_cast<char>(v)};
  };
  auto chunk = [&](const std::string& type, const std::string& data) {
    const std::string body = type + data;
    const auto crc = static_cast<std::uint32_t>(::crc32(0L, reinterpret_cast<const Bytef*>(body.data()), static_cast<uInt>(body.size())));
    return be32(static_cast<std::uint32_t>(data.size())) + body + be32(crc);
  };
  uLongf size = compressBound(static_cast<uLong>(raw.size()));
  std::string deflated(size, '\0');
  compress(reinterpret_cast<Bytef*>(deflated.data()), &size, reinterpret_cast<const Bytef*>(raw.data()), static_cast<uLong>(raw.size()));
  deflated.resize(size);
  const std::string ihdr = be32(width) + be32(height) + std::string{static_cast<char>(depth), static_cast<char>(color), 0, 0, 0};
  return std::string("\x89PNG\r\n\x1a\n", 8) + chunk("IHDR", ihdr) + chunk("IDAT", deflated) + chunk("IEND", "");
}

geometry::OccupancyGrid load(const TempDir& dir, const std::string& image_name,
                             const std::string& image_bytes, const std::string& yaml) {
  if (!image_bytes.empty()) dir.write(image_name, image_bytes);
  return load_map_server_yaml(dir.write("map.yaml", yaml));
}

TEST(WorkspaceMapTrinary, PgmWithComment) {
  TempDir dir;
  const auto g = load(dir, "m.pgm", pgm_p5(3, 2, kPixels), map_yaml("m.pgm", "negate: 0\nmode: trinary\n"));
  EXPECT_EQ(g.width, 3);
  EXPECT_EQ(g.height, 2);
  EXPECT_DOUBLE_EQ(g.resolution, 0.05);
  EXPECT_DOUBLE_EQ(g.origin.x, -1.0);
  EXPECT_DOUBLE_EQ(g.origin.y, 2.0);
  EXPECT_DOUBLE_EQ(g.origin.theta, 0.0);
  // 100: occ .608 -> -1; 128: .498 -> -1; 255: 0 -> 0 | 0: 1 -> 100; 254: .0039 -> 0;
  // 205: .19608 (just above free_thresh .196) -> -1.
  EXPECT_EQ(g.data, (Cells{-1, -1, 0, 100, 0, -1}));
}

TEST(WorkspaceMapTrinary, NegateAndDefaultMode) {
  TempDir dir;
  // No `mode`: trinary. negate: occ = shade.
  const auto g = load(dir, "m.pgm", pgm_p5(3, 2, kPixels), map_yaml("m.pgm", "negate: 1\n"));
  // 100: .392 -> -1; 128: .502 -> -1; 255: 1 -> 100 | 0: 0 -> 0; 254: .996 -> 100; 205: .804 -> 100.
  EXPECT_EQ(g.data, (Cells{-1, -1, 100, 0, 100, 100}));
  // negate as a boolean.
  const auto b = load(dir, "", "", map_yaml("m.pgm", "negate: true\n"));
  EXPECT_EQ(b.data, g.data);
  const auto f = load(dir, "", "", map_yaml("m.pgm", "negate: false\n"));
  EXPECT_EQ(f.data, (Cells{-1, -1, 0, 100, 0, -1}));
}

TEST(WorkspaceMapTrinary, AsciiPgmWithCommentsAndOtherMaxval) {
  TempDir dir;
  const std::string p2 =
      "P2\n# a comment\n3 # width\n# another\n2\n255 # maxval\n0 254 205\n100 128 255\n";
  const auto g = load(dir, "m.pgm", p2, map_yaml("m.pgm", "negate: 0\n"));
  EXPECT_EQ(g.data, (Cells{-1, -1, 0, 100, 0, -1}));
  // maxval 15: 15 -> white (free), 0 -> black (occupied), 8 -> shade .533 occ .467 -> -1.
  const auto m = load(dir, "q.pgm", "P2 3 1 15\n15 0 8\n", map_yaml("q.pgm", "negate: 0\n"));
  EXPECT_EQ(m.data, (Cells{0, 100, -1}));
}

TEST(WorkspaceMapScale, PgmBothNegations) {
  TempDir dir;
  const std::string th = "occupied_thresh: 0.65\nfree_thresh: 0.25\n";
  // Top row 0, 255, 128; bottom row 166, 100, 191.
  const std::string img = pgm_p5(3, 2, {0, 255, 128, 166, 100, 191});
  const auto g = load(dir, "s.pgm", img, map_yaml("s.pgm", "negate: 0\nmode: scale\n", th));
  // 166: occ .34902 -> rint(24.76) = 25; 100: .60784 -> rint(89.46) = 89;
  // 191: .25098 (not < .25) -> rint(0.245) = 0 | 0: 100; 255: 0; 128: .49804 -> rint(62.01) = 62.
  EXPECT_EQ(g.data, (Cells{25, 89, 0, 100, 0, 62}));
  const auto n = load(dir, "", "", map_yaml("s.pgm", "negate: 1\nmode: scale\n", th));
  // 166: .65098 -> 100; 100: .39216 -> rint(35.54) = 36; 191: .74902 -> 100 |
  // 0: 0 -> 0; 255: 1 -> 100; 128: .50196 -> rint(62.99) = 63.
  EXPECT_EQ(n.data, (Cells{100, 36, 100, 0, 100, 63}));
}

TEST(WorkspaceMapScale, PngAlphaIsUnknown) {
  TempDir dir;
  const std::string th = "occupied_thresh: 0.65\nfree_thresh: 0.25\n";
  // Grey + alpha, one row: (0, 255) (255, 255) (128, 255) (0, 254) (255, 0).
  write_png(dir.file("a.png"), 5, 1, PNG_COLOR_TYPE_GRAY_ALPHA, 8,
            {0, 255, 255, 255, 128, 255, 0, 254, 255, 0});
  const auto g = load(dir, "", "", map_yaml("a.png", "negate: 0\nmode: scale\n", th));
  EXPECT_EQ(g.data, (Cells{100, 0, 62, -1, -1}));
}

TEST(WorkspaceMapTrinary, PngAlphaIsAveragedIn) {
  TempDir dir;
  // map_io averages alpha with R, G, B in trinary mode: shade = (3 v + a) / (4 * 255).
  // (0, 255): .25 -> occ .75 -> 100; (0, 0): 0 -> 100; (255, 0): .75 -> occ .25 -> -1;
  // (255, 255): 1 -> 0; (200, 255): .8382 -> occ .1618 -> 0; (200, 100): .6863 -> occ .3137 -> -1.
  write_png(dir.file("a.png"), 6, 1, PNG_COLOR_TYPE_GRAY_ALPHA, 8,
            {0, 255, 0, 0, 255, 0, 255, 255, 200, 255, 200, 100});
  const auto g = load(dir, "", "", map_yaml("a.png", "negate: 0\n"));
  EXPECT_EQ(g.data, (Cells{100, 100, -1, 0, 0, -1}));
}

TEST(WorkspaceMapTrinary, PngColourChannelsAreAveraged) {
  TempDir dir;
  // Top row (255,0,0) (255,255,0) (250,250,250); bottom row (10,20,30) (200,210,220) (0,255,255).
  // Means: 85 -> occ .667 -> 100; 170 -> .333 -> -1; 250 -> .0196 -> 0 |
  //        20 -> .922 -> 100; 210 -> .1765 -> 0; 170 -> -1.
  write_png(dir.file("c.png"), 3, 2, PNG_COLOR_TYPE_RGB, 8,
            {255, 0, 0, 255, 255, 0, 250, 250, 250, 10, 20, 30, 200, 210, 220, 0, 255, 255});
  const auto g = load(dir, "", "", map_yaml("c.png", "negate: 0\n"));
  EXPECT_EQ(g.data, (Cells{100, 0, -1, 100, -1, 0}));
  // RGBA, all opaque: alpha 255 joins the mean. (255,0,0,255): 127.5 -> occ .5 -> -1;
  // (0,0,0,255): 63.75 -> occ .75 -> 100.
  write_png(dir.file("d.png"), 2, 1, PNG_COLOR_TYPE_RGB_ALPHA, 8, {255, 0, 0, 255, 0, 0, 0, 255});
  const auto d = load(dir, "", "", map_yaml("d.png", "negate: 0\n"));
  EXPECT_EQ(d.data, (Cells{-1, 100}));
}

TEST(WorkspaceMapTrinary, SixteenBitPng) {
  TempDir dir;
  // 60000: shade .9155 -> occ .0845 -> 0; 1000: occ .9847 -> 100; 32768: occ .49999 -> -1.
  write_png(dir.file("w.png"), 3, 1, PNG_COLOR_TYPE_GRAY, 16, {60000, 1000, 32768});
  const auto g = load(dir, "", "", map_yaml("w.png", "negate: 0\n"));
  EXPECT_EQ(g.data, (Cells{0, 100, -1}));
}

TEST(WorkspaceMapRaw, ValuesAndNegateIgnored) {
  TempDir dir;
  // Raw: the grey value itself; 101..255 -> -1. negate does not apply (map_io uses shade).
  const std::string img = pgm_p5(3, 2, {0, 100, 101, 255, 37, 50});
  const auto g = load(dir, "r.pgm", img, map_yaml("r.pgm", "negate: 0\nmode: raw\n"));
  EXPECT_EQ(g.data, (Cells{-1, 37, 50, 0, 100, -1}));
  const auto n = load(dir, "", "", map_yaml("r.pgm", "negate: 1\nmode: raw\n"));
  EXPECT_EQ(n.data, g.data);
  // RGB raw: round(mean). (30,60,90) -> 60; (100,101,102) -> 101 -> -1; (1,1,2) -> 1.33 -> 1.
  write_png(dir.file("r.png"), 3, 1, PNG_COLOR_TYPE_RGB, 8, {30, 60, 90, 100, 101, 102, 1, 1, 2});
  const auto c = load(dir, "", "", map_yaml("r.png", "negate: 0\nmode: raw\n"));
  EXPECT_EQ(c.data, (Cells{60, -1, 1}));
}

TEST(WorkspaceMap, ImagePathsRelativeToTheYamlOrAbsolute) {
  TempDir dir;
  std::filesystem::create_directories(dir.path() / "maps" / "img");
  dir.write("maps/img/m.pgm", pgm_p5(3, 2, kPixels));
  const std::string yaml = dir.write("maps/room.yaml", map_yaml("img/m.pgm", "negate: 0\n"));
  EXPECT_EQ(load_map_server_yaml(yaml).data, (Cells{-1, -1, 0, 100, 0, -1}));
  const std::string abs = dir.write("maps/abs.yaml", map_yaml(dir.file("maps/img/m.pgm"), "negate: 0\n"));
  EXPECT_EQ(load_map_server_yaml(abs).width, 3);
  const MapServerParams p = parse_map_server_yaml(yaml);
  EXPECT_EQ(p.image, (dir.path() / "maps" / "img/m.pgm").string());
  EXPECT_EQ(p.mode, MapMode::kTrinary);
  EXPECT_FALSE(p.negate);
}

TEST(WorkspaceMap, YawAndWorkspace) {
  TempDir dir;
  dir.write("m.pgm", pgm_p5(3, 2, kPixels));
  const std::string yaml = dir.write(
      "yawed.yaml", "image: m.pgm\nresolution: 0.1\norigin: [1.5, -2, 0.5]\nnegate: 0\n"
                    "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const Workspace ws = load_workspace(yaml);
  EXPECT_EQ(ws.name, "yawed");
  EXPECT_FALSE(ws.start.has_value());
  ASSERT_TRUE(ws.world.is_grid());
  const auto& g = ws.world.grid()->grid();
  EXPECT_DOUBLE_EQ(g.origin.x, 1.5);
  EXPECT_DOUBLE_EQ(g.origin.y, -2.0);
  EXPECT_DOUBLE_EQ(g.origin.theta, 0.5);
  const nlohmann::json j = occupancy_json(ws, 0.05);
  EXPECT_EQ(j["width"], 3);
  EXPECT_EQ(j["height"], 2);
  EXPECT_DOUBLE_EQ(j["resolution"].get<double>(), 0.1);
  EXPECT_EQ(j["origin"], nlohmann::json::array({1.5, -2.0, 0.5}));
  EXPECT_EQ(j["data"], nlohmann::json::array({-1, -1, 0, 100, 0, -1}));
}

// ---------------------------------------------------------------------------------------------
// Malformed input: every error names the file and the field.

void expect_error(const std::function<void()>& f, const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "expected a WorkspaceError mentioning " << parts.front();
  } catch (const WorkspaceError& e) {
    const std::string msg = e.what();
    for (const std::string& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
  }
}

struct YamlCase {
  const char* name;
  std::string yaml;
  std::vector<std::string> parts;  // besides the YAML's path
};

TEST(WorkspaceMapErrors, YamlFields) {
  TempDir dir;
  dir.write("m.pgm", pgm_p5(3, 2, kPixels));
  const std::string ok_th = "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
  const std::string base_rest = "negate: 0\n" + ok_th;
  const std::vector<YamlCase> cases = {
      {"missing image", "image: nope.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n" + base_rest,
       {"field `image`", "nope.pgm", "does not exist"}},
      {"no image key", "resolution: 0.05\norigin: [0, 0, 0]\n" + base_rest, {"field `image`", "missing"}},
      {"empty image", "image: ''\nresolution: 0.05\norigin: [0, 0, 0]\n" + base_rest, {"field `image`"}},
      {"missing resolution", "image: m.pgm\norigin: [0, 0, 0]\n" + base_rest, {"field `resolution`", "missing"}},
      {"non-numeric resolution", "image: m.pgm\nresolution: fine\norigin: [0, 0, 0]\n" + base_rest,
       {"field `resolution`", "not a number", "fine"}},
      {"zero resolution", "image: m.pgm\nresolution: 0\norigin: [0, 0, 0]\n" + base_rest,
       {"field `resolution`", "positive"}},
      {"negative resolution", "image: m.pgm\nresolution: -0.05\norigin: [0, 0, 0]\n" + base_rest,
       {"field `resolution`", "positive", "-0.05"}},
      {"resolution list", "image: m.pgm\nresolution: [1]\norigin: [0, 0, 0]\n" + base_rest,
       {"field `resolution`"}},
      {"origin two", "image: m.pgm\nresolution: 0.05\norigin: [0, 0]\n" + base_rest,
       {"field `origin`", "3 numbers", "has 2"}},
      {"origin scalar", "image: m.pgm\nresolution: 0.05\norigin: 5\n" + base_rest, {"field `origin`", "3 numbers"}},
      {"origin text", "image: m.pgm\nresolution: 0.05\norigin: [a, 0, 0]\n" + base_rest,
       {"field `origin[0]`", "not a number"}},
      {"missing origin", "image: m.pgm\nresolution: 0.05\n" + base_rest, {"field `origin`", "missing"}},
      {"occupied above 1", "image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 1.5\nfree_thresh: 0.2\n",
       {"field `occupied_thresh`", "[0, 1]"}},
      {"free below 0", "image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: -0.1\n",
       {"field `free_thresh`", "[0, 1]"}},
      {"free above occupied", "image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.7\n",
       {"field `free_thresh`", "below occupied_thresh"}},
      {"free equals occupied", "image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.5\nfree_thresh: 0.5\n",
       {"field `free_thresh`"}},
      {"missing free", "image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\n",
       {"field `free_thresh`", "missing"}},
      {"non-numeric occupied", "image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: high\nfree_thresh: 0.2\n",
       {"field `occupied_thresh`", "not a number"}},
      {"unknown mode", "image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nmode: ternary\n" + base_rest,
       {"field `mode`", "ternary", "trinary, scale or raw"}},
      {"missing negate", "image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n" + ok_th, {"field `negate`", "missing"}},
      {"bad negate", "image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: maybe\n" + ok_th,
       {"field `negate`", "maybe"}},
      {"unreadable", "image: [m.pgm\nresolution: 0.05\n", {"unreadable YAML"}},
      {"not a mapping", "- 1\n- 2\n", {"unreadable YAML", "mapping"}},
  };
  for (const YamlCase& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string yaml = dir.write("bad.yaml", c.yaml);
    std::vector<std::string> parts = c.parts;
    parts.push_back(yaml);
    expect_error([&] { load_map_server_yaml(yaml); }, parts);
    expect_error([&] { load_workspace(yaml); }, parts);
  }
  expect_error([&] { load_map_server_yaml(dir.file("absent.yaml")); }, {dir.file("absent.yaml"), "cannot open"});
}

struct ImageCase {
  const char* name;
  std::string bytes;
  std::vector<std::string> parts;  // besides the image's path
};

TEST(WorkspaceMapErrors, ImageData) {
  TempDir dir;
  const std::vector<ImageCase> cases = {
      {"bad width", "P5\n3x 2\n255\n......", {"bad PGM header", "field `width`", "3x"}},
      {"missing height", "P5\n3 ", {"bad PGM header", "field `height`", "missing"}},
      {"text height", "P5\n# c\n3 two\n255\n", {"bad PGM header", "field `height`", "two"}},
      {"zero width", "P5\n0 2\n255\n", {"bad PGM header", "field `width`", "1.."}},
      {"maxval 0", "P5\n3 2\n0\n", {"bad PGM header", "field `maxval`"}},
      {"maxval too big", "P5\n3 2\n70000\n", {"bad PGM header", "field `maxval`"}},
      {"truncated P5", "P5\n3 2\n255\n\x01\x02\x03", {"truncated pixel data", "6 bytes", "has 3"}},
      {"truncated P2", "P2\n3 2\n255\n1 2 3 4\n", {"truncated pixel data", "6 samples", "has 4"}},
      // The header alone claims 1.8 G pixels: named as truncated, with no allocation of that size.
      {"P2 header too big for its data", "P2\n36 50999999\n15\n7 1\n", {"truncated pixel data", "1835999964 samples", "has 2"}},
      {"P5 header too big for its data", "P5\n46340 46340\n255\n\x01", {"truncated pixel data", "has 1"}},
      {"P2 over maxval", "P2\n2 1\n15\n1 16\n", {"exceeds maxval"}},
      {"P2 junk", "P2\n2 1\n255\n1 x\n", {"not a number"}},
      {"not an image", "GIF89a....", {"unsupported image format"}},
      {"empty", "", {"empty image file"}},
      {"truncated PNG", std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16), {"bad PNG"}},
  };
  for (const ImageCase& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string image = dir.write("bad.pgm", c.bytes);
    const std::string yaml = dir.write("m.yaml", map_yaml("bad.pgm", "negate: 0\n"));
    std::vector<std::string> parts = c.parts;
    parts.push_back(image);
    expect_error([&] { load_map_server_yaml(yaml); }, parts);
  }
  // A PNG cut short in its pixel data.
  write_png(dir.file("full.png"), 64, 64, PNG_COLOR_TYPE_GRAY, 8, std::vector<std::uint16_t>(64 * 64, 7));
  std::ifstream in(dir.file("full.png"), std::ios::binary);
  std::string png((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string cut = dir.write("cut.png", png.substr(0, png.size() / 2));
  const std::string yaml = dir.write("c.yaml", map_yaml("cut.png", "negate: 0\n"));
  expect_error([&] { load_map_server_yaml(yaml); }, {cut, "bad PNG"});

  // A header claiming 30000 x 30000 RGBA pixels over 16 bytes of data: refused before its
  // 3.6 GB raster is allocated.
  const std::string bomb = dir.write("bomb.png", png_bytes(30000, 30000, 6, 8, std::string(16, '\0')));
  const std::string bomb_yaml = dir.write("b.yaml", map_yaml("bomb.png", "negate: 0\n"));
  expect_error([&] { load_map_server_yaml(bomb_yaml); }, {bomb, "bad PNG", "30000 x 30000 pixels need more data than a file of"});
  // The same shape at a size its data does hold is read (the bound refuses no real image).
  const std::string small = dir.write("small.png", png_bytes(2, 1, 0, 8, std::string("\0\x10\xf0", 3)));
  EXPECT_EQ(read_map_image(small).samples.size(), 2u);
}

}  // namespace
}  // namespace situated::workspace
