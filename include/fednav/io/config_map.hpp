#pragma once
/// @file
/// Reading config structs from YAML with defaults and strict checking.
///
/// A config is a plain struct with in-class defaults; its loader reads the fields it knows from a
/// `ConfigMap` and then calls `reject_unknown_keys()`, so that a misspelt key is an error rather
/// than a silently ignored setting. Every error names the file and the key path, e.g.
/// "configs/office.yaml: key 'lidar.range_noise': expected a number, got 'abc'".
/// yaml-cpp stays inside config_map.cpp.

#include <Eigen/Core>

#include <memory>
#include <set>
#include <string>
#include <vector>

namespace fednav::io {

/// One YAML mapping (or the whole document) with the keys read so far.
class ConfigMap {
 public:
  /// Loads a YAML file whose top level is a mapping; throws FileError when unreadable or malformed.
  [[nodiscard]] static ConfigMap load_file(const std::string& path);
  /// Parses YAML text; `source` names it in error messages.
  [[nodiscard]] static ConfigMap parse(const std::string& text, const std::string& source);

  /// True when the mapping has `key`.
  [[nodiscard]] bool has(const std::string& key) const;
  /// The keys of the mapping, in file order.
  [[nodiscard]] std::vector<std::string> keys() const;

  /// Reads `key` into `value` when present (keeping the default otherwise); throws on a wrong type.
  void read(const std::string& key, double& value);
  void read(const std::string& key, int& value);
  void read(const std::string& key, bool& value);
  void read(const std::string& key, std::string& value);
  void read(const std::string& key, Eigen::Vector3d& value);
  void read(const std::string& key, std::vector<double>& value);

  /// Like read(), but a missing key is an error.
  template <class T>
  void require(const std::string& key, T& value) {
    require_present(key);
    read(key, value);
  }

  /// The nested mapping at `key`; an error when missing or not a mapping.
  [[nodiscard]] ConfigMap child(const std::string& key);
  /// The list of mappings at `key` (empty when the key is absent).
  [[nodiscard]] std::vector<ConfigMap> children(const std::string& key);

  /// Throws when the mapping has a key that was not read (or required, or opened as a child).
  void reject_unknown_keys() const;

  /// "file: key 'a.b'" — the prefix of error messages about `key`.
  [[nodiscard]] std::string where(const std::string& key) const;
  /// Throws fednav::Error with "file: key 'path': problem".
  [[noreturn]] void fail(const std::string& key, const std::string& problem) const;

  ConfigMap(const ConfigMap&) = default;
  ConfigMap& operator=(const ConfigMap&) = default;
  ~ConfigMap();

 private:
  struct Node;
  ConfigMap(std::shared_ptr<Node> node, std::string source, std::string path);
  void require_present(const std::string& key) const;

  std::shared_ptr<Node> node_;
  std::string source_;
  std::string path_;  // key path of this mapping inside the document, "" at the top
  std::set<std::string> used_;
};

}  // namespace fednav::io
