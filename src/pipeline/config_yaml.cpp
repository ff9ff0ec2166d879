// Reading and writing the configuration file (config_yaml.hpp): three visitors over the field list
// of config_fields.hpp — YAML reader, YAML writer, JSON writer.
#include "config_fields.hpp"
#include "config_json.hpp"

#include <fednav/core/error.hpp>
#include <fednav/fusion/federated_navigator.hpp>
#include <fednav/lidar/odometry.hpp>
#include <fednav/pipeline/config_yaml.hpp>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <fstream>
#include <optional>
#include <sstream>
#include <type_traits>

namespace fednav::pipeline {
namespace config {
namespace {

template <class T>
struct IsOptional : std::false_type {};
template <class T>
struct IsOptional<std::optional<T>> : std::true_type {};

template <class T>
struct IsEnumVector : std::false_type {};
template <class E>
struct IsEnumVector<std::vector<E>> : std::is_enum<E> {};

template <class E>
std::string enum_name(E value) {
  for (const auto& [e, name] : EnumNames<E>::list())
    if (e == value) return name;
  throw Error("config: an enum value without a name");
}

template <class E>
std::string enum_choices() {
  std::string text;
  for (const auto& [e, name] : EnumNames<E>::list()) text += (text.empty() ? "" : ", ") + name;
  return text;
}

std::string range_text(const Range& r) {
  const bool has_lo = std::isfinite(r.lo);
  const bool has_hi = std::isfinite(r.hi);
  if (has_lo && has_hi) {
    return fmt::format("{}{:g}, {:g}{}", r.lo_open ? '(' : '[', r.lo, r.hi, r.hi_open ? ')' : ']');
  }
  if (has_lo) return fmt::format("{} {:g}", r.lo_open ? ">" : ">=", r.lo);
  if (has_hi) return fmt::format("{} {:g}", r.hi_open ? "<" : "<=", r.hi);
  return "";
}

// Shortest text that reads back as the same number.
template <class T>
std::string number_text(T value) {
  if constexpr (std::is_floating_point_v<T>) {
    char buffer[64];
    const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
    std::string text(buffer, end);
    // "1" would read back as a number too, but "1.0" says a real number is wanted
    if (text.find_first_of(".eEn") == std::string::npos) text += ".0";
    return text;
  } else {
    return std::to_string(value);
  }
}

// ---------------------------------------------------------------------------------------------
// YAML writer: "key: value  # range or choices", nested structs indented by two spaces.

class YamlWriter {
 public:
  YamlWriter(std::string& out, int indent) : out_(out), indent_(indent) {}

  template <class T>
  void operator()(const char* name, T& field) {
    write(name, field, "");
  }
  template <class T>
  void operator()(const char* name, T& field, const Range& range) {
    write(name, field, range_text(range));
  }
  template <class T>
  void operator()(const char* name, T& field, const Note& note) {
    write(name, field, note.text);
  }
  template <class T>
  void operator()(const char* name, T& field, const Choices& choices) {
    std::string text;
    for (const std::string& c : choices.names) text += (text.empty() ? "" : ", ") + c;
    write(name, field, "one of: " + text);
  }

 private:
  void line(const char* name, const std::string& value, const std::string& comment) {
    out_ += std::string(static_cast<std::size_t>(indent_), ' ') + name + ":";
    if (!value.empty()) out_ += " " + value;
    if (!comment.empty()) out_ += "  # " + comment;
    out_ += "\n";
  }

