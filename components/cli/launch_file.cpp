#include "launch_file.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>

#include "autotrans/runtime/params.hpp"
#include "yaml_reader.hpp"

namespace autotrans::cli {

namespace fs = std::filesystem;

using runtime::ConfigError;

const char* to_string(Respawn respawn) {
  switch (respawn) {
    case Respawn::Never: return "never";
    case Respawn::OnFailure: return "on-failure";
    case Respawn::Always: return "always";
  }
  return "?";
}

double RespawnBackoff::next_delay_s(double respawn_delay_s, double ran_s) {
  if (ran_s >= kStable_s) short_runs_ = 0;
  const double first = std::max(respawn_delay_s, kFloor_s);
  const double delay = std::min(std::ldexp(first, short_runs_), std::max(first, kCeiling_s));
  if (ran_s < kStable_s && delay < kCeiling_s) ++short_runs_;  // no further once at the ceiling
  return delay;
}

namespace {

bool executable(const std::string& path) { return access(path.c_str(), X_OK) == 0; }

}  // namespace

LaunchDescription read_launch_file(const std::string& path, const std::string& search_dir) {
  const YAML::Node root = load_yaml_file(path, "launch file");
  if (!root.IsMap()) throw ConfigError(path, root.Mark().line + 1, "", "expected a mapping");
  const std::string base = directory_of(path);
  LaunchDescription launch;
  launch.path = path;
  YamlReader top(path, "");
  top.only_keys(root, {"format", "vehicle", "domain", "security", "security_dir", "participants"});
  if (!root["format"] || top.text(root["format"], "format") != "autotrans-launch/1")
    throw ConfigError(path, root["format"] ? root["format"].Mark().line + 1 : 1, "format",
                      "must be 'autotrans-launch/1'");
  if (root["vehicle"]) launch.vehicle = top.text(root["vehicle"], "vehicle");
  if (root["domain"]) launch.domain_id = static_cast<int>(top.number(root["domain"], "domain", 0, 232));
  if (root["security"]) launch.security = top.boolean(root["security"], "security");
  if (root["security_dir"]) {
    if (!launch.security.value_or(false)) top.fail(root["security_dir"], "security_dir", "needs security: true");
    launch.security_dir =
        fs::absolute(relative_to(base, top.text(root["security_dir"], "security_dir"))).lexically_normal().string();
  }
  const YAML::Node participants = root["participants"];
  if (!participants || !participants.IsSequence() || participants.size() == 0)
    throw ConfigError(path, participants ? participants.Mark().line + 1 : 1, "participants",
                      "expected a non-empty list of participants");

  static const std::set<std::string> keys = {"name", "exec", "args", "params", "env",
                                             "respawn", "respawn_delay_s", "max_respawns", "required"};
  std::set<std::string> names;
  size_t index = 0;
  for (const auto& node : participants) {
    const std::string fallback = "participants[" + std::to_string(index++) + "]";
    if (!node.IsMap()) YamlReader(path, fallback).fail(node, "", "expected a mapping");
    const std::string name = node["name"] && node["name"].IsScalar() ? node["name"].Scalar() : "";
    YamlReader reader(path, name.empty() ? fallback : "participant '" + name + "'");
    if (name.empty()) reader.fail(node, "name", "required");
    if (!names.insert(name).second) reader.fail(node["name"], "name", "another participant has this name");
    LaunchParticipant participant;
    participant.name = name;
    participant.line = node.Mark().line + 1;
    for (const auto& item : node) {
      const std::string key = reader.key(item.first);
      if (!keys.count(key))
        reader.fail(item.first, key,
                    "unknown field (fields: name, exec, args, params, env, respawn, respawn_delay_s, max_respawns, "
                    "required)");
    }
    if (!node["exec"]) reader.fail(node, "exec", "required: the program to start");
    const std::string exec = reader.text(node["exec"], "exec");
    if (exec.find('/') != std::string::npos) {
      participant.exec = relative_to(base, exec);
    } else if (executable(search_dir + "/" + exec)) {
      participant.exec = search_dir + "/" + exec;
    } else if (const char* path_env = std::getenv("PATH")) {
      std::stringstream dirs(path_env);
      for (std::string dir; std::getline(dirs, dir, ':');)
        if (!dir.empty() && executable(dir + "/" + exec)) {
          participant.exec = dir + "/" + exec;
          break;
        }
    }
    if (participant.exec.empty() || !executable(participant.exec))
      reader.fail(node["exec"], "exec", "'" + exec + "' is not an executable file (looked in " + base + ", " +
                                            search_dir + " and PATH)");
    if (node["args"]) participant.args = reader.list(node["args"], "args");
    if (node["params"]) {
      for (const auto& file : reader.list(node["params"], "params")) {
        const std::string resolved = relative_to(base, file);
        if (access(resolved.c_str(), R_OK) != 0)
          reader.fail(node["params"], "params", "cannot read parameter file '" + resolved + "'");
        participant.params.push_back(resolved);
      }
    }
    if (node["env"]) {
      if (!node["env"].IsMap()) reader.fail(node["env"], "env", "expected a mapping NAME: value");
      for (const auto& item : node["env"]) {
        const std::string variable = reader.key(item.first);
        participant.env[variable] = reader.text(item.second, "env." + variable);
      }
    }
    if (node["respawn"]) {
      const std::string respawn = reader.text(node["respawn"], "respawn");
      if (respawn == "never") {
        participant.respawn = Respawn::Never;
      } else if (respawn == "on-failure") {
        participant.respawn = Respawn::OnFailure;
      } else if (respawn == "always") {
        participant.respawn = Respawn::Always;
      } else {
        reader.fail(node["respawn"], "respawn", "'" + respawn + "' is not one of: never, on-failure, always");
      }
    }
    if (node["respawn_delay_s"])
      participant.respawn_delay_s = reader.number(node["respawn_delay_s"], "respawn_delay_s", 0, 3600);
    if (node["max_respawns"])
      participant.max_respawns = static_cast<int>(reader.number(node["max_respawns"], "max_respawns", 0, 1000000));
    if (node["required"]) participant.required = reader.boolean(node["required"], "required");
    launch.participants.push_back(std::move(participant));
  }
  return launch;
}

}  // namespace autotrans::cli
