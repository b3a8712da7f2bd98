#include "autotrans/scenario/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

namespace autotrans::scenario {

namespace fs = std::filesystem;

namespace {

std::string where(const std::string& file, int line) {
  if (file.empty()) return "";
  return line > 0 ? file + ":" + std::to_string(line) : file;
}

// Where each key of a loaded file was, so checks after parsing can name the line.
using KeyLines = std::map<std::string, int>;

// Reads the YAML tree into a Scenario, checking structure and types; records the
// line of every key it reads.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(int line, const std::string& key, const std::string& message) const {
    throw ScenarioError(file_, line, key, message);
  }

  static int line_of(const YAML::Node& node) { return node.Mark().line + 1; }

  struct Field {
    YAML::Node value;
    int line = 0;  // of the key
  };

  // The keys of one mapping, each checked against `allowed`.
  class Fields {
   public:
    Fields(const Reader& reader, std::string path, int line) :
        reader_(reader), path_(std::move(path)), line_(line) {}

    const Field* find(const std::string& name) const {
      auto it = fields_.find(name);
      return it == fields_.end() ? nullptr : &it->second;
    }
    const Field& require(const std::string& name) const {
      const Field* field = find(name);
      if (field == nullptr) reader_.fail(line_, key(name), "missing required key");
      return *field;
    }
    std::string key(const std::string& name) const {
      return path_.empty() ? name : path_ + "." + name;
    }
    const std::string& path() const { return path_; }
    int line() const { return line_; }
    std::map<std::string, Field>& all() { return fields_; }

   private:
    const Reader& reader_;
    std::string path_;
    int line_;
    std::map<std::string, Field> fields_;
  };

  Fields mapping(const YAML::Node& node, const std::string& path, int line,
                 std::initializer_list<const char*> allowed) {
    if (!node.IsMap()) fail(line, path, "expected a mapping" + got(node));
    Fields fields(*this, path, line);
    for (const auto& item : node) {
      if (!item.first.IsScalar()) fail(line_of(item.first), path, "keys must be plain text");
      const std::string name = item.first.Scalar();
      const int key_line = line_of(item.first);
      const std::string key = fields.key(name);
      bool known = false;
      std::string list;
      for (const char* candidate : allowed) {
        known = known || name == candidate;
        list += (list.empty() ? "" : ", ") + std::string(candidate);
      }
      if (!known) fail(key_line, key, "unknown key (expected one of: " + list + ")");
      if (fields.find(name) != nullptr) fail(key_line, key, "duplicate key");
      fields.all()[name] = Field{item.second, key_line};
      lines_[key] = key_line;
    }
    return fields;
  }

  static std::string got(const YAML::Node& node) {
    if (!node.IsDefined() || node.IsNull()) return ", got nothing";
    if (node.IsMap()) return ", got a mapping";
    if (node.IsSequence()) return ", got a list";
    return ", got '" + node.Scalar() + "'";
  }

  double number(const Field& field, const std::string& key) const {
    return number_node(field.value, key, field.line);
  }

  double number_node(const YAML::Node& node, const std::string& key, int line) const {
    if (!node.IsScalar()) fail(line, key, "expected a number" + got(node));
    if (node.Tag() == "!") fail(line, key, "expected a number, got the quoted text '" +
                                              node.Scalar() + "'");
    std::string text = node.Scalar();
    static const char* const kNonFinite[] = {".inf", "+.inf", "-.inf", ".Inf", "+.Inf", "-.Inf",
                                             ".INF", "+.INF", "-.INF", ".nan", ".NaN", ".NAN"};
    for (const char* special : kNonFinite) {
      if (text == special) fail(line, key, "must be finite, got '" + text + "'");
    }
    const char* begin = text.data();
    const char* end = text.data() + text.size();
    if (begin != end && *begin == '+') ++begin;
    double value = 0.0;
    const auto [stop, error] = std::from_chars(begin, end, value);
    if (error != std::errc() || stop != end || begin == end) {
      fail(line, key, "expected a number, got '" + text + "'");
    }
    if (!std::isfinite(value)) fail(line, key, "must be finite, got '" + text + "'");
    return value;
  }