  template <class T>
  void write(const char* name, T& field, const std::string& comment) {
    if constexpr (std::is_same_v<T, bool>) {
      line(name, field ? "true" : "false", comment);
    } else if constexpr (std::is_enum_v<T>) {
      line(name, enum_name(field), "one of: " + enum_choices<T>());
    } else if constexpr (std::is_arithmetic_v<T>) {
      line(name, number_text(field), comment);
    } else if constexpr (std::is_same_v<T, std::string>) {
      line(name, field.empty() ? "''" : field, comment);
    } else if constexpr (std::is_same_v<T, Eigen::Vector3d>) {
      line(name, fmt::format("[{}, {}, {}]", number_text(field.x()), number_text(field.y()), number_text(field.z())),
           "x, y, z");
    } else if constexpr (IsEnumVector<T>::value) {
      std::string text;
      for (const auto& e : field) text += (text.empty() ? "" : ", ") + enum_name(e);
      line(name, "[" + text + "]", "all, or a list of the names");
    } else if constexpr (IsOptional<T>::value) {
      if (!field) {
        line(name, "null", "null: off; or the settings as a mapping");
        return;
      }
      write(name, *field, "null: off");
    } else {
      line(name, "", comment);
      YamlWriter nested(out_, indent_ + 2);
      describe(nested, field);
    }
  }

  std::string& out_;
  int indent_;
};

// ---------------------------------------------------------------------------------------------
// JSON writer: the same keys and values as the YAML file.

class JsonWriter {
 public:
  explicit JsonWriter(nlohmann::json& out) : out_(out) {}

  template <class T, class... Check>
  void operator()(const char* name, T& field, const Check&...) {
    out_[name] = value(field);
  }

 private:
  template <class T>
  static nlohmann::json value(T& field) {
    if constexpr (std::is_enum_v<T>) {
      return enum_name(field);
    } else if constexpr (std::is_arithmetic_v<T> || std::is_same_v<T, std::string>) {
      return field;
    } else if constexpr (std::is_same_v<T, Eigen::Vector3d>) {
      return nlohmann::json::array({field.x(), field.y(), field.z()});
    } else if constexpr (IsEnumVector<T>::value) {
      nlohmann::json list = nlohmann::json::array();
      for (const auto& e : field) list.push_back(enum_name(e));
      return list;
    } else if constexpr (IsOptional<T>::value) {
      return field ? value(*field) : nlohmann::json(nullptr);
    } else {
      nlohmann::json nested = nlohmann::json::object();
      JsonWriter writer(nested);
      describe(writer, field);
      return nested;
    }
  }

  nlohmann::json& out_;
};

// ---------------------------------------------------------------------------------------------
// YAML reader: the keys a mapping has override the defaults; a key the field list does not name,
// a value of the wrong type or out of range is a FileError naming the file and the key path.

class YamlReader {
 public:
  YamlReader(const YAML::Node& map, std::string prefix, const std::string& source)
      : map_(map), prefix_(std::move(prefix)), source_(source) {}

  template <class T>
  void operator()(const char* name, T& field) {
    if (const std::optional<YAML::Node> node = take(name)) read(prefix_ + name, *node, field);
  }
  template <class T>
  void operator()(const char* name, T& field, const Range& range) {
    const std::optional<YAML::Node> node = take(name);
    if (!node) return;
    read(prefix_ + name, *node, field);
    if (!range.contains(static_cast<double>(field))) {
      fail(prefix_ + name, fmt::format("{} is out of range (expected {})", node->Scalar(), range_text(range)));
    }
  }
  void operator()(const char* name, std::string& field, const Choices& choices) {
    const std::optional<YAML::Node> node = take(name);
    if (!node) return;
    read(prefix_ + name, *node, field);
    if (std::find(choices.names.begin(), choices.names.end(), field) == choices.names.end()) {
      std::string names;
      for (const std::string& c : choices.names) names += (names.empty() ? "" : ", ") + c;
      fail(prefix_ + name, "'" + field + "' is not one of: " + names);
    }
  }

  template <class T>
  void operator()(const char* name, T& field, const Note&) {
    (*this)(name, field);
  }

