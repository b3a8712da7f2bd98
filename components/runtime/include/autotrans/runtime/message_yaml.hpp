// YAML text for every contract type, generated from the IDL reflection: what
// `autotrans topic echo` prints and what `autotrans topic pub` reads.
//
// to_yaml() writes every field; numbers are written in the shortest form that reads
// back to the same double, so echo | pub reproduces a sample exactly.
// from_yaml() fills the fields the YAML names and leaves the others as they were;
// an unknown field, a wrong type or a wrong array length is a ConfigError naming the
// field path and the line.
#pragma once

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cstdint>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>

#include <fastrtps/utils/fixed_size_string.hpp>

#include "autotrans/runtime/params.hpp"
#include "autotrans_reflect.hpp"

namespace autotrans::runtime {

namespace detail {

// A bounded IDL string (string<N>), as fastddsgen generates it.
template <class T> struct IsBoundedString : std::false_type {};
template <size_t N> struct IsBoundedString<eprosima::fastrtps::fixed_string<N>> : std::true_type {};

template <class T>
std::string scalar_text(const T& value) {
  if constexpr (std::is_same_v<T, bool>) {
    return value ? "true" : "false";
  } else if constexpr (IsBoundedString<T>::value) {
    return scalar_text(value.to_string());
  } else if constexpr (std::is_same_v<T, std::string>) {
    // Control characters as YAML escapes: written raw, a line break inside the quotes reads
    // back as a space and others are lost or refused.
    std::string quoted = "\"";
    for (char c : value) {
      const auto byte = static_cast<unsigned char>(c);
      if (c == '"' || c == '\\') {
        quoted += '\\';
        quoted += c;
      } else if (byte < 0x20 || byte == 0x7f) {
        static constexpr char kHex[] = "0123456789abcdef";
        quoted += "\\x";
        quoted += kHex[byte >> 4];
        quoted += kHex[byte & 0xf];
      } else {
        quoted += c;
      }
    }
    return quoted + "\"";
  } else if constexpr (reflect::IsEnum<T>::value) {
    const int index = static_cast<int>(value);
    return index >= 0 && index < reflect::enum_count(value) ? reflect::enum_names(value)[index]
                                                             : std::to_string(index);
  } else if constexpr (std::is_floating_point_v<T>) {
    char buffer[64];
    auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
    std::string text(buffer, result.ptr);
    if (text == "inf") return ".inf";
    if (text == "-inf") return "-.inf";
    if (text == "nan" || text == "-nan") return ".nan";
    return text;
  } else if constexpr (std::is_same_v<T, uint8_t> || std::is_same_v<T, int8_t>) {
    return std::to_string(static_cast<int>(value));
  } else {
    return std::to_string(value);
  }
}

struct YamlWriter {
  std::ostringstream out;
  int indent = 0;

  void pad() { out << std::string(static_cast<size_t>(indent), ' '); }

  template <class T>
  void field(const char* name, const T& value) {
    pad();
    if constexpr (reflect::IsStruct<T>::value) {
      out << name << ":\n";
      indent += 2;
      reflect::visit_fields(value, *this);
      indent -= 2;
    } else {
      out << name << ": " << scalar_text(value) << "\n";
    }
  }
  template <class Container>
  void elements(const char* name, const Container& values) {
    using T = std::decay_t<decltype(*values.begin())>;
    pad();
    out << name << ":";
    if constexpr (reflect::IsStruct<T>::value) {
      if (values.empty()) out << " []";
      out << "\n";
      for (const auto& value : values) {
        pad();
        out << "  -\n";
        indent += 4;
        reflect::visit_fields(value, *this);
        indent -= 4;
      }
    } else {
      out << " [";
      bool first = true;
      for (const auto& value : values) {
        out << (first ? "" : ", ") << scalar_text(value);
        first = false;
      }
      out << "]\n";
    }
  }
  template <class T, size_t N>
  void array(const char* name, const std::array<T, N>& values) { elements(name, values); }
  template <class T>
  void sequence(const char* name, const std::vector<T>& values) { elements(name, values); }
};

struct YamlReader {
  const YAML::Node& node;
  std::string path;
  std::string origin;
  std::set<std::string> seen;

  int line_of(const YAML::Node& n) const { return n.Mark().line + 1; }
  [[noreturn]] void fail(const YAML::Node& at, const std::string& key, const std::string& message) const {
    throw ConfigError(origin, line_of(at), key, message);
  }
  std::string child_path(const std::string& name) const { return path.empty() ? name : path + "." + name; }

