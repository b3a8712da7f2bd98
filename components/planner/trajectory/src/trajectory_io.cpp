// Reading and writing `autotrans-trajectory/1` JSON (nlohmann/json, kept out of the
// header so only this file pays its compile time).
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "autotrans/planner/trajectory.hpp"

namespace autotrans::planner {

namespace {

using nlohmann::json;
constexpr const char* kFormat = "autotrans-trajectory/1";

std::string describe(const std::string& origin, const std::string& field, const std::string& message) {
  return origin + ": '" + field + "': " + message;
}

struct Reader {
  const std::string& origin;

  [[noreturn]] void fail(const std::string& field, const std::string& message) const {
    throw TrajectoryError(origin, field, message);
  }
  const json& member(const json& object, const std::string& parent, const char* key) const {
    const std::string field = parent.empty() ? key : parent + "." + key;
    if (!object.contains(key)) fail(field, "missing");
    return object.at(key);
  }
  double number(const json& value, const std::string& field) const {
    if (!value.is_number()) fail(field, "must be a number");
    const double x = value.get<double>();
    if (!std::isfinite(x)) fail(field, "must be finite");
    return x;
  }
  std::string text(const json& value, const std::string& field) const {
    if (!value.is_string()) fail(field, "must be a string");
    return value.get<std::string>();
  }
  void stats(const json& object, const std::string& prefix, std::map<std::string, double>& out) const {
    for (const auto& [key, value] : object.items()) {
      // Stats are named by their dotted path ("time_ms.total"): a key that is empty or has
      // a dot of its own cannot be told from nesting and would not write back the same,
      // so it is ignored like any other unknown stat (found by fuzz_trajectory_json).
      if (key.empty() || key.find('.') != std::string::npos) continue;
      const std::string field = prefix.empty() ? key : prefix + "." + key;
      if (value.is_object()) {
        stats(value, field, out);
      } else if (value.is_number()) {
        out[field] = number(value, "stats." + field);
      }  // other kinds of extra keys are allowed and ignored (spec: readers ignore unknown stats)
    }
  }
};

}  // namespace

TrajectoryError::TrajectoryError(const std::string& file, const std::string& field, const std::string& message)
    : std::runtime_error(describe(file, field, message)), field_(field) {}

TrajectoryFile parse_trajectory(const std::string& text, const std::string& origin) {
  json root;
  try {
    root = json::parse(text);
  } catch (const json::exception& error) {  // a syntax error, or a number beyond double (out_of_range)
    throw TrajectoryError(origin, "", std::string("not JSON: ") + error.what());
  }
  const Reader r{origin};
  if (!root.is_object()) r.fail("", "the top level must be an object");
  const std::string format = r.text(r.member(root, "", "format"), "format");
  if (format != kFormat) r.fail("format", "is '" + format + "', expected '" + kFormat + "'");

  TrajectoryFile file;
  file.status = r.text(r.member(root, "", "status"), "status");
  if (file.status != "ok" && file.status != "failed") r.fail("status", "must be \"ok\" or \"failed\"");
  if (root.contains("reason")) file.reason = r.text(root["reason"], "reason");
  if (root.contains("scenario")) file.scenario = r.text(root["scenario"], "scenario");
  if (root.contains("backend")) file.backend = r.text(root["backend"], "backend");

  const json& pieces = r.member(root, "", "pieces");
  if (!pieces.is_array()) r.fail("pieces", "must be a list");
  if (file.status == "ok" && pieces.empty()) r.fail("pieces", "status ok needs at least one piece");
  std::vector<PolynomialPiece> parsed;
  std::size_t columns = 0;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const std::string at = "pieces[" + std::to_string(i) + "]";
    if (!pieces[i].is_object()) r.fail(at, "must be an object");
    PolynomialPiece piece;
    piece.duration = r.number(r.member(pieces[i], at, "duration"), at + ".duration");
    if (!(piece.duration > 0.0)) r.fail(at + ".duration", "must be positive");
    const json& coeffs = r.member(pieces[i], at, "coeffs");
    if (!coeffs.is_array() || coeffs.size() != 3) r.fail(at + ".coeffs", "must be 3 lists (x, y, z)");
    for (std::size_t k = 0; k < 3; ++k) {
      const std::string axis = at + ".coeffs[" + std::to_string(k) + "]";
      if (!coeffs[k].is_array()) r.fail(axis, "must be a list");
      if (k == 0) {
        columns = coeffs[0].size();
        if (i == 0 && columns < 6) r.fail(axis, "degree must be at least 5 (6 coefficients)");
        if (i > 0 && columns != static_cast<std::size_t>(parsed.front().coefficients.cols())) {
          r.fail(axis, "has another degree than pieces[0]");
        }
        piece.coefficients.resize(3, static_cast<Eigen::Index>(columns));
      }
      if (coeffs[k].size() != columns) r.fail(axis, "must have as many coefficients as axis 0");
      for (std::size_t j = 0; j < columns; ++j) {
        piece.coefficients(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(j)) =
            r.number(coeffs[k][j], axis + "[" + std::to_string(j) + "]");
      }
    }
    parsed.push_back(std::move(piece));
  }
  file.trajectory = PayloadTrajectory(std::move(parsed));

