// Parameter files: YAML mappings read against a schema of known keys.
//
// One schema per participant names every key it accepts, its type, its default,
// its allowed range and what it means. A file with an unknown key (a typo), a value
// of the wrong type or out of range is rejected with file, line and key: a typo must
// never silently fall back to a default. Nested mappings are addressed with dotted
// keys ("lockstep.timeout_s").
#pragma once

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace autotrans::runtime {

// A configuration problem a user must fix: where it is and what is wrong.
class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string file, int line, std::string key, const std::string& message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }  // 1-based, 0 when not from a file
  const std::string& key() const { return key_; }

 private:
  std::string file_;
  int line_;
  std::string key_;
};

class ParamSchema {
 public:
  ParamSchema& number(const std::string& key, double default_value, double min, double max,
                      const std::string& doc);
  ParamSchema& integer(const std::string& key, int64_t default_value, int64_t min, int64_t max,
                       const std::string& doc);
  ParamSchema& boolean(const std::string& key, bool default_value, const std::string& doc);
  // allowed empty: any string.
  ParamSchema& text(const std::string& key, const std::string& default_value,
                    const std::vector<std::string>& allowed, const std::string& doc);

  enum class Kind { Number, Integer, Boolean, Text };
  struct Entry {
    Kind kind;
    std::variant<double, int64_t, bool, std::string> default_value;
    double min = 0, max = 0;
    std::vector<std::string> allowed;
    std::string doc;
  };
  const std::map<std::string, Entry>& entries() const { return entries_; }
  bool has(const std::string& key) const { return entries_.count(key) != 0; }
  // True when key is a prefix group of some entry ("lockstep" for "lockstep.timeout_s").
  bool is_group(const std::string& key) const;
  // The known key closest to a mistyped one, for "did you mean".
  std::string closest(const std::string& key) const;

 private:
  ParamSchema& add(const std::string& key, Entry entry);
  std::map<std::string, Entry> entries_;
};

// Values of one participant's parameters, with where each came from.
class Params {
 public:
  explicit Params(const ParamSchema& schema);

  double number(const std::string& key) const;
  int64_t integer(const std::string& key) const;
  bool boolean(const std::string& key) const;
  const std::string& text(const std::string& key) const;
  // "default", "FILE:LINE", "--set" or "env NAME".
  const std::string& origin(const std::string& key) const;

  // Reads a YAML file; throws ConfigError (file, line, key) on any problem.
  void load_file(const std::string& path);
  // Parses "key=value" (the --set syntax); origin names where it came from.
  void set_from_string(const std::string& assignment, const std::string& origin);
  void set_value(const std::string& key, const std::string& value, const std::string& origin,
                 const std::string& file, int line);

  const ParamSchema& schema() const { return schema_; }
  // The parameters as a YAML document (value and origin of each key).
  std::string describe() const;

 private:
  ParamSchema schema_;
  std::map<std::string, std::variant<double, int64_t, bool, std::string>> values_;
  std::map<std::string, std::string> origins_;
};

}  // namespace autotrans::runtime