  std::uint64_t unsigned_integer(const Field& field, const std::string& key) const {
    const YAML::Node& node = field.value;
    if (!node.IsScalar() || node.Tag() == "!") {
      fail(field.line, key, "expected a non-negative integer" + got(node));
    }
    const std::string& text = node.Scalar();
    std::uint64_t value = 0;
    const auto [stop, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (error != std::errc() || stop != text.data() + text.size() || text.empty()) {
      fail(field.line, key, "expected a non-negative integer, got '" + text + "'");
    }
    return value;
  }

  std::string text(const Field& field, const std::string& key) const {
    if (!field.value.IsScalar()) fail(field.line, key, "expected text" + got(field.value));
    return field.value.Scalar();
  }

  template <int N>
  Eigen::Matrix<double, N, 1> vector(const Field& field, const std::string& key) const {
    const char* shape = N == 2 ? "[x, y]" : "[x, y, z]";
    if (!field.value.IsSequence() || field.value.size() != static_cast<std::size_t>(N)) {
      fail(field.line, key, "expected a list of " + std::to_string(N) + " numbers " + shape +
                                got_sequence(field.value));
    }
    Eigen::Matrix<double, N, 1> value;
    for (int i = 0; i < N; ++i) {
      const YAML::Node element = field.value[static_cast<std::size_t>(i)];
      value[i] = number_node(element, key + "[" + std::to_string(i) + "]", line_of(element));
    }
    return value;
  }

  // [lo, hi] pairs (a cylinder's z).
  std::pair<double, double> pair(const Field& field, const std::string& key) const {
    const Eigen::Vector2d value = vector<2>(field, key);
    return {value[0], value[1]};
  }

  static std::string got_sequence(const YAML::Node& node) {
    if (node.IsSequence()) return ", got " + std::to_string(node.size()) + " items";
    return got(node);
  }

  const std::string& file() const { return file_; }
  const KeyLines& lines() const { return lines_; }

 private:
  std::string file_;
  KeyLines lines_;
};

RestState read_rest_state(Reader& reader, const Reader::Field& field, const std::string& path) {
  auto fields = reader.mapping(field.value, path, field.line, {"payload", "yaw"});
  RestState state;
  state.payload = reader.vector<3>(fields.require("payload"), fields.key("payload"));
  if (const auto* yaw = fields.find("yaw")) state.yaw = reader.number(*yaw, fields.key("yaw"));
  return state;
}

Obstacle read_obstacle(Reader& reader, const YAML::Node& item, const std::string& path,
                       const fs::path& directory) {
  const int item_line = Reader::line_of(item);
  if (!item.IsMap() || item.size() != 1) {
    std::string found;
    if (item.IsMap()) {
      for (const auto& entry : item) {
        found += (found.empty() ? "" : ", ") + entry.first.Scalar();
      }
      found = ", got " + std::to_string(item.size()) + " keys" +
              (found.empty() ? std::string() : " (" + found + ")");
    } else {
      found = Reader::got(item);
    }
    reader.fail(item_line, path,
                "each obstacle has exactly one key: box, cylinder, sphere or octomap" + found);
  }
  auto top = reader.mapping(item, path, item_line, {"box", "cylinder", "sphere", "octomap"});
  const auto& [kind, field] = *top.all().begin();
  const std::string key = top.key(kind);
  if (kind == "box") {
    auto fields = reader.mapping(field.value, key, field.line, {"min", "max", "center", "size", "yaw"});
    const bool corners = fields.find("min") != nullptr || fields.find("max") != nullptr;
    const bool centred = fields.find("center") != nullptr || fields.find("size") != nullptr ||
                         fields.find("yaw") != nullptr;
    if (corners && centred) {
      reader.fail(field.line, key, "a box is either {min, max} or {center, size, yaw}, not both");
    }
    if (corners) {
      return AxisAlignedBox{reader.vector<3>(fields.require("min"), fields.key("min")),
                            reader.vector<3>(fields.require("max"), fields.key("max"))};
    }
    if (!centred) reader.fail(field.line, key, "a box needs {min, max} or {center, size}");
    TurnedBox box;
    box.center = reader.vector<3>(fields.require("center"), fields.key("center"));
    box.size = reader.vector<3>(fields.require("size"), fields.key("size"));
    if (const auto* yaw = fields.find("yaw")) box.yaw_deg = reader.number(*yaw, fields.key("yaw"));
    return box;
  }
  if (kind == "cylinder") {
    auto fields = reader.mapping(field.value, key, field.line, {"center", "radius", "z"});
    Cylinder cylinder;
    cylinder.center = reader.vector<2>(fields.require("center"), fields.key("center"));
    cylinder.radius = reader.number(fields.require("radius"), fields.key("radius"));
    std::tie(cylinder.z_min, cylinder.z_max) = reader.pair(fields.require("z"), fields.key("z"));
    return cylinder;
  }
  if (kind == "sphere") {
    auto fields = reader.mapping(field.value, key, field.line, {"center", "radius"});
    return Sphere{reader.vector<3>(fields.require("center"), fields.key("center")),
                  reader.number(fields.require("radius"), fields.key("radius"))};
  }
  auto fields = reader.mapping(field.value, key, field.line, {"file", "offset"});
  OctomapFile octomap;
  const std::string written = reader.text(fields.require("file"), fields.key("file"));
  if (written.empty()) reader.fail(fields.require("file").line, fields.key("file"), "must not be empty");
  octomap.file = (directory / written).lexically_normal().string();
  if (const auto* offset = fields.find("offset")) {
    octomap.offset = reader.vector<3>(*offset, fields.key("offset"));
  }
  return octomap;
}

std::string format_vector(const double* values, int n);

// The rules a well-formed Scenario obeys beyond types; `line_of` maps a key to its line.
void check_scenario(const Scenario& scenario, const std::string& file,
                    const std::function<int(const std::string&)>& line_of) {
  auto fail = [&](const std::string& key, const std::string& message) {
    throw ScenarioError(file, line_of(key), key, message);
  };
  auto finite = [&](const auto& values, const std::string& key) {
    if (!values.allFinite()) fail(key, "must be finite");
  };
  auto positive = [&](double value, const std::string& key) {
    if (!std::isfinite(value)) fail(key, "must be finite");
    if (!(value > 0.0)) fail(key, "must be positive, got " + format_vector(&value, 1));
  };
  auto below = [&](const auto& lo, const auto& hi, const std::string& key,
                   const std::string& what) {
    for (int i = 0; i < lo.size(); ++i) {
      if (!(lo[i] < hi[i])) fail(key, what);
    }
  };

  if (scenario.format != kFormat) {
    fail("format", "expected '" + std::string(kFormat) + "', got '" + scenario.format + "'");
  }
  if (scenario.name.empty()) fail("name", "must not be empty");
  finite(scenario.bounds.min, "bounds.min");
  finite(scenario.bounds.max, "bounds.max");
  below(scenario.bounds.min, scenario.bounds.max, "bounds.max",
        "must be above bounds.min on every axis");
  const auto inside_bounds = [&](const RestState& state, const std::string& path) {
    finite(state.payload, path + ".payload");
    if (!std::isfinite(state.yaw)) fail(path + ".yaw", "must be finite");
    for (int i = 0; i < 3; ++i) {
      if (state.payload[i] < scenario.bounds.min[i] || state.payload[i] > scenario.bounds.max[i]) {
        fail(path + ".payload", "outside bounds " +
                                    format_vector(scenario.bounds.min.data(), 3) + " .. " +
                                    format_vector(scenario.bounds.max.data(), 3));
      }
    }
  };
  inside_bounds(scenario.start, "start");
  inside_bounds(scenario.goal, "goal");
  if (scenario.limits.v_max) positive(*scenario.limits.v_max, "limits.v_max");
  if (scenario.limits.a_max) positive(*scenario.limits.a_max, "limits.a_max");
  if (scenario.vehicle) {
    std::error_code error;
    if (!fs::is_regular_file(fs::path(*scenario.vehicle), error)) fail("vehicle", "no such file: " + *scenario.vehicle);
  }

  for (std::size_t index = 0; index < scenario.obstacles.size(); ++index) {
    const Obstacle& obstacle = scenario.obstacles[index];
    const std::string path =
        "obstacles[" + std::to_string(index) + "]." + kind_name(obstacle);
    if (const auto* box = std::get_if<AxisAlignedBox>(&obstacle)) {
      finite(box->min, path + ".min");
      finite(box->max, path + ".max");
      below(box->min, box->max, path + ".max", "must be above min on every axis");
    } else if (const auto* turned = std::get_if<TurnedBox>(&obstacle)) {
      finite(turned->center, path + ".center");
      for (int i = 0; i < 3; ++i) positive(turned->size[i], path + ".size");
      if (!std::isfinite(turned->yaw_deg)) fail(path + ".yaw", "must be finite");
    } else if (const auto* cylinder = std::get_if<Cylinder>(&obstacle)) {
      finite(cylinder->center, path + ".center");
      positive(cylinder->radius, path + ".radius");
      if (!std::isfinite(cylinder->z_min) || !std::isfinite(cylinder->z_max)) {
        fail(path + ".z", "must be finite");
      }
      if (!(cylinder->z_min < cylinder->z_max)) fail(path + ".z", "expected [lo, hi] with lo < hi");
    } else if (const auto* sphere = std::get_if<Sphere>(&obstacle)) {
      finite(sphere->center, path + ".center");
      positive(sphere->radius, path + ".radius");
    } else if (const auto* octomap = std::get_if<OctomapFile>(&obstacle)) {
      finite(octomap->offset, path + ".offset");
      const fs::path octree(octomap->file);
      const std::string extension = octree.extension().string();
      if (extension != ".bt" && extension != ".ot") {
        fail(path + ".file", "expected an OcTree file ending in .bt or .ot, got '" +
                                 octomap->file + "'");
      }
      std::error_code error;
      if (!fs::is_regular_file(octree, error)) fail(path + ".file", "no such file: " + octomap->file);
    }
  }
}

// Shortest text that reads back to the same double.
std::string format_number(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string format_vector(const double* values, int n) {
  std::string text = n == 1 ? "" : "[";
  for (int i = 0; i < n; ++i) text += (i ? ", " : "") + format_number(values[i]);
  return text + (n == 1 ? "" : "]");
}

// A YAML double-quoted string.
std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (byte < 0x20 || byte == 0x7f) {
      static const char* const kHex = "0123456789abcdef";
      out += "\\x";
      out += kHex[byte >> 4];
      out += kHex[byte & 0xf];
    } else {
      out += c;
    }
  }
  return out + "\"";
}

}  // namespace