  template <class T>
  void read_value(const YAML::Node& value, const std::string& where, T& out) const {
    if constexpr (reflect::IsStruct<T>::value) {
      if (!value.IsMap()) fail(value, where, "expected a mapping");
      read_struct(value, where, origin, out);
    } else {
      if (!value.IsScalar()) fail(value, where, "expected a single value");
      const std::string& text = value.Scalar();
      if constexpr (std::is_same_v<T, std::string>) {
        out = text;
      } else if constexpr (detail::IsBoundedString<T>::value) {
        // Never truncated silently: a longer text is refused with its length.
        if (text.size() > T::max_size)
          fail(value, where, "at most " + std::to_string(T::max_size) + " bytes, got " + std::to_string(text.size()));
        out = text;
      } else if constexpr (std::is_same_v<T, bool>) {
        if (text != "true" && text != "false") fail(value, where, "expected true or false, got '" + text + "'");
        out = text == "true";
      } else if constexpr (reflect::IsEnum<T>::value) {
        for (int i = 0; i < reflect::enum_count(out); ++i) {
          if (text == reflect::enum_names(out)[i]) {
            out = static_cast<T>(i);
            return;
          }
        }
        std::string names;
        for (int i = 0; i < reflect::enum_count(out); ++i) names += std::string(i ? ", " : "") + reflect::enum_names(out)[i];
        fail(value, where, "'" + text + "' is not one of: " + names);
      } else if constexpr (std::is_floating_point_v<T>) {
        try {
          out = value.as<T>();
        } catch (const YAML::Exception&) {
          fail(value, where, "expected a number, got '" + text + "'");
        }
      } else {
        // Integers: yaml-cpp reads uint8_t as a character, so go through 64 bits.
        using Wide = std::conditional_t<std::is_signed_v<T>, long long, unsigned long long>;
        Wide wide{};
        auto result = std::from_chars(text.data(), text.data() + text.size(), wide);
        if (result.ec != std::errc() || result.ptr != text.data() + text.size() ||
            wide < static_cast<Wide>(std::numeric_limits<T>::min()) ||
            wide > static_cast<Wide>(std::numeric_limits<T>::max()))
          fail(value, where, "expected an integer in range, got '" + text + "'");
        out = static_cast<T>(wide);
      }
    }
  }

  template <class T>
  void field(const char* name, T& value) {
    seen.insert(name);
    if (const YAML::Node child = node[name]) read_value(child, child_path(name), value);
  }
  template <class T, size_t N>
  void array(const char* name, std::array<T, N>& values) {
    seen.insert(name);
    const YAML::Node child = node[name];
    if (!child) return;
    if (!child.IsSequence() || child.size() != N)
      fail(child, child_path(name), "expected a list of " + std::to_string(N) + " values");
    for (size_t i = 0; i < N; ++i) read_value(child[i], child_path(name) + "[" + std::to_string(i) + "]", values[i]);
  }
  template <class T>
  void sequence(const char* name, std::vector<T>& values) {
    seen.insert(name);
    const YAML::Node child = node[name];
    if (!child) return;
    if (!child.IsSequence()) fail(child, child_path(name), "expected a list");
    values.assign(child.size(), T{});
    for (size_t i = 0; i < child.size(); ++i)
      read_value(child[i], child_path(name) + "[" + std::to_string(i) + "]", values[i]);
  }

  template <class T>
  static void read_struct(const YAML::Node& node, const std::string& path, const std::string& origin, T& out) {
    YamlReader reader{node, path, origin, {}};
    reflect::visit_fields(out, reader);
    for (const auto& item : node) {
      if (item.first.IsMap() || item.first.IsSequence())
        reader.fail(item.first, path, "a field name must be plain text, not a list or a mapping");
      const std::string key = item.first.as<std::string>();
      if (!reader.seen.count(key)) {
        std::string known;
        for (const auto& name : reader.seen) known += (known.empty() ? "" : ", ") + name;
        reader.fail(item.first, reader.child_path(key),
                    std::string("unknown field of ") + reflect::TypeName<T>::short_name + " (fields: " + known + ")");
      }
    }
  }
};

}  // namespace detail

template <class T>
std::string to_yaml(const T& sample) {
  detail::YamlWriter writer;
  reflect::visit_fields(sample, writer);
  return writer.out.str();
}

// origin names the text's source in errors ("command line", a file name).
template <class T>
void from_yaml(const std::string& text, const std::string& origin, T& sample) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& error) {
    throw ConfigError(origin, error.mark.line + 1, "", "YAML syntax error: " + error.msg);
  }
  if (root.IsNull()) return;
  if (!root.IsMap()) throw ConfigError(origin, root.Mark().line + 1, "", "expected a mapping of fields");
  detail::YamlReader::read_struct(root, "", origin, sample);
}

}  // namespace autotrans::runtime