  if (root.contains("yaw")) {
    const json& yaw = root["yaw"];
    if (!yaw.is_object()) r.fail("yaw", "must be an object");
    file.yaw.mode = r.text(r.member(yaw, "yaw", "mode"), "yaw.mode");
    if (file.yaw.mode != "constant") r.fail("yaw.mode", "format 1 knows only \"constant\"");
    file.yaw.value = r.number(r.member(yaw, "yaw", "value"), "yaw.value");
  }
  if (root.contains("stats")) {
    if (!root["stats"].is_object()) r.fail("stats", "must be an object");
    r.stats(root["stats"], "", file.stats);
  }
  if (root.contains("vehicle")) {
    const json& vehicle = root["vehicle"];
    if (!vehicle.is_object()) r.fail("vehicle", "must be an object");
    for (const auto& [key, value] : vehicle.items()) file.vehicle[key] = r.number(value, "vehicle." + key);
  }
  return file;
}

std::string format_trajectory(const TrajectoryFile& file) {
  json root;
  root["format"] = kFormat;
  root["status"] = file.status;
  root["reason"] = file.reason;
  root["scenario"] = file.scenario;
  root["backend"] = file.backend;
  json pieces = json::array();
  for (const PolynomialPiece& piece : file.trajectory.pieces()) {
    json coeffs = json::array();
    for (int k = 0; k < 3; ++k) {
      json axis = json::array();
      for (Eigen::Index j = 0; j < piece.coefficients.cols(); ++j) axis.push_back(piece.coefficients(k, j));
      coeffs.push_back(std::move(axis));
    }
    pieces.push_back({{"duration", piece.duration}, {"coeffs", std::move(coeffs)}});
  }
  root["pieces"] = std::move(pieces);
  if (!std::isfinite(file.yaw.value)) throw std::invalid_argument("trajectory: yaw.value is not finite");
  root["yaw"] = {{"mode", file.yaw.mode}, {"value", file.yaw.value}};
  json stats = json::object();
  for (const auto& [key, value] : file.stats) {
    if (!std::isfinite(value)) throw std::invalid_argument("trajectory: stats." + key + " is not finite");
    json* node = &stats;
    std::size_t begin = 0;
    for (std::size_t dot = key.find('.'); dot != std::string::npos; dot = key.find('.', begin)) {
      node = &(*node)[key.substr(begin, dot - begin)];
      begin = dot + 1;
    }
    (*node)[key.substr(begin)] = value;
  }
  root["stats"] = std::move(stats);
  if (!file.vehicle.empty()) {
    json vehicle = json::object();
    for (const auto& [key, value] : file.vehicle) {
      if (!std::isfinite(value)) throw std::invalid_argument("trajectory: vehicle." + key + " is not finite");
      vehicle[key] = value;
    }
    root["vehicle"] = std::move(vehicle);
  }
  return root.dump(1) + "\n";
}

TrajectoryFile read_trajectory_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw TrajectoryError(path, "", "cannot open the file");
  std::stringstream text;
  text << in.rdbuf();
  return parse_trajectory(text.str(), path);
}

void write_trajectory_file(const std::string& path, const TrajectoryFile& file) {
  const std::string text = format_trajectory(file);  // throws before anything is written
  const std::string temporary = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(temporary, std::ios::trunc);
    out << text;
    out.flush();
    if (!out) {
      std::remove(temporary.c_str());
      throw TrajectoryError(path, "", "cannot write the file");
    }
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    std::remove(temporary.c_str());
    throw TrajectoryError(path, "", "cannot move the written file into place");
  }
}

}  // namespace autotrans::planner
