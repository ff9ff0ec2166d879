#include <fednav/core/error.hpp>
#include <fednav/io/config_map.hpp>

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace fednav::io {

struct ConfigMap::Node {
  YAML::Node yaml;
};

ConfigMap::ConfigMap(std::shared_ptr<Node> node, std::string source, std::string path)
    : node_(std::move(node)), source_(std::move(source)), path_(std::move(path)) {}

ConfigMap::~ConfigMap() = default;

namespace {

// Every mapping key must be a plain name: YAML also allows lists or mappings as keys ("? [a]: 1"),
// which no config uses and which the key lookups below could not name in an error.
void check_plain_keys(const YAML::Node& node, const std::string& source, const std::string& path) {
  if (node.IsMap()) {
    for (const auto& entry : node) {
      if (!entry.first.IsScalar()) {
        throw FileError(
            source, (path.empty() ? std::string("top level") : "key '" + path + "'") + ": a key is not a plain name");
      }
      const std::string key = entry.first.Scalar();
      check_plain_keys(entry.second, source, path.empty() ? key : path + "." + key);
    }
  } else if (node.IsSequence()) {
    std::size_t index = 0;
    for (const auto& item : node) check_plain_keys(item, source, path + "[" + std::to_string(index++) + "]");
  }
}

}  // namespace

ConfigMap ConfigMap::parse(const std::string& text, const std::string& source) {
  auto node = std::make_shared<Node>();
  try {
    node->yaml = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw FileError(source, "malformed YAML at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (node->yaml.IsNull()) node->yaml = YAML::Node(YAML::NodeType::Map);
  if (!node->yaml.IsMap()) throw FileError(source, "the top level is not a mapping of keys to values");
  check_plain_keys(node->yaml, source, "");
  return ConfigMap(std::move(node), source, "");
}

ConfigMap ConfigMap::load_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw FileError(path, "cannot open file");
  std::stringstream text;
  text << in.rdbuf();
  return parse(text.str(), path);
}

bool ConfigMap::has(const std::string& key) const { return static_cast<bool>(node_->yaml[key]); }

std::vector<std::string> ConfigMap::keys() const {
  std::vector<std::string> result;
  for (const auto& entry : node_->yaml) result.push_back(entry.first.Scalar());
  return result;
}

std::string ConfigMap::where(const std::string& key) const {
  return source_ + ": key '" + (path_.empty() ? key : path_ + "." + key) + "'";
}

void ConfigMap::fail(const std::string& key, const std::string& problem) const {
  throw Error(where(key) + ": " + problem);
}

void ConfigMap::require_present(const std::string& key) const {
  if (!has(key)) fail(key, "required but missing");
}

namespace {

std::string show(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a mapping";
  return "nothing";
}

template <class T>
bool convert_scalar(const YAML::Node& node, T& out) {
  if (!node.IsScalar()) return false;
  try {
    out = node.as<T>();
  } catch (const YAML::Exception&) {
    return false;
  }
  return true;
}

}  // namespace

void ConfigMap::read(const std::string& key, double& value) {
  used_.insert(key);
  const YAML::Node n = node_->yaml[key];
  if (!n) return;
  double v = 0.0;
  if (!convert_scalar(n, v)) fail(key, "expected a number, got " + show(n));
  if (!std::isfinite(v)) fail(key, "expected a finite number, got " + show(n));
  value = v;
}

void ConfigMap::read(const std::string& key, int& value) {
  used_.insert(key);
  const YAML::Node n = node_->yaml[key];
  if (!n) return;
  int v = 0;
  if (!convert_scalar(n, v)) fail(key, "expected an integer, got " + show(n));
  value = v;
}

void ConfigMap::read(const std::string& key, bool& value) {
  used_.insert(key);
  const YAML::Node n = node_->yaml[key];
  if (!n) return;
  bool v = false;
  if (!convert_scalar(n, v)) fail(key, "expected true or false, got " + show(n));
  value = v;
}

void ConfigMap::read(const std::string& key, std::string& value) {
  used_.insert(key);
  const YAML::Node n = node_->yaml[key];
  if (!n) return;
  if (!n.IsScalar()) fail(key, "expected a string, got " + show(n));
  value = n.Scalar();
}

void ConfigMap::read(const std::string& key, std::vector<double>& value) {
  used_.insert(key);
  const YAML::Node n = node_->yaml[key];
  if (!n) return;
  if (!n.IsSequence()) fail(key, "expected a list of numbers, got " + show(n));
  std::vector<double> v;
  for (const auto& item : n) {
    double x = 0.0;
    if (!convert_scalar(item, x) || !std::isfinite(x))
      fail(key, "expected a list of finite numbers, got " + show(item));
    v.push_back(x);
  }
  value = std::move(v);
}

void ConfigMap::read(const std::string& key, Eigen::Vector3d& value) {
  std::vector<double> v;
  read(key, v);
  if (!has(key)) return;
  if (v.size() != 3) fail(key, "expected a list of 3 numbers, got " + std::to_string(v.size()));
  value = Eigen::Vector3d(v[0], v[1], v[2]);
}

ConfigMap ConfigMap::child(const std::string& key) {
  used_.insert(key);
  const YAML::Node n = node_->yaml[key];
  if (!n) fail(key, "required but missing");
  if (!n.IsMap()) fail(key, "expected a mapping, got " + show(n));
  auto node = std::make_shared<Node>();
  node->yaml = n;
  return ConfigMap(std::move(node), source_, path_.empty() ? key : path_ + "." + key);
}

std::vector<ConfigMap> ConfigMap::children(const std::string& key) {
  used_.insert(key);
  std::vector<ConfigMap> result;
  const YAML::Node n = node_->yaml[key];
  if (!n) return result;
  if (!n.IsSequence()) fail(key, "expected a list, got " + show(n));
  const std::string base = path_.empty() ? key : path_ + "." + key;
  std::size_t index = 0;
  for (const auto& item : n) {
    const std::string item_path = base + "[" + std::to_string(index++) + "]";
    if (!item.IsMap()) throw Error(source_ + ": key '" + item_path + "': expected a mapping, got " + show(item));
    auto node = std::make_shared<Node>();
    node->yaml = static_cast<const YAML::Node&>(item);
    result.push_back(ConfigMap(std::move(node), source_, item_path));
  }
  return result;
}

void ConfigMap::reject_unknown_keys() const {
  for (const auto& entry : node_->yaml) {
    const std::string key = entry.first.Scalar();
    if (!used_.contains(key)) fail(key, "unknown key");
  }
}

}  // namespace fednav::io
