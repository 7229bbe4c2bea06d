#include "temp_dir.hpp"
#include "situated/service/params.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace svc = situated::service;

namespace {
struct Cfg {
  double radius = 0.18;
  int beams = 24;
  bool adam = false;
  std::string workspace = "paper-room";
};
void declare(svc::Params& p, Cfg& c) {
  p.add("robot.radius", &c.radius, "m, radius");
  p.add("beams", &c.beams, "beams");
  p.add("train.adam", &c.adam, "Adam");
  p.add("workspace", &c.workspace, "name");
}
std::string write(const std::string& name, const std::string& text) {
  const auto path = situated::test::scratch_file("situated_params_test_" + name);
  std::ofstream(path) << text;
  return path.string();
}
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const svc::ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Params, SetFromTextNamesWhereAndParameter) {
  Cfg c;
  svc::Params p;
  declare(p, c);
  p.set("robot.radius", "0.25", "--set x");
  p.set("train.adam", "true", "--set y");
  EXPECT_DOUBLE_EQ(c.radius, 0.25);
  EXPECT_TRUE(c.adam);
  const std::string unknown = error_of([&] { p.set("robot.radios", "1", "--set z"); });
  EXPECT_NE(unknown.find("--set z"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("robot.radios"), std::string::npos) << unknown;
  const std::string bad = error_of([&] { p.set("beams", "many", "--set w"); });
  EXPECT_NE(bad.find("beams"), std::string::npos) << bad;
  EXPECT_EQ(c.beams, 24);  // a rejected value leaves the field as it was
}

TEST(Params, YamlNestedAndDottedKeysAndErrorsNameTheFile) {
  Cfg c;
  svc::Params p;
  declare(p, c);
  p.load_yaml_file(write("ok.yaml", "robot:\n  radius: 0.3\ntrain.adam: true\nworkspace: t-maze\n"));
  EXPECT_DOUBLE_EQ(c.radius, 0.3);
  EXPECT_TRUE(c.adam);
  EXPECT_EQ(c.workspace, "t-maze");
  const std::string path = write("bad.yaml", "robot:\n  wheels: 3\n");
  const std::string e = error_of([&] { p.load_yaml_file(path); });
  EXPECT_NE(e.find(path), std::string::npos) << e;
  EXPECT_NE(e.find("robot.wheels"), std::string::npos) << e;
  EXPECT_NE(error_of([&] { p.load_yaml_file("/nonexistent/situated.yaml"); }).find("/nonexistent/situated.yaml"),
            std::string::npos);
  // A list or a map used as a key is named by its line, not thrown as a YAML conversion.
  const std::string odd = write("odd.yaml", "robot:\n  radius: 0.3\n  ? [a, b]\n  : 1\n");
  const std::string k = error_of([&] { p.load_yaml_file(odd); });
  EXPECT_NE(k.find(odd + ": line 3"), std::string::npos) << k;
  EXPECT_NE(k.find("under 'robot'"), std::string::npos) << k;
}

TEST(Params, PrintedConfigReadsBack) {
  Cfg c;
  c.workspace = "";
  c.radius = 0.21;
  svc::Params p;
  declare(p, c);
  const std::string yaml = p.to_yaml();
  Cfg d;
  svc::Params q;
  declare(q, d);
  q.load_yaml_file(write("back.yaml", yaml));
  EXPECT_DOUBLE_EQ(d.radius, 0.21);
  EXPECT_EQ(d.workspace, "");
}