  /// Refuses the keys of the mapping that no field took.
  void finish() const {
    for (const auto& item : map_) {
      const std::string key = item.first.Scalar();
      if (std::find(known_.begin(), known_.end(), key) != known_.end()) continue;
      std::string names;
      for (const std::string& k : known_) names += (names.empty() ? "" : ", ") + k;
      fail(prefix_ + key, "unknown key (known here: " + names + ")");
    }
  }

  [[noreturn]] void fail(const std::string& path, const std::string& problem) const {
    throw FileError(source_, "key '" + path + "': " + problem);
  }

 private:
  std::optional<YAML::Node> take(const char* name) {
    known_.emplace_back(name);
    const YAML::Node node = map_[name];
    if (!node.IsDefined()) return std::nullopt;
    return node;
  }

  [[nodiscard]] std::string scalar(const std::string& path, const YAML::Node& node, const char* wanted) const {
    if (!node.IsScalar()) fail(path, std::string("expected ") + wanted + ", got " + describe_node(node));
    return node.Scalar();
  }

  static std::string describe_node(const YAML::Node& node) {
    if (node.IsNull()) return "nothing";
    if (node.IsSequence()) return "a list";
    if (node.IsMap()) return "a mapping";
    return "'" + node.Scalar() + "'";
  }

  template <class T>
  void read(const std::string& path, const YAML::Node& node, T& field) const {
    if constexpr (std::is_same_v<T, bool>) {
      const std::string text = scalar(path, node, "true or false");
      if (text == "true" || text == "True")
        field = true;
      else if (text == "false" || text == "False")
        field = false;
      else
        fail(path, "expected true or false, got '" + text + "'");
    } else if constexpr (std::is_enum_v<T>) {
      read_enum(path, scalar(path, node, "a name"), field);
    } else if constexpr (std::is_arithmetic_v<T>) {
      read_number(path, scalar(path, node, "a number"), field);
    } else if constexpr (std::is_same_v<T, std::string>) {
      field = scalar(path, node, "a text");
    } else if constexpr (std::is_same_v<T, Eigen::Vector3d>) {
      read_vector(path, node, field);
    } else if constexpr (IsEnumVector<T>::value) {
      read_methods(path, node, field);
    } else if constexpr (IsOptional<T>::value) {
      if (node.IsNull()) {
        field.reset();
        return;
      }
      if (!field) field.emplace();
      read(path, node, *field);
    } else {
      read_struct(path, node, field);
    }
  }

  template <class S>
  void read_struct(const std::string& path, const YAML::Node& node, S& field) const {
    if (node.IsNull()) return;  // "key:" with nothing under it keeps the defaults
    if (!node.IsMap()) fail(path, "expected a mapping, got " + describe_node(node));
    YamlReader nested(node, path + ".", source_);
    describe(nested, field);
    nested.finish();
  }

  template <class E>
  void read_enum(const std::string& path, const std::string& text, E& field) const {
    for (const auto& [e, name] : EnumNames<E>::list()) {
      if (name == text) {
        field = e;
        return;
      }
    }
    fail(path, "'" + text + "' is not one of: " + enum_choices<E>());
  }

  template <class T>
  void read_number(const std::string& path, const std::string& text, T& field) const {
    T value{};
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, value);
    const bool whole = ec == std::errc() && ptr == end;
    if constexpr (std::is_floating_point_v<T>) {
      if (!whole || !std::isfinite(value)) fail(path, "expected a finite number, got '" + text + "'");
    } else if constexpr (std::is_unsigned_v<T>) {
      if (!whole) fail(path, "expected a non-negative integer, got '" + text + "'");
    } else {
      if (!whole) fail(path, "expected an integer, got '" + text + "'");
    }
    field = value;
  }

  void read_vector(const std::string& path, const YAML::Node& node, Eigen::Vector3d& field) const {
    if (!node.IsSequence() || node.size() != 3) fail(path, "expected a list of 3 numbers, got " + describe_node(node));
    for (std::size_t i = 0; i < 3; ++i) {
      read_number(path, scalar(path, node[i], "a number"), field(static_cast<Eigen::Index>(i)));
    }
  }