ScenarioError::ScenarioError(std::string file, int line, std::string key,
                             const std::string& message)
    : std::runtime_error((file.empty() ? std::string() : where(file, line) + ": ") +
                         (key.empty() ? std::string() : "'" + key + "': ") + message),
      file_(std::move(file)),
      line_(line),
      key_(std::move(key)) {}

Obstacle::Obstacle(const Obstacle& other) = default;
Obstacle::Obstacle(Obstacle&& other) noexcept = default;
Obstacle& Obstacle::operator=(const Obstacle& other) = default;
Obstacle& Obstacle::operator=(Obstacle&& other) noexcept = default;
Obstacle::~Obstacle() = default;

const char* kind_name(const Obstacle& obstacle) {
  switch (obstacle.index()) {
    case 0:
    case 1:
      return "box";
    case 2:
      return "cylinder";
    case 3:
      return "sphere";
    default:
      return "octomap";
  }
}

Scenario load_scenario(const std::string& path) {
  YAML::Node root;
  std::error_code not_a_directory;  // yaml-cpp opens one, then leaks as its read fails
  if (fs::is_directory(path, not_a_directory))
    throw ScenarioError(path, 0, "", "cannot read the scenario file: a directory");
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ScenarioError(path, 0, "", "cannot open the scenario file");
  } catch (const YAML::Exception& error) {
    throw ScenarioError(path, error.mark.line + 1, "", "YAML syntax error: " + error.msg);
  } catch (const std::exception& error) {  // opened, but not readable (a directory: std::ios_base::failure)
    throw ScenarioError(path, 0, "", std::string("cannot read the scenario file: ") + error.what());
  }
  Reader reader(path);
  if (!root.IsMap()) reader.fail(root.IsDefined() && !root.IsNull() ? Reader::line_of(root) : 1, "",
                                 "expected a mapping (a scenario file)" + Reader::got(root));
  auto fields = reader.mapping(root, "", 1,
                               {"format", "name", "seed", "bounds", "start", "goal", "limits", "vehicle",
                                "obstacles"});
  Scenario scenario;
  scenario.format = reader.text(fields.require("format"), "format");
  if (scenario.format != kFormat) {
    reader.fail(fields.require("format").line, "format",
                "expected '" + std::string(kFormat) + "', got '" + scenario.format + "'");
  }
  scenario.name = reader.text(fields.require("name"), "name");
  if (const auto* seed = fields.find("seed")) scenario.seed = reader.unsigned_integer(*seed, "seed");

  const auto& bounds_field = fields.require("bounds");
  auto bounds = reader.mapping(bounds_field.value, "bounds", bounds_field.line, {"min", "max"});
  scenario.bounds.min = reader.vector<3>(bounds.require("min"), "bounds.min");
  scenario.bounds.max = reader.vector<3>(bounds.require("max"), "bounds.max");

  scenario.start = read_rest_state(reader, fields.require("start"), "start");
  scenario.goal = read_rest_state(reader, fields.require("goal"), "goal");

  if (const auto* limits_field = fields.find("limits")) {
    auto limits = reader.mapping(limits_field->value, "limits", limits_field->line,
                                 {"v_max", "a_max"});
    if (const auto* v = limits.find("v_max")) scenario.limits.v_max = reader.number(*v, "limits.v_max");
    if (const auto* a = limits.find("a_max")) scenario.limits.a_max = reader.number(*a, "limits.a_max");
  }

  const fs::path directory = fs::absolute(fs::path(path)).parent_path();
  if (const auto* vehicle = fields.find("vehicle")) {
    const std::string written = reader.text(*vehicle, "vehicle");
    if (written.empty()) reader.fail(vehicle->line, "vehicle", "must not be empty");
    scenario.vehicle = (directory / written).lexically_normal().string();
  }
  std::map<std::string, int> item_lines;
  if (const auto* obstacles = fields.find("obstacles")) {
    if (!obstacles->value.IsNull()) {
      if (!obstacles->value.IsSequence()) {
        reader.fail(obstacles->line, "obstacles", "expected a list" + Reader::got(obstacles->value));
      }
      std::size_t index = 0;
      for (const auto& item : obstacles->value) {
        const std::string item_path = "obstacles[" + std::to_string(index++) + "]";
        scenario.obstacles.push_back(read_obstacle(reader, item, item_path, directory));
      }
    }
  }

  // Semantic checks name the line of the key, or of the closest enclosing key read.
  const KeyLines& lines = reader.lines();
  check_scenario(scenario, path, [&](const std::string& key) {
    std::string probe = key;
    while (!probe.empty()) {
      auto it = lines.find(probe);
      if (it != lines.end()) return it->second;
      const auto cut = probe.find_last_of(".[");
      probe = cut == std::string::npos ? std::string() : probe.substr(0, cut);
    }
    return 1;
  });
  return scenario;
}

