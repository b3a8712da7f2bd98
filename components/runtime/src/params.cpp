#include "autotrans/runtime/params.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

namespace autotrans::runtime {

namespace {

std::string where(const std::string& file, int line) {
  if (file.empty()) return "";
  return line > 0 ? file + ":" + std::to_string(line) : file;
}

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

}  // namespace

ConfigError::ConfigError(std::string file, int line, std::string key, const std::string& message)
    : std::runtime_error((file.empty() ? std::string() : where(file, line) + ": ") +
                         (key.empty() ? std::string() : "'" + key + "': ") + message),
      file_(std::move(file)),
      line_(line),
      key_(std::move(key)) {}

ParamSchema& ParamSchema::add(const std::string& key, Entry entry) {
  entries_[key] = std::move(entry);
  return *this;
}

ParamSchema& ParamSchema::number(const std::string& key, double default_value, double min,
                                 double max, const std::string& doc) {
  return add(key, Entry{Kind::Number, default_value, min, max, {}, doc});
}

ParamSchema& ParamSchema::integer(const std::string& key, int64_t default_value, int64_t min,
                                  int64_t max, const std::string& doc) {
  return add(key, Entry{Kind::Integer, default_value, static_cast<double>(min),
                        static_cast<double>(max), {}, doc});
}

ParamSchema& ParamSchema::boolean(const std::string& key, bool default_value,
                                  const std::string& doc) {
  return add(key, Entry{Kind::Boolean, default_value, 0, 0, {}, doc});
}

ParamSchema& ParamSchema::text(const std::string& key, const std::string& default_value,
                               const std::vector<std::string>& allowed, const std::string& doc) {
  return add(key, Entry{Kind::Text, default_value, 0, 0, allowed, doc});
}

bool ParamSchema::is_group(const std::string& key) const {
  const std::string prefix = key + ".";
  auto it = entries_.lower_bound(prefix);
  return it != entries_.end() && it->first.compare(0, prefix.size(), prefix) == 0;
}

std::string ParamSchema::closest(const std::string& key) const {
  std::string best;
  size_t best_distance = std::max<size_t>(3, key.size() / 3) + 1;
  for (const auto& [known, entry] : entries_) {
    const size_t distance = edit_distance(key, known);
    if (distance < best_distance) {
      best_distance = distance;
      best = known;
    }
  }
  return best;
}

Params::Params(const ParamSchema& schema) : schema_(schema) {
  for (const auto& [key, entry] : schema_.entries()) {
    values_[key] = entry.default_value;
    origins_[key] = "default";
  }
}

double Params::number(const std::string& key) const {
  auto it = values_.find(key);
  if (it == values_.end() || !std::holds_alternative<double>(it->second))
    throw ConfigError("", 0, key, "not a number parameter of this schema");
  return std::get<double>(it->second);
}

int64_t Params::integer(const std::string& key) const {
  auto it = values_.find(key);
  if (it == values_.end() || !std::holds_alternative<int64_t>(it->second))
    throw ConfigError("", 0, key, "not an integer parameter of this schema");
  return std::get<int64_t>(it->second);
}

bool Params::boolean(const std::string& key) const {
  auto it = values_.find(key);
  if (it == values_.end() || !std::holds_alternative<bool>(it->second))
    throw ConfigError("", 0, key, "not a boolean parameter of this schema");
  return std::get<bool>(it->second);
}

const std::string& Params::text(const std::string& key) const {
  auto it = values_.find(key);
  if (it == values_.end() || !std::holds_alternative<std::string>(it->second))
    throw ConfigError("", 0, key, "not a text parameter of this schema");
  return std::get<std::string>(it->second);
}

const std::string& Params::origin(const std::string& key) const {
  static const std::string unknown = "unknown";
  auto it = origins_.find(key);
  return it == origins_.end() ? unknown : it->second;
}

void Params::set_value(const std::string& key, const std::string& value, const std::string& origin,
                       const std::string& file, int line) {
  const auto& entries = schema_.entries();
  auto it = entries.find(key);
  if (it == entries.end()) {
    const std::string guess = schema_.closest(key);
    throw ConfigError(file, line, key,
                      "unknown parameter" + (guess.empty() ? std::string() : " (did you mean '" + guess + "'?)"));
  }
  const auto& entry = it->second;
  auto fail = [&](const std::string& message) { throw ConfigError(file, line, key, message); };
  switch (entry.kind) {
    case ParamSchema::Kind::Number: {
      size_t used = 0;
      double parsed = 0;
      try {
        parsed = std::stod(value, &used);
      } catch (const std::exception&) {
        fail("expected a number, got '" + value + "'");
      }
      if (used != value.size()) fail("expected a number, got '" + value + "'");
      if (!std::isfinite(parsed)) fail("must be finite, got '" + value + "'");
      if (parsed < entry.min || parsed > entry.max) {
        std::ostringstream range;
        range << "value " << parsed << " outside [" << entry.min << ", " << entry.max << "]";
        fail(range.str());
      }
      values_[key] = parsed;
      break;
    }
    case ParamSchema::Kind::Integer: {
      size_t used = 0;
      long long parsed = 0;
      try {
        parsed = std::stoll(value, &used);
      } catch (const std::exception&) {
        fail("expected an integer, got '" + value + "'");
      }
      if (used != value.size()) fail("expected an integer, got '" + value + "'");
      if (static_cast<double>(parsed) < entry.min || static_cast<double>(parsed) > entry.max) {
        std::ostringstream range;
        range << "value " << parsed << " outside [" << static_cast<int64_t>(entry.min) << ", "
              << static_cast<int64_t>(entry.max) << "]";
        fail(range.str());
      }
      values_[key] = static_cast<int64_t>(parsed);
      break;
    }
    case ParamSchema::Kind::Boolean:
      if (value == "true") {
        values_[key] = true;
      } else if (value == "false") {
        values_[key] = false;
      } else {
        fail("expected true or false, got '" + value + "'");
      }
      break;
    case ParamSchema::Kind::Text:
      if (!entry.allowed.empty() &&
          std::find(entry.allowed.begin(), entry.allowed.end(), value) == entry.allowed.end()) {
        std::string list;
        for (const auto& allowed : entry.allowed) list += (list.empty() ? "" : ", ") + allowed;
        fail("'" + value + "' is not one of: " + list);
      }
      values_[key] = value;
      break;
  }
  origins_[key] = origin;
}

void Params::set_from_string(const std::string& assignment, const std::string& origin) {
  const auto equals = assignment.find('=');
  if (equals == std::string::npos || equals == 0)
    throw ConfigError("", 0, assignment, "expected key=value");
  set_value(assignment.substr(0, equals), assignment.substr(equals + 1), origin, "", 0);
}

void Params::load_file(const std::string& path) {
  YAML::Node root;
  std::error_code not_a_directory;  // yaml-cpp opens one, then leaks as its read fails
  if (std::filesystem::is_directory(path, not_a_directory))
    throw ConfigError(path, 0, "", "cannot read the parameter file: a directory");
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ConfigError(path, 0, "", "cannot open the parameter file");
  } catch (const YAML::Exception& error) {
    throw ConfigError(path, error.mark.line + 1, "", "YAML syntax error: " + error.msg);
  } catch (const std::exception& error) {  // opened, but not readable (a directory: std::ios_base::failure)
    throw ConfigError(path, 0, "", std::string("cannot read the parameter file: ") + error.what());
  }
  if (root.IsNull()) return;  // an empty file changes nothing
  if (!root.IsMap()) throw ConfigError(path, root.Mark().line + 1, "", "expected a mapping of parameters");

