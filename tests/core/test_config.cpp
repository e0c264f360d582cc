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

namespace vigo {

// Found by fuzz_environment: a list as a key made expectKeys throw yaml-cpp's BadConversion.
TEST(Config, KeysMustBeText) {
  try {
    parseConfigText("a: 1\nb:\n  [x, y]: 2\n", "k.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.key(), "b");
    EXPECT_NE(std::string(e.what()).find("key of text"), std::string::npos) << e.what();
  }
}

// Aliases of aliases are counted at every use; an alias of an enclosing node is a cycle.
TEST(Config, AliasesAndNestingAreBounded) {
  std::string laughs = "a0: &a0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n";
  for (int i = 1; i <= 7; ++i)
    laughs += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [" + std::string(9, ' ') +
              "*a" + std::to_string(i - 1) + ", *a" + std::to_string(i - 1) + ", *a" +
              std::to_string(i - 1) + ", *a" + std::to_string(i - 1) + ", *a" +
              std::to_string(i - 1) + ", *a" + std::to_string(i - 1) + ", *a" +
              std::to_string(i - 1) + ", *a" + std::to_string(i - 1) + ", *a" +
              std::to_string(i - 1) + ", *a" + std::to_string(i - 1) + "]\n";
  EXPECT_THROW(parseConfigText(laughs, "laughs.yaml"), ConfigError);
  EXPECT_THROW(parseConfigText("a: &x [1, *x]\n", "cycle.yaml"), ConfigError);
  EXPECT_THROW(parseConfigText(std::string(100, '[') + std::string(100, ']'), "deep.yaml"),
               ConfigError);
  EXPECT_NO_THROW(parseConfigText(std::string(60, '[') + std::string(60, ']'), "ok.yaml"));
}

}  // namespace vigo
