#include "core/config.h"

#include <cmath>
#include <fstream>
#include <sstream>

namespace vigo {

namespace {
std::string location(const std::string& file, int line) {
  return line > 0 ? file + ":" + std::to_string(line) : file;
}

// Nodes one file may have, aliases counted at every use (the shipped files have a few hundred):
// a chain of aliases of aliases would otherwise be a tree of billions of nodes to walk and copy.
constexpr long kMaxNodes = 1000000;
// Nesting deeper than this is refused (the shipped files nest at most 5 deep; an alias of an
// enclosing node makes a cycle, which would otherwise recurse without end).
constexpr int kMaxDepth = 64;

int lineOf(const YAML::Node& n) { return n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

// Every key is text (a list or mapping as a key has no name to look up or report), and the
// tree stays within kMaxNodes.
void checkTree(const YAML::Node& n, const std::string& file, const std::string& path, long* budget,
               int depth) {
  if (depth > kMaxDepth)
    throw ConfigError(file, lineOf(n), path,
                      "nested more than " + std::to_string(kMaxDepth) +
                          " deep (or an alias of an enclosing node)");
  if (--*budget < 0)
    throw ConfigError(
        file, lineOf(n), path,
        "more than " + std::to_string(kMaxNodes) + " YAML nodes (counting every use of an alias)");
  if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i)
      checkTree(n[i], file, path + "[" + std::to_string(i) + "]", budget, depth + 1);
  } else if (n.IsMap()) {
    for (auto it = n.begin(); it != n.end(); ++it) {
      if (!it->first.IsScalar())
        throw ConfigError(file, lineOf(it->first), path,
                          "expected a key of text, got a list or a mapping");
      const std::string key = it->first.Scalar();
      checkTree(it->second, file, path.empty() ? key : path + "." + key, budget, depth + 1);
    }
  }
}
}  // namespace

ConfigError::ConfigError(const std::string& file, int line, const std::string& key,
                         const std::string& what)
    : std::runtime_error(location(file, line) + ": " + (key.empty() ? "" : "key '" + key + "': ") +
                         what),
      file_(file),
      line_(line),
      key_(key) {}

ConfigNode::ConfigNode(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}

int ConfigNode::line() const {
  if (!node_.IsDefined()) return 0;
  const int l = node_.Mark().line;
  return l >= 0 ? l + 1 : 0;
}

std::string ConfigNode::childPath(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

void ConfigNode::fail(const std::string& what) const {
  throw ConfigError(file_, line(), path_, what);
}

bool ConfigNode::has(const std::string& key) const {
  return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
}

ConfigNode ConfigNode::at(const std::string& key) const {
  if (!node_.IsMap()) fail("expected a mapping containing '" + key + "'");
  YAML::Node c = node_[key];
  if (!c.IsDefined() || c.IsNull())
    throw ConfigError(file_, line(), childPath(key), "missing required key");
  return ConfigNode(c, file_, childPath(key));
}

ConfigNode ConfigNode::child(const std::string& key) const {
  if (!node_.IsMap())
    return ConfigNode(YAML::Node(YAML::NodeType::Undefined), file_, childPath(key));
  return ConfigNode(node_[key], file_, childPath(key));
}

std::vector<ConfigNode> ConfigNode::elements() const {
  expectSequence();
  std::vector<ConfigNode> out;
  for (std::size_t i = 0; i < node_.size(); ++i)
    out.emplace_back(node_[i], file_, path_ + "[" + std::to_string(i) + "]");
  return out;
}

std::vector<std::string> ConfigNode::keys() const {
  std::vector<std::string> out;
  if (!node_.IsMap()) return out;
  for (auto it = node_.begin(); it != node_.end(); ++it) out.push_back(it->first.as<std::string>());
  return out;
}

void ConfigNode::expectMap() const {
  if (!node_.IsMap()) fail("expected a mapping");
}
void ConfigNode::expectSequence() const {
  if (!node_.IsSequence()) fail("expected a list");
}

void ConfigNode::expectKeys(const std::vector<std::string>& allowed) const {
  expectMap();
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string k = it->first.as<std::string>();
    bool ok = false;
    for (const auto& a : allowed) ok = ok || (a == k);
    if (!ok) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      const int l = it->first.Mark().line + 1;
      throw ConfigError(file_, l, childPath(k), "unknown key (expected one of: " + list + ")");
    }
  }
}

double ConfigNode::asDouble() const {
  if (!node_.IsScalar()) fail("expected a number");
  try {
    const double v = node_.as<double>();
    if (!std::isfinite(v)) fail("expected a finite number, got '" + node_.Scalar() + "'");
    return v;
  } catch (const YAML::BadConversion&) {
    fail("expected a number, got '" + node_.Scalar() + "'");
  }
}