  // A list of method names, or one text as `--methods` takes it ("all", "lidar,federated").
  void read_methods(const std::string& path, const YAML::Node& node, std::vector<Method>& field) const {
    std::string list;
    if (node.IsSequence()) {
      for (const auto& item : node) list += (list.empty() ? "" : ",") + scalar(path, item, "a method name");
    } else {
      list = scalar(path, node, "a list of method names");
    }
    try {
      field = parse_methods(list);
    } catch (const Error& e) {
      fail(path, e.what());
    }
  }

  const YAML::Node map_;
  std::string prefix_;
  const std::string& source_;
  std::vector<std::string> known_;
};

}  // namespace
}  // namespace config
}  // namespace fednav::pipeline

namespace fednav::pipeline {
namespace {

// The modules' own checks of what the binding's ranges cannot see (relations between fields),
// by constructing what the settings configure.
void check_with_modules(const ConfigFile& c, const std::string& source) {
  try {
    lidar::Odometry odometry(c.run.navigator.lidar);
  } catch (const Error& e) {
    throw FileError(source, std::string("section 'navigator.lidar': ") + e.what());
  }
  try {
    fusion::FederatedNavigator filter(c.run.navigator.filter, ins::InsState{});
  } catch (const Error& e) {
    throw FileError(source, std::string("section 'navigator.filter': ") + e.what());
  }
}

const char* const kHeader =
    "# fednav configuration: every setting, with its default (fednav config prints this file).\n"
    "# Sections: run and navigator (fednav run, fednav demo), registration (fednav register),\n"
    "# features (fednav features). Any key may be left out: it keeps its default. Each field is\n"
    "# documented in the header of its struct (docs/design.md, \"Configuration\").\n";

template <class T>
void write_section(std::string& out, const char* name, T& section) {
  config::YamlWriter writer(out, 0);
  writer(name, section);
}

}  // namespace

ConfigFile parse_config(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ParseError(source, static_cast<std::size_t>(e.mark.line + 1), e.msg);
  }
  ConfigFile c;
  if (root.IsNull()) return c;
  if (!root.IsMap()) throw FileError(source, "expected a mapping of sections (run, navigator, registration, features)");
  config::YamlReader reader(root, "", source);
  config::describe(reader, c);
  reader.finish();
  check_with_modules(c, source);
  return c;
}

ConfigFile read_config(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw FileError(path, "cannot open the configuration file");
  std::ostringstream text;
  text << file.rdbuf();
  return parse_config(text.str(), path);
}

RunConfig read_run_config(const std::string& path) { return read_config(path).run; }

registration::PipelineConfig read_registration_config(const std::string& path) {
  return read_config(path).registration;
}

FeaturesConfig read_features_config(const std::string& path) { return read_config(path).features; }

std::string to_yaml(const ConfigFile& config) {
  ConfigFile c = config;
  std::string out = kHeader;
  config::YamlWriter writer(out, 0);
  config::describe(writer, c);
  return out;
}

std::string to_yaml(const RunConfig& config) {
  RunConfig c = config;
  config::RunSection run{c};
  std::string out;
  write_section(out, "run", run);
  write_section(out, "navigator", c.navigator);
  return out;
}

std::string to_yaml(const registration::PipelineConfig& config) {
  registration::PipelineConfig c = config;
  std::string out;
  write_section(out, "registration", c);
  return out;
}

std::string to_yaml(const FeaturesConfig& config) {
  FeaturesConfig c = config;
  std::string out;
  write_section(out, "features", c);
  return out;
}

nlohmann::json config_json(const RunConfig& config) {
  RunConfig c = config;
  config::RunSection run{c};
  nlohmann::json out = nlohmann::json::object();
  config::JsonWriter writer(out);
  writer("run", run);
  writer("navigator", c.navigator);
  return out;
}

}  // namespace fednav::pipeline
