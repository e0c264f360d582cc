// Reading YAML configuration with errors that name the file, the line and the key.
// Every algorithm gets a plain config struct; this file is how those structs are filled
// from data at the edges of the program.
#pragma once

#include <yaml-cpp/yaml.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/types.h"

namespace vigo {

// A configuration error: what was wrong, where (file:line), under which key.
class ConfigError : public std::runtime_error {
 public:
  ConfigError(const std::string& file, int line, const std::string& key, const std::string& what);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& key() const { return key_; }

 private:
  std::string file_;
  int line_;
  std::string key_;
};

// A YAML node that remembers the file it came from and its dotted key path.
class ConfigNode {
 public:
  ConfigNode() = default;
  ConfigNode(YAML::Node node, std::string file, std::string path);

  const YAML::Node& yaml() const { return node_; }
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  int line() const;  // 1-based, 0 if unknown
  bool isMap() const { return node_.IsMap(); }
  bool isSequence() const { return node_.IsSequence(); }
  bool isScalar() const { return node_.IsScalar(); }
  bool valid() const { return node_.IsDefined() && !node_.IsNull(); }

  bool has(const std::string& key) const;
  // Child by key; throws "missing key" if absent.
  ConfigNode at(const std::string& key) const;
  // Child by key, or an invalid node if absent.
  ConfigNode child(const std::string& key) const;
  std::vector<ConfigNode> elements() const;  // sequence elements (throws if not a sequence)
  std::vector<std::string> keys() const;     // map keys in file order

  // Throws naming the first key that is not in `allowed`.
  void expectKeys(const std::vector<std::string>& allowed) const;
  // Throws if this node is not a map / not a sequence.
  void expectMap() const;
  void expectSequence() const;

  // Scalar conversions of this node.
  double asDouble() const;
  int asInt() const;
  bool asBool() const;
  std::string asString() const;
  Vec3 asVec3() const;
  std::vector<double> asDoubles() const;

  // Required and optional reads of children.
  double getDouble(const std::string& key) const { return at(key).asDouble(); }
  double getDouble(const std::string& key, double fallback) const;
  int getInt(const std::string& key) const { return at(key).asInt(); }
  int getInt(const std::string& key, int fallback) const;
  bool getBool(const std::string& key) const { return at(key).asBool(); }
  bool getBool(const std::string& key, bool fallback) const;
  std::string getString(const std::string& key) const { return at(key).asString(); }
  std::string getString(const std::string& key, const std::string& fallback) const;
  Vec3 getVec3(const std::string& key) const { return at(key).asVec3(); }
  Vec3 getVec3(const std::string& key, const Vec3& fallback) const;

  // Range-checked reads: the error says what was expected.
  double getPositive(const std::string& key) const;
  double getPositive(const std::string& key, double fallback) const;
  double getNonNegative(const std::string& key, double fallback) const;
  double getInRange(const std::string& key, double lo, double hi, double fallback) const;
  int getIntInRange(const std::string& key, int lo, int hi, int fallback) const;

  [[noreturn]] void fail(const std::string& what) const;

 private:
  std::string childPath(const std::string& key) const;
  YAML::Node node_;
  std::string file_;
  std::string path_;
};

// Load a YAML file; a missing file or malformed YAML is a ConfigError naming the file and line.
ConfigNode loadConfigFile(const std::string& path);
// Parse YAML text under a display name (for tests and generated configs).
ConfigNode parseConfigText(const std::string& text, const std::string& display_name);

// Deep merge: keys of `over` replace or extend those of `base` (maps merge recursively,
// everything else is replaced). Used for method variants that override a parent config.
YAML::Node mergeYaml(const YAML::Node& base, const YAML::Node& over);

// Canonical text of a YAML node (for storing resolved configurations and hashing them).
std::string yamlToString(const YAML::Node& node);

}  // namespace vigo
