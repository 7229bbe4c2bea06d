// docs/services/<service>.md lists every parameter the service declares, with its default.
// Regenerate with tools/scripts/gen-service-docs.sh.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

namespace {
std::string run(const std::string& cmd) {
  std::array<char, 4096> buf{};
  std::string out;
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  if (!pipe) return out;
  while (fgets(buf.data(), static_cast<int>(buf.size()), pipe.get())) out += buf.data();
  return out;
}
}  // namespace

class ServiceDocs : public ::testing::TestWithParam<std::string> {};

TEST_P(ServiceDocs, ListEveryParameterWithItsDefault) {
  const std::string svc = GetParam();
  const std::string config = run(std::string(SITUATED_BIN_DIR) + "/" + svc + " --print-config");
  ASSERT_FALSE(config.empty()) << svc << " --print-config printed nothing";
  std::ifstream in(std::string(SITUATED_SOURCE_DIR) + "/docs/services/" + svc + ".md");
  ASSERT_TRUE(in) << "no docs/services/" << svc << ".md";
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::istringstream lines(config);
  std::string line;
  int n = 0;
  while (std::getline(lines, line)) {
    const auto colon = line.find(": ");
    const auto hash = line.find("  # ");
    ASSERT_NE(colon, std::string::npos) << line;
    const std::string name = line.substr(0, colon);
    const std::string value = line.substr(colon + 2, hash - colon - 2);
    EXPECT_NE(doc.find("| `" + name + "` | `" + value + "` |"), std::string::npos)
        << "docs/services/" << svc << ".md lacks `" << name << "` = " << value
        << " (run tools/scripts/gen-service-docs.sh)";
    ++n;
  }
  EXPECT_GT(n, 3);
}

INSTANTIATE_TEST_SUITE_P(All, ServiceDocs, ::testing::Values("world_simulator", "sensor_driver", "branch_detector", "kohonen_encoder", "model_trainer", "situator", "chaotic_planner"));