int ConfigNode::asInt() const {
  if (!node_.IsScalar()) fail("expected an integer");
  try {
    return node_.as<int>();
  } catch (const YAML::BadConversion&) {
    fail("expected an integer, got '" + node_.Scalar() + "'");
  }
}

bool ConfigNode::asBool() const {
  if (!node_.IsScalar()) fail("expected true or false");
  try {
    return node_.as<bool>();
  } catch (const YAML::BadConversion&) {
    fail("expected true or false, got '" + node_.Scalar() + "'");
  }
}

std::string ConfigNode::asString() const {
  if (!node_.IsScalar()) fail("expected a string");
  return node_.Scalar();
}

std::vector<double> ConfigNode::asDoubles() const {
  if (!node_.IsSequence()) fail("expected a list of numbers");
  std::vector<double> out;
  for (const auto& e : elements()) out.push_back(e.asDouble());
  return out;
}

Vec3 ConfigNode::asVec3() const {
  if (!node_.IsSequence() || node_.size() != 3) fail("expected a list of 3 numbers [x, y, z]");
  const auto v = asDoubles();
  return Vec3(v[0], v[1], v[2]);
}

double ConfigNode::getDouble(const std::string& key, double fallback) const {
  return has(key) ? at(key).asDouble() : fallback;
}
int ConfigNode::getInt(const std::string& key, int fallback) const {
  return has(key) ? at(key).asInt() : fallback;
}
bool ConfigNode::getBool(const std::string& key, bool fallback) const {
  return has(key) ? at(key).asBool() : fallback;
}
std::string ConfigNode::getString(const std::string& key, const std::string& fallback) const {
  return has(key) ? at(key).asString() : fallback;
}
Vec3 ConfigNode::getVec3(const std::string& key, const Vec3& fallback) const {
  return has(key) ? at(key).asVec3() : fallback;
}

double ConfigNode::getPositive(const std::string& key) const {
  const ConfigNode c = at(key);
  const double v = c.asDouble();
  if (!(v > 0.0)) c.fail("expected a positive number, got " + c.node_.Scalar());
  return v;
}
double ConfigNode::getPositive(const std::string& key, double fallback) const {
  return has(key) ? getPositive(key) : fallback;
}
double ConfigNode::getNonNegative(const std::string& key, double fallback) const {
  if (!has(key)) return fallback;
  const ConfigNode c = at(key);
  const double v = c.asDouble();
  if (v < 0.0) c.fail("expected a number >= 0, got " + c.node_.Scalar());
  return v;
}
double ConfigNode::getInRange(const std::string& key, double lo, double hi, double fallback) const {
  if (!has(key)) return fallback;
  const ConfigNode c = at(key);
  const double v = c.asDouble();
  if (v < lo || v > hi) {
    std::ostringstream s;
    s << "expected a number in [" << lo << ", " << hi << "], got " << c.node_.Scalar();
    c.fail(s.str());
  }
  return v;
}
int ConfigNode::getIntInRange(const std::string& key, int lo, int hi, int fallback) const {
  if (!has(key)) return fallback;
  const ConfigNode c = at(key);
  const int v = c.asInt();
  if (v < lo || v > hi) {
    std::ostringstream s;
    s << "expected an integer in [" << lo << ", " << hi << "], got " << c.node_.Scalar();
    c.fail(s.str());
  }
  return v;
}

ConfigNode parseConfigText(const std::string& text, const std::string& display_name) {
  try {
    YAML::Node n = YAML::Load(text);
    long budget = kMaxNodes;
    checkTree(n, display_name, "", &budget, 0);
    return ConfigNode(n, display_name, "");
  } catch (const YAML::Exception& e) {
    throw ConfigError(display_name, e.mark.line >= 0 ? e.mark.line + 1 : 0, "",
                      "malformed YAML: " + e.msg);
  }
}

ConfigNode loadConfigFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path, 0, "", "cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseConfigText(ss.str(), path);
}

YAML::Node mergeYaml(const YAML::Node& base, const YAML::Node& over) {
  if (!base.IsMap() || !over.IsMap()) return YAML::Clone(over);
  YAML::Node out = YAML::Clone(base);
  for (auto it = over.begin(); it != over.end(); ++it) {
    const std::string k = it->first.as<std::string>();
    if (out[k].IsDefined() && out[k].IsMap() && it->second.IsMap())
      out[k] = mergeYaml(out[k], it->second);
    else
      out[k] = YAML::Clone(it->second);
  }
  return out;
}

std::string yamlToString(const YAML::Node& node) {
  YAML::Emitter e;
  e << node;
  return e.c_str();
}

}  // namespace vigo