void validate_scenario(const Scenario& scenario) {
  check_scenario(scenario, "", [](const std::string&) { return 0; });
}

void save_scenario(const Scenario& scenario, const std::string& path) {
  validate_scenario(scenario);
  const fs::path directory = fs::absolute(fs::path(path)).parent_path().lexically_normal();
  std::ostringstream out;
  auto vec = [](const auto& v) { return format_vector(v.data(), static_cast<int>(v.size())); };
  out << "format: " << scenario.format << "\n";
  out << "name: " << quoted(scenario.name) << "\n";
  if (scenario.seed) out << "seed: " << *scenario.seed << "\n";
  out << "bounds:\n  min: " << vec(scenario.bounds.min) << "\n  max: " << vec(scenario.bounds.max)
      << "\n";
  for (const auto& [key, state] : {std::pair{"start", &scenario.start}, {"goal", &scenario.goal}}) {
    out << key << ":\n  payload: " << vec(state->payload) << "\n  yaw: " << format_number(state->yaw)
        << "\n";
  }
  if (scenario.limits.v_max || scenario.limits.a_max) {
    out << "limits:\n";
    if (scenario.limits.v_max) out << "  v_max: " << format_number(*scenario.limits.v_max) << "\n";
    if (scenario.limits.a_max) out << "  a_max: " << format_number(*scenario.limits.a_max) << "\n";
  }
  if (scenario.vehicle) {
    const fs::path target = fs::absolute(fs::path(*scenario.vehicle)).lexically_normal();
    out << "vehicle: " << quoted(target.lexically_relative(directory).string()) << "\n";
  }
  out << "obstacles:" << (scenario.obstacles.empty() ? " []" : "") << "\n";
  for (const Obstacle& obstacle : scenario.obstacles) {
    out << "  - ";
    if (const auto* box = std::get_if<AxisAlignedBox>(&obstacle)) {
      out << "box: {min: " << vec(box->min) << ", max: " << vec(box->max) << "}";
    } else if (const auto* turned = std::get_if<TurnedBox>(&obstacle)) {
      out << "box: {center: " << vec(turned->center) << ", size: " << vec(turned->size)
          << ", yaw: " << format_number(turned->yaw_deg) << "}";
    } else if (const auto* cylinder = std::get_if<Cylinder>(&obstacle)) {
      const double z[2] = {cylinder->z_min, cylinder->z_max};
      out << "cylinder: {center: " << vec(cylinder->center)
          << ", radius: " << format_number(cylinder->radius) << ", z: " << format_vector(z, 2)
          << "}";
    } else if (const auto* sphere = std::get_if<Sphere>(&obstacle)) {
      out << "sphere: {center: " << vec(sphere->center)
          << ", radius: " << format_number(sphere->radius) << "}";
    } else if (const auto* octomap = std::get_if<OctomapFile>(&obstacle)) {
      const fs::path target = fs::absolute(fs::path(octomap->file)).lexically_normal();
      out << "octomap: {file: " << quoted(target.lexically_relative(directory).string())
          << ", offset: " << vec(octomap->offset) << "}";
    }
    out << "\n";
  }
  std::ofstream file(path, std::ios::trunc);
  if (!file) throw ScenarioError(path, 0, "", "cannot write the scenario file");
  file << out.str();
  file.close();
  if (!file) throw ScenarioError(path, 0, "", "cannot write the scenario file");
}

}  // namespace autotrans::scenario
