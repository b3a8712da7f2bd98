// Typed reads of YAML nodes for the tool's own file formats (launch and mission
// files): every failure is a ConfigError naming the file, the 1-based line and the
// field (prefixed by a context such as "participant 'nmpc'").
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "autotrans/runtime/params.hpp"

namespace autotrans::cli {

class YamlReader {
 public:
  YamlReader(std::string file, std::string context) : file_(std::move(file)), context_(std::move(context)) {}
  [[noreturn]] void fail(const YAML::Node& at, const std::string& field, const std::string& message) const {
    throw runtime::ConfigError(file_, at.Mark().line + 1, context_.empty() ? field : context_ + "." + field, message);
  }
  std::string text(const YAML::Node& node, const std::string& field) const {
    if (!node.IsScalar()) fail(node, field, "expected a single value");
    return node.Scalar();
  }
  std::vector<std::string> list(const YAML::Node& node, const std::string& field) const {
    if (!node.IsSequence()) fail(node, field, "expected a list");
    std::vector<std::string> values;
    for (const auto& item : node) values.push_back(text(item, field));
    return values;
  }
  double number(const YAML::Node& node, const std::string& field, double min, double max) const {
    const std::string value = text(node, field);
    char* end = nullptr;
    const double parsed = std::strtod(value.c_str(), &end);
    if (end == value.c_str() || *end != '\0' || !(parsed >= min && parsed <= max)) {
      std::ostringstream range;
      range << "expected a number in [" << min << ", " << max << "], got '" << value << "'";
      fail(node, field, range.str());
    }
    return parsed;
  }
  bool boolean(const YAML::Node& node, const std::string& field) const {
    const std::string value = text(node, field);
    if (value != "true" && value != "false") fail(node, field, "expected true or false, got '" + value + "'");
    return value == "true";
  }
  // A mapping's key as text; a key that is itself a list or a mapping fails (as<std::string>
  // would throw YAML::BadConversion, no ConfigError).
  std::string key(const YAML::Node& key_node) const {
    if (key_node.IsMap() || key_node.IsSequence())
      fail(key_node, "", "a field name must be plain text, not a list or a mapping");
    return key_node.as<std::string>();
  }
  // Fails on the first key of `map` not in `allowed`, listing the allowed ones.
  void only_keys(const YAML::Node& map, const std::set<std::string>& allowed) const {
    for (const auto& item : map) {
      const std::string key = this->key(item.first);
      if (allowed.count(key)) continue;
      std::string names;
      for (const auto& name : allowed) names += (names.empty() ? "" : ", ") + name;
      fail(item.first, key, "unknown field (fields: " + names + ")");
    }
  }

 private:
  std::string file_;
  std::string context_;
};

// Paths in a file are relative to the file's directory.
inline std::string directory_of(const std::string& path) {
  const auto slash = path.rfind('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}
inline std::string relative_to(const std::string& base_dir, const std::string& path) {
  return path.empty() || path[0] == '/' ? path : base_dir + "/" + path;
}

// Loads a YAML file; ConfigError for an unreadable file or a syntax error (with its line).
inline YAML::Node load_yaml_file(const std::string& path, const std::string& what) {
  std::error_code not_a_directory;  // yaml-cpp opens one, then leaks as its read fails
  if (std::filesystem::is_directory(path, not_a_directory))
    throw runtime::ConfigError(path, 0, "", "cannot read the " + what + ": a directory");
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw runtime::ConfigError(path, 0, "", "cannot open the " + what);
  } catch (const YAML::Exception& error) {
    throw runtime::ConfigError(path, error.mark.line + 1, "", "YAML syntax error: " + error.msg);
  } catch (const std::exception& error) {  // opened, but not readable (a directory: std::ios_base::failure)
    throw runtime::ConfigError(path, 0, "", "cannot read the " + what + ": " + error.what());
  }
}

}  // namespace autotrans::cli