  // Walk nested mappings; each leaf is a dotted key that must be in the schema.
  std::vector<std::pair<std::string, YAML::Node>> pending{{"", root}};
  while (!pending.empty()) {
    auto [prefix, node] = pending.back();
    pending.pop_back();
    for (const auto& item : node) {
      if (item.first.IsMap() || item.first.IsSequence())
        throw ConfigError(path, item.first.Mark().line + 1, prefix,
                          "a parameter name must be plain text, not a list or a mapping");
      const std::string key = prefix.empty() ? item.first.as<std::string>()
                                             : prefix + "." + item.first.as<std::string>();
      const int line = item.first.Mark().line + 1;
      if (item.second.IsMap()) {
        if (!schema_.is_group(key)) {
          const std::string guess = schema_.closest(key);
          throw ConfigError(path, line, key,
                            "unknown parameter group" +
                                (guess.empty() ? std::string() : " (did you mean '" + guess + "'?)"));
        }
        pending.emplace_back(key, item.second);
        continue;
      }
      if (!item.second.IsScalar()) {
        throw ConfigError(path, line, key, "expected a single value");
      }
      set_value(key, item.second.Scalar(), path + ":" + std::to_string(line), path, line);
    }
  }
}

std::string Params::describe() const {
  std::ostringstream out;
  for (const auto& [key, value] : values_) {
    out << key << ": ";
    std::visit([&](const auto& v) {
      if constexpr (std::is_same_v<std::decay_t<decltype(v)>, bool>) {
        out << (v ? "true" : "false");
      } else {
        out << v;
      }
    }, value);
    out << "  # " << origin(key) << "\n";
  }
  return out.str();
}

}  // namespace autotrans::runtime
