// `situated map generate` and `situated map wander-check`: files that load, bad options named.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

#include "mapgen_test_support.hpp"
#include "situated/mapgen/map_files.hpp"
#include "situated/mapgen/mapgen.hpp"
#include "situated/workspace/workspace.hpp"

namespace situated::mapgen {
namespace {

namespace fs = std::filesystem;

struct CliRun {
  int status = -1;
  std::string output;  // stdout and stderr
};

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

CliRun run_cli(const std::string& args) {
  const fs::path out = fs::temp_directory_path() / ("mapgen_cli_" + std::to_string(::getpid()) + ".txt");
  const std::string cmd = std::string(SITUATED_BIN_DIR) + "/situated " + args + " > " + out.string() + " 2>&1";
  CliRun r;
  const int rc = std::system(cmd.c_str());
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  r.output = read_all(out);
  fs::remove(out);
  return r;
}

bool mentions(const CliRun& r, const std::string& s) { return r.output.find(s) != std::string::npos; }

TEST(mapgen_cli, GenerateHelp) {
  const CliRun help = run_cli("map generate --help");
  EXPECT_EQ(help.status, 0) << help.output;
  for (const char* option : {"--seed", "--size", "--count", "--out", "--png"}) EXPECT_TRUE(mentions(help, option)) << option;
}

TEST(mapgen_cli, GenerateWritesLoadableFilesOfTheLibrary) {
  const test::TempDir dir;
  const CliRun r = run_cli("map generate --seed 41 --count 2 --size medium --png --out " + (dir.path() / "maps").string());
  ASSERT_EQ(r.status, 0) << r.output;
  for (uint64_t seed : {41u, 42u}) {
    const fs::path yaml = dir.path() / "maps" / ("gen-" + std::to_string(seed) + ".yaml");
    ASSERT_TRUE(fs::exists(yaml)) << r.output;
    const workspace::Workspace ws = workspace::load_workspace(yaml.string());
    ASSERT_TRUE(ws.world.is_grid());
    // The very map the library makes of that seed and size.
    const GeneratedMap m = generate_map(mapgen_config(MapSize::kMedium), seed);
    EXPECT_EQ(ws.world.grid()->grid().data, m.grid.data);
    EXPECT_EQ(read_all(yaml), map_yaml(m, "gen-" + std::to_string(seed) + ".pgm"));
    const std::string png = read_all(dir.path() / "maps" / ("gen-" + std::to_string(seed) + ".png"));
    EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    EXPECT_TRUE(mentions(r, yaml.string()));
  }
  EXPECT_FALSE(fs::exists(dir.path() / "maps" / "gen-43.yaml"));
}

TEST(mapgen_cli, GenerateNamesBadOptions) {
  const test::TempDir dir;
  const std::string out = " --out " + dir.path().string();
  const CliRun size = run_cli("map generate --seed 1 --size huge" + out);
  EXPECT_NE(size.status, 0);
  EXPECT_TRUE(mentions(size, "--size")) << size.output;
  for (const char* seed : {"abc", "-3", "1.5", "010", "18446744073709551616"}) {
    const CliRun bad = run_cli(std::string("map generate --seed ") + seed + out);
    EXPECT_NE(bad.status, 0) << seed;
    EXPECT_TRUE(mentions(bad, "--seed")) << seed << ": " << bad.output;
  }
  const CliRun count = run_cli("map generate --seed 1 --count 0" + out);
  EXPECT_NE(count.status, 0);
  EXPECT_TRUE(mentions(count, "--count")) << count.output;
  const CliRun overflow = run_cli("map generate --seed 18446744073709551615 --count 2" + out);
  EXPECT_NE(overflow.status, 0);
  EXPECT_TRUE(mentions(overflow, "--count")) << overflow.output;
  // --out naming a file, not a directory.
  std::ofstream(dir.path() / "file") << "x";
  const CliRun file = run_cli("map generate --seed 1 --out " + (dir.path() / "file").string());
  EXPECT_NE(file.status, 0);
  EXPECT_TRUE(mentions(file, "--out")) << file.output;
  const CliRun missing = run_cli("map generate --seed 1");
  EXPECT_NE(missing.status, 0);
  EXPECT_TRUE(mentions(missing, "--out")) << missing.output;
  EXPECT_EQ(read_all(dir.path() / "file"), "x");
  EXPECT_FALSE(fs::exists(dir.path() / "gen-1.yaml"));
}

TEST(mapgen_cli, WanderCheckReportsEveryMapAndATotal) {
  const CliRun help = run_cli("map wander-check --help");
  EXPECT_EQ(help.status, 0) << help.output;
  for (const char* option : {"--maps", "--events", "--seed", "--size", "--max-scans", "--set"}) EXPECT_TRUE(mentions(help, option)) << option;
  const CliRun r = run_cli("map wander-check --maps 2 --events 10 --seed 3");
  EXPECT_TRUE(mentions(r, "seed 3 (")) << r.output;
  EXPECT_TRUE(mentions(r, "seed 4 (")) << r.output;
  EXPECT_TRUE(mentions(r, "total: 2 maps, ")) << r.output;
  // Exit 0 exactly when no map had a collision or a stuck run.
  const bool clean = mentions(r, " 0 collisions on 0 maps, 0 maps stuck");
  EXPECT_EQ(r.status, clean ? 0 : 1) << r.output;
  const CliRun bad = run_cli("map wander-check --maps 0");
  EXPECT_NE(bad.status, 0);
  EXPECT_TRUE(mentions(bad, "--maps")) << bad.output;
  const CliRun bad_set = run_cli("map wander-check --maps 1 --events 1 --set branch_detector.no_such_parameter=1");
  EXPECT_NE(bad_set.status, 0);
  EXPECT_TRUE(mentions(bad_set, "no_such_parameter")) << bad_set.output;
}

}  // namespace
}  // namespace situated::mapgen
