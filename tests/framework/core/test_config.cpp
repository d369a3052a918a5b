#include "config.h"

#include <strata/errors.h>
#include <strata/testing.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using namespace strata;

namespace {

class Config : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = strata::testing::makeTempFolder("strata-config"); }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string write(const std::string& text) {
    const std::string p = dir_ + "/c.ini";
    std::ofstream(p) << text;
    return p;
  }
  std::string dir_;
};

TEST_F(Config, ReadsSectionsDefinesAndOverrides) {
  const auto path = write(
      "@define RES 0.05\n"
      "[pipeline]\nsources = a\nmappers = m   // comment\n\n"
      "[a]\nplugin = src\nvalue = ${RES}\n\n[m]\nplugin = grid ; comment\n");
  auto cfg = loadPipelineConfig(path, {parseOverride("a.extra=7")});
  EXPECT_EQ(cfg.instances("sources"), std::vector<std::string>{"a"});
  EXPECT_EQ(cfg.instances("mappers"), std::vector<std::string>{"m"});
  EXPECT_EQ(cfg.sections["a"]["value"], "0.05");
  EXPECT_EQ(cfg.sections["a"]["extra"], "7");
  EXPECT_EQ(cfg.sections["m"]["plugin"], "grid");
  EXPECT_EQ(cfg.pipeline.getString("pose_source"), "auto");
}

TEST_F(Config, Errors) {
  EXPECT_THROW(loadPipelineConfig(dir_ + "/none.ini", {}), ConfigError);
  EXPECT_THROW(loadPipelineConfig(write("[a]\nplugin=x\n"), {}), ConfigError);
  EXPECT_THROW(loadPipelineConfig(write("[pipeline]\nsources = a\n"), {}), ConfigError);
  EXPECT_THROW(loadPipelineConfig(write("[pipeline]\nsources = a\n[a]\nx=1\n"), {}), ConfigError);
  EXPECT_THROW(loadPipelineConfig(write("[pipeline]\nsources = a, a\n[a]\nplugin=x\n"), {}),
               ConfigError);
  try {
    loadPipelineConfig(write("[pipeline]\nsources = a\nmapers = m\n[a]\nplugin=x\n"), {});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "mapers");
    EXPECT_NE(std::string(e.what()).find("did you mean 'mappers'"), std::string::npos);
  }
  try {
    loadPipelineConfig(write("[pipeline]\nsources = a\n[a]\nplugin=x\n[orphan]\nplugin=y\n"), {});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.section(), "orphan");
  }
  EXPECT_THROW(parseOverride("novalue"), ConfigError);
  EXPECT_THROW(parseOverride("nosection=1"), ConfigError);
  EXPECT_EQ(parseOverride("a.b=c=d").value, "c=d");
}

// Instance names become folders of the run folder: none may escape it.
TEST_F(Config, InstanceNamesStayInsideTheRunFolder) {
  for (const std::string bad : {"../up", "/abs", "a/b", "..", ".hidden", "-opt", "caf\xC3\xA9"}) {
    try {
      loadPipelineConfig(write("[pipeline]\nsources = src\nmappers = " + bad +
                               "\n[src]\nplugin=x\n[" + bad + "]\nplugin=y\n"),
                         {});
      ADD_FAILURE() << bad;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.section(), "pipeline") << bad;
      EXPECT_EQ(e.key(), "mappers") << bad;
      EXPECT_NE(std::string(e.what()).find("instance name"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(instanceNameProblem(std::string("a\0b", 3)).empty(), false);
  for (const std::string good : {"grid", "Grid-2d", "astar.rack", "m_1", "0"})
    EXPECT_EQ(instanceNameProblem(good), "") << good;
}

TEST_F(Config, PluginPathIsRelativeToTheConfig) {
  const auto cfg = loadPipelineConfig(
      write("[pipeline]\nsources = a\nplugin_path = lib, /opt/p\n[a]\nplugin = x\n"), {});
  EXPECT_EQ(cfg.pluginPath(), (std::vector<std::string>{dir_ + "/lib", "/opt/p"}));
}

TEST_F(Config, FormatSectionRoundTrips) {
  ParamSchema s;
  s.real("r", 0.5).unitIs("m").range(0, 1).describe("radius");
  s.choice("c", "x", {"x", "y"}).describe("choice");
  const std::string text = formatSection("inst", s, {{"r", "0.25"}}, "plugin = p");
  EXPECT_NE(text.find("[inst]\nplugin = p\n"), std::string::npos) << text;
  EXPECT_NE(text.find("; radius (real, m, range 0..1)\nr = 0.25\n"), std::string::npos) << text;
  EXPECT_NE(text.find("c = x"), std::string::npos);
  // Keys a configured plugin does not use are named once and left out.
  const std::string without = formatSection("inst", s, {{"r", "0.25"}}, "plugin = p", {"r"});
  EXPECT_NE(without.find("[inst]\nplugin = p\n; not used by this configuration (left out): r\n"),
            std::string::npos)
      << without;
  EXPECT_EQ(without.find("r = "), std::string::npos) << without;
  EXPECT_NE(without.find("c = x"), std::string::npos);
}

}  // namespace
