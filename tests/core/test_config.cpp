#include <gtest/gtest.h>

#include "core/config.h"

namespace vigo {

TEST(Config, ReadsValuesAndDefaults) {
  const auto c = parseConfigText("a: 1.5\nb: [1, 2, 3]\nc: {d: true}\n", "t.yaml");
  EXPECT_DOUBLE_EQ(c.getDouble("a"), 1.5);
  EXPECT_EQ(c.getVec3("b"), Vec3(1, 2, 3));
  EXPECT_TRUE(c.at("c").getBool("d"));
  EXPECT_DOUBLE_EQ(c.getDouble("missing", 7.0), 7.0);
}

TEST(Config, ErrorsNameFileLineAndKey) {
  const auto c = parseConfigText("a: 1.5\nspeed: -2\nname: x\n", "suite.yaml");
  try {
    c.getPositive("speed");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "suite.yaml");
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.key(), "speed");
    EXPECT_NE(std::string(e.what()).find("positive"), std::string::npos);
  }
  EXPECT_THROW(c.getDouble("name"), ConfigError);
  EXPECT_THROW(c.at("nope"), ConfigError);
  try {
    c.expectKeys({"a", "speed"});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "name");
    EXPECT_EQ(e.line(), 3);
  }
}

TEST(Config, MalformedYamlAndMissingFile) {
  try {
    parseConfigText("a: [1, 2\nb: 3\n", "bad.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "bad.yaml");
    EXPECT_GT(e.line(), 0);
  }
  EXPECT_THROW(loadConfigFile("/nonexistent/file.yaml"), ConfigError);
}

TEST(Config, MergeOverridesNestedKeys) {
  const auto base = YAML::Load("a: 1\nb: {c: 2, d: 3}\n");
  const auto over = YAML::Load("b: {d: 4}\ne: 5\n");
  const auto m = mergeYaml(base, over);
  EXPECT_EQ(m["a"].as<int>(), 1);
  EXPECT_EQ(m["b"]["c"].as<int>(), 2);
  EXPECT_EQ(m["b"]["d"].as<int>(), 4);
  EXPECT_EQ(m["e"].as<int>(), 5);
  EXPECT_EQ(base["b"]["d"].as<int>(), 3);
}

}  // namespace vigo
