#include <strata/errors.h>
#include <strata/params.h>

#include "text_util.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace strata;

namespace {

ParamSchema exampleSchema() {
  ParamSchema s;
  s.real("max_range", 80).unitIs("m").range(0.1, 500).describe("maximum range");
  s.integer("beams", 180).min(1).describe("beam count");
  s.boolean("verbose", false).describe("talk more");
  s.choice("method", "icp", {"icp", "idc"}).describe("matcher");
  s.path("file", "").describe("input file");
  s.labels("labels", "LASER, FLASER").describe("sensor labels");
  s.pose2d("start", "0 0 0").describe("start pose");
  s.pose3d("mount", "0 0 0.35 0 0 0").describe("sensor pose on the robot");
  s.required("goal", ParamType::Pose2D).describe("goal pose");
  return s;
}

Params resolve(const std::map<std::string, std::string>& given) {
  static const ParamSchema schema = exampleSchema();
  return resolveParams(schema, given, "sec", "cfg.ini", "/data/configs");
}

TEST(Params, DefaultsFilledAndTyped) {
  const Params p = resolve({{"goal", "1 2 90"}});
  EXPECT_DOUBLE_EQ(p.getReal("max_range"), 80);
  EXPECT_EQ(p.getInt("beams"), 180);
  EXPECT_FALSE(p.getBool("verbose"));
  EXPECT_EQ(p.getString("method"), "icp");
  EXPECT_EQ(p.getLabels("labels"), (std::vector<std::string>{"LASER", "FLASER"}));
  EXPECT_NEAR(p.getPose2D("goal").phi(), M_PI / 2, 1e-12);
  EXPECT_DOUBLE_EQ(p.getPose3D("mount").z(), 0.35);
  EXPECT_FALSE(p.has("file"));
}

TEST(Params, GivenKnowsTheKeysTheSectionGaveNotTheDefaults) {
  // "80" is the default's text: given all the same.
  const Params p = resolve({{"goal", "1 2 90"}, {"max_range", "80"}, {"plugin", "x"}});
  EXPECT_TRUE(p.given("goal"));
  EXPECT_TRUE(p.given("max_range"));
  EXPECT_FALSE(p.given("beams"));
  EXPECT_FALSE(p.given("plugin"));  // the host's key, not a parameter
  EXPECT_FALSE(p.given("no_such_key"));
  EXPECT_FALSE(Params().given("goal"));
}

TEST(Params, RelativePathsResolveAgainstConfigFolder) {
  const Params p = resolve({{"goal", "0 0 0"}, {"file", "../data/log.rawlog"}});
  EXPECT_EQ(p.getPath("file"), "/data/data/log.rawlog");
  const Params q = resolve({{"goal", "0 0 0"}, {"file", "/abs/x"}});
  EXPECT_EQ(q.getPath("file"), "/abs/x");
}

void expectConfigError(const std::map<std::string, std::string>& given, const std::string& key,
                       const std::string& fragment) {
  try {
    resolve(given);
    FAIL() << "expected a ConfigError about " << key;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "cfg.ini");
    EXPECT_EQ(e.section(), "sec");
    EXPECT_EQ(e.key(), key);
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(Params, StrictParsingAndRanges) {
  expectConfigError({{"goal", "0 0 0"}, {"max_range", "80m"}}, "max_range", "finite number");
  expectConfigError({{"goal", "0 0 0"}, {"max_range", "nan"}}, "max_range", "finite number");
  expectConfigError({{"goal", "0 0 0"}, {"max_range", "inf"}}, "max_range", "finite number");
  expectConfigError({{"goal", "0 0 0"}, {"max_range", "1e400"}}, "max_range", "finite number");
  expectConfigError({{"goal", "0 0 0"}, {"max_range", "0"}}, "max_range", "outside");
  expectConfigError({{"goal", "0 0 0"}, {"beams", "1.5"}}, "beams", "integer");
  expectConfigError({{"goal", "0 0 0"}, {"beams", "99999999999999999999"}}, "beams", "integer");
  expectConfigError({{"goal", "0 0 0"}, {"verbose", "maybe"}}, "verbose", "true or false");
  expectConfigError({{"goal", "0 0 0"}, {"method", "ipc"}}, "method", "did you mean");
  expectConfigError({{"goal", "0 0"}}, "goal", "3 numbers");
  expectConfigError({{"goal", "0 0 0"}, {"mount", "0 0 0 0 0 x"}}, "mount", "6 numbers");
}

TEST(Params, UnknownAndRequiredKeys) {
  expectConfigError({{"goal", "0 0 0"}, {"max_rnage", "3"}}, "max_rnage",
                    "did you mean 'max_range'");
  expectConfigError({}, "goal", "required");
  expectConfigError({{"goal", ""}}, "goal", "empty");
}

TEST(Params, ReadingWithTheWrongTypeIsAProgrammingError) {
  const Params p = resolve({{"goal", "0 0 0"}});
  EXPECT_THROW(p.getInt("max_range"), Error);
  EXPECT_THROW(p.getReal("undeclared"), Error);
}

// An output name stays inside the instance's output folder; breaking that is a config error
// naming the section and key.
TEST(Params, OutputNamesCannotEscapeTheOutputFolder) {
  ParamSchema schema;
  schema.outputName("file", "frames.rawlog").describe("output file");
  auto resolveFile = [&](const std::string& v) {
    return resolveParams(schema, {{"file", v}}, "writer", "cfg.ini", "/data/configs");
  };
  EXPECT_EQ(resolveFile("out/run.rawlog").getString("file"), "out/run.rawlog");
  EXPECT_EQ(resolveParams(schema, {}, "writer", "cfg.ini", "").getString("file"), "frames.rawlog");
  for (const std::string bad : {"", "/tmp/x.rawlog", "../x.rawlog", "a/../../x", "a/.."}) {
    try {
      resolveFile(bad);
      ADD_FAILURE() << "'" << bad << "' accepted";
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.section(), "writer");
      EXPECT_EQ(e.key(), "file");
    }
  }
  EXPECT_NE(outputNameProblem(std::string("a\0b", 3)), "");
  EXPECT_EQ(outputNameProblem("..hidden"), "") << "a name starting with two dots is a name";
  EXPECT_STREQ(paramTypeName(ParamType::OutputName), "output_name");
}

TEST(Params, SchemaRejectsDuplicates) {
  ParamSchema s;
  s.real("a", 1);
  EXPECT_THROW(s.real("a", 2), Error);
}

TEST(Suggest, NearestNames) {
  EXPECT_EQ(editDistance("kitten", "sitting"), 3u);
  EXPECT_EQ(nearestNames("max_rnage", {"max_range", "min_range", "beams"})[0], "max_range");
  EXPECT_TRUE(nearestNames("zzzzzz", {"max_range", "beams"}).empty());
  EXPECT_EQ(didYouMean("icpp", {"icp", "idc"}), " (did you mean 'icp'?)");
  EXPECT_EQ(formatNumber(0.05), "0.05");
  EXPECT_EQ(formatNumber(80), "80");
}

}  // namespace
