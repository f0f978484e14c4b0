#include "common/config_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace botlab {
namespace {

struct Inner {
  double radius = 0.1;
  int cells = 4;
};
struct Outer {
  double rate = 10.0;
  bool verbose = false;
  std::string name = "mbot";
  Inner inner;
};

ParamSchema outer_schema(Outer* o) {
  ParamSchema inner;
  inner.add("radius", &o->inner.radius, "radius, m", positive()).add("cells", &o->inner.cells, "cells", between(1, 100));
  ParamSchema s;
  s.add("rate", &o->rate, "rate, Hz", positive()).add("verbose", &o->verbose, "talk").add("name", &o->name, "a name");
  s.add_all("inner", inner);
  return s;
}

TEST(ConfigFile, NestedMappingsSetDottedKeys) {
  Outer o;
  ParamSchema s = outer_schema(&o);
  apply_config_text("rate: 5\ninner:\n  radius: 0.25\n  cells: 8\nname: \"robot 2\"\n", "t.yaml", s);
  EXPECT_DOUBLE_EQ(o.rate, 5.0);
  EXPECT_DOUBLE_EQ(o.inner.radius, 0.25);
  EXPECT_EQ(o.inner.cells, 8);
  EXPECT_EQ(o.name, "robot 2");
  EXPECT_FALSE(o.verbose);  // missing keys keep their defaults
}

TEST(ConfigFile, UnknownKeysAndBadValuesNameFileLineAndKey) {
  Outer o;
  ParamSchema s = outer_schema(&o);
  try {
    apply_config_text("rate: 5\ninner:\n  radius: -1\n  colls: 3\nspeed: 2\n", "robot.yaml", s);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("robot.yaml:3: 'inner.radius'"), std::string::npos) << m;
    EXPECT_NE(m.find("robot.yaml:4: unknown key 'inner.colls'"), std::string::npos) << m;
    EXPECT_NE(m.find("robot.yaml:5: unknown key 'speed'"), std::string::npos) << m;
  }
  EXPECT_THROW(apply_config_text("rate: [1, 2]\n", "x.yaml", s), ConfigError);
  EXPECT_THROW(apply_config_text("- a\n- b\n", "x.yaml", s), ConfigError);
  EXPECT_THROW(apply_config_text("rate: {\n", "x.yaml", s), ConfigError);
  EXPECT_NO_THROW(apply_config_text("", "empty.yaml", s));
}

TEST(ConfigFile, PrintedConfigurationLoadsBackToTheSameValues) {
  Outer a;
  a.rate = 1.0 / 3.0;
  a.verbose = true;
  a.name = "x: y";
  a.inner.cells = 17;
  ParamSchema sa = outer_schema(&a);
  const std::string text = config_text(sa, "demo");
  Outer b;
  ParamSchema sb = outer_schema(&b);
  apply_config_text(text, "printed", sb);
  EXPECT_EQ(b.rate, a.rate);
  EXPECT_EQ(b.verbose, a.verbose);
  EXPECT_EQ(b.name, a.name);
  EXPECT_EQ(b.inner.cells, a.inner.cells);
  EXPECT_EQ(b.inner.radius, a.inner.radius);
  for (const auto& e : sa.entries()) {
    const auto leaf = e.key.substr(e.key.rfind('.') + 1);
    EXPECT_NE(text.find(leaf + ":"), std::string::npos) << e.key;
  }
}

TEST(ConfigFile, NonTextAndMissingFilesAreErrorsNamingTheFile) {
  Outer o;
  ParamSchema s = outer_schema(&o);
  const std::string dir = ::testing::TempDir() + "/config_file_test";
  std::filesystem::create_directories(dir);
  const std::string bin = dir + "/binary.yaml";
  {
    std::ofstream f(bin, std::ios::binary);
    f << "rate: 5\n" << std::string(16, '\0');
  }
  for (const std::string& path : {bin, dir + "/missing.yaml", std::string("/dev/zero"), dir}) {
    try {
      apply_config_file(path, s);
      ADD_FAILURE() << path << ": no error";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace botlab

namespace botlab {
namespace {

TEST(ConfigFlags, ExitStatusSaysWhenAMainStops) {
  Outer o;
  ParamSchema s = outer_schema(&o);
  ConfigFlags flags;
  flags.sets = {"inner.cells=7"};
  EXPECT_FALSE(flags.exit_status(s, "test").has_value());  // goes on, with the key set
  EXPECT_EQ(o.inner.cells, 7);
  flags.sets = {"inner.cells=0"};
  testing::internal::CaptureStderr();
  EXPECT_EQ(flags.exit_status(s, "test"), 2);  // out of range: said, and exit 2
  EXPECT_NE(testing::internal::GetCapturedStderr().find("test: --set inner.cells=0"), std::string::npos);
  flags.sets.clear();
  flags.print = true;
  testing::internal::CaptureStdout();
  EXPECT_EQ(flags.exit_status(s, "test"), 0);  // printed: exit 0
  EXPECT_NE(testing::internal::GetCapturedStdout().find("cells: 7"), std::string::npos);
}

}  // namespace
}  // namespace botlab
