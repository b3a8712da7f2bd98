// Writes the generated part of the seed corpus (tests/fuzz/README.md): serialized samples
// for the CDR targets, map updates, trajectory files and YAML samples. The YAML and launch,
// mission, parameter and scenario seeds are copies of the repository's own files.
//   build-fuzz/bin/fuzz_make_corpus tests/fuzz/corpus
#include <octomap/OcTree.h>

#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "autotrans/planner/octomap_map.hpp"
#include "autotrans/planner/trajectory.hpp"
#include "autotrans/runtime/message_yaml.hpp"
#include "autotrans/trajectory_message/trajectory_message.hpp"

using namespace autotrans;
namespace fs = std::filesystem;

namespace {

fs::path out_dir;

void write(const std::string& target, const std::string& name, const std::vector<std::uint8_t>& bytes) {
  fs::create_directories(out_dir / target);
  std::ofstream out(out_dir / target / name, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

void write_text(const std::string& target, const std::string& name, const std::string& text) {
  write(target, name, std::vector<std::uint8_t>(text.begin(), text.end()));
}

template <class T>
std::vector<std::uint8_t> cdr(T sample) {
  typename reflect::PubSubTypeOf<T>::type type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  if (!type.serialize(&sample, &payload)) throw std::runtime_error("serialize failed");
  return {payload.data, payload.data + payload.length};
}

template <class T>
T from_yaml(const std::string& text) {
  T sample;
  runtime::from_yaml(text, "make_corpus", sample);
  return sample;
}

std::vector<std::uint8_t> selected(std::uint8_t selector, std::vector<std::uint8_t> bytes) {
  bytes.insert(bytes.begin(), selector);
  return bytes;
}

planner::TrajectoryFile trajectory_file(int pieces, int degree) {
  std::vector<planner::PolynomialPiece> list;
  for (int i = 0; i < pieces; ++i) {
    planner::PolynomialPiece piece;
    piece.duration = 0.5 + 0.25 * i;
    piece.coefficients = Eigen::MatrixXd::Zero(3, degree + 1);
    piece.coefficients(0, 0) = 0.5 * i;
    piece.coefficients(0, 1) = 0.5;
    piece.coefficients(2, 0) = 1.0;
    piece.coefficients(1, 4) = -0.03;
    list.push_back(piece);
  }
  planner::TrajectoryFile file;
  file.scenario = "fuzz";
  file.backend = "lbfgs";
  file.trajectory = planner::PayloadTrajectory(std::move(list));
  file.stats = {{"time_ms.total", 12.5}, {"iterations", 143}, {"cost", 3.25}};
  file.vehicle = {{"quad_mass", 1.15}, {"cable_length", 0.668}};
  return file;
}

msg::MapUpdate map_update(const std::vector<std::uint8_t>& blob, bool full, std::uint64_t version,
                          std::uint64_t base, double resolution) {
  msg::MapUpdate update;
  update.full(full);
  update.version(version);
  update.base_version(base);
  update.resolution(resolution);
  update.octomap_binary(blob);
  return update;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_make_corpus OUT_DIR\n");
    return 2;
  }
  out_dir = argv[1];

  // Goals (fuzz_goal).
  write("goal", "goal.cdr", cdr(from_yaml<msg::Goal>("{header: {seq: 3, stamp_ns: 1000, frame_id: world}, "
                                                     "payload_position: {x: 12.0, y: 2.0, z: 1.2}, yaw: 0.5}")));
  write("goal", "goal_far.cdr", cdr(from_yaml<msg::Goal>("{payload_position: {x: 20000.0, y: 0, z: 1}}")));

  // Trajectories (fuzz_trajectory, fuzz_trajectory_json).
  const planner::TrajectoryFile two = trajectory_file(2, 7), one = trajectory_file(1, 5);
  write("trajectory", "two_pieces.cdr", cdr(trajectory_message::to_message(two, 123456789)));
  write("trajectory", "one_piece.cdr", cdr(trajectory_message::to_message(one, 0)));
  planner::TrajectoryFile failed;
  failed.status = "failed";
  failed.reason = "no path";
  write("trajectory", "failed.cdr", cdr(trajectory_message::to_message(failed, 0)));
  write_text("trajectory_json", "two_pieces.json", planner::format_trajectory(two));
  write_text("trajectory_json", "failed.json", planner::format_trajectory(failed));

  // Map updates (fuzz_map_update; also fuzz_samples' MapUpdate).
  octomap::OcTree tree(0.1);
  for (int i = 0; i < 4; ++i) tree.updateNode(octomap::point3d(0.05f + 0.1f * i, 0.15f, 0.45f), true);
  tree.updateNode(octomap::point3d(0.35f, -0.25f, 0.05f), false);
  const auto full = planner::octomap_blob(tree);
  octomap::OcTree change(0.1);
  change.updateNode(octomap::point3d(0.05f, 0.15f, 0.45f), false);
  change.updateNode(octomap::point3d(-0.45f, 0.55f, 1.05f), true);
  const auto increment = planner::octomap_blob(change);
  const std::string header = "# Octomap OcTree binary file\nid OcTree\nsize 1\nres 0.1\ndata\n";
  std::vector<std::uint8_t> root_leaf(header.begin(), header.end());
  root_leaf.push_back(0);
  root_leaf.push_back(0);
  write("map_update", "full.cdr", cdr(map_update(full, true, 2, 0, 0.1)));
  write("map_update", "increment.cdr", cdr(map_update(increment, false, 2, 1, 0.1)));
  write("map_update", "root_leaf.cdr", cdr(map_update(root_leaf, false, 2, 1, 0.1)));
  write("map_update", "resolution_mismatch.cdr", cdr(map_update(full, true, 3, 0, 0.2)));

  // Every other received type (fuzz_samples: selector byte, then CDR; order of kTypes).
  const std::string state =
      "{quad_position: {x: -8.0, y: 0.0, z: 1.668}, quad_attitude: {w: 1.0}, payload_position: {x: -8.0, y: 0.0, "
      "z: 1.0}, cable_direction: {z: -1.0}}";
  write("samples", "00_vehicle_state", selected(0, cdr(from_yaml<msg::VehicleState>(state))));
  write("samples", "01_motion_capture", selected(1, cdr(from_yaml<msg::MotionCapture>("{quad_attitude: {w: 1.0}}"))));
  write("samples", "02_imu", selected(2, cdr(msg::ImuSample())));
  write("samples", "03_rotor_speeds", selected(3, cdr(msg::RotorSpeeds())));
  msg::PointCloud cloud;
  cloud.points_xyz({0.5f, 0.25f, 1.0f, 1.5f, -0.5f, 0.75f});
  write("samples", "04_point_cloud", selected(4, cdr(cloud)));
  write("samples", "05_map_update", selected(5, cdr(map_update(full, true, 1, 0, 0.1))));
  write("samples", "06_goal", selected(6, cdr(from_yaml<msg::Goal>("{payload_position: {x: 1, y: 2, z: 1}}"))));
  write("samples", "07_trajectory", selected(7, cdr(trajectory_message::to_message(two, 5))));
  write("samples", "08_planner_status", selected(8, cdr(msg::PlannerStatus())));
  write("samples", "09_external_forces", selected(9, cdr(msg::ExternalForces())));
  write("samples", "10_rate_thrust", selected(10, cdr(msg::RateThrustCommand())));
  write("samples", "11_tracking_status", selected(11, cdr(msg::TrackingStatus())));
  write("samples", "12_motor_command", selected(12, cdr(msg::MotorCommand())));
  write("samples", "13_clock",
        selected(13, cdr(from_yaml<msg::Clock>("{deliveries: [{topic: uav0/state, seq: 7}]}"))));
  write("samples", "14_announce",
        selected(14, cdr(from_yaml<msg::LockstepAnnounce>("{participant: uav0/nmpc, writers: [{topic: uav0/x}]}"))));
  write("samples", "15_step_ack", selected(15, cdr(from_yaml<msg::StepAck>("{participant: uav0/indi}"))));
  write("samples", "16_heartbeat",
        selected(16, cdr(from_yaml<msg::Heartbeat>("{participant: uav0/planner, vehicle: uav0, detail: ok}"))));

  // YAML samples as `autotrans topic pub` takes them (fuzz_message_yaml: selector byte, then text).
  auto yaml = [](std::uint8_t selector, const std::string& text) {
    std::vector<std::uint8_t> bytes{selector};
    bytes.insert(bytes.end(), text.begin(), text.end());
    return bytes;
  };
  write("message_yaml", "goal", yaml(0, "{payload_position: {x: 8.5, y: 0.0, z: 1.0}, yaw: 0.0}"));
  write("message_yaml", "trajectory", yaml(1, runtime::to_yaml(trajectory_message::to_message(one, 7))));
  write("message_yaml", "state", yaml(2, state));
  write("message_yaml", "heartbeat", yaml(4, "participant: uav0/nmpc\nvehicle: uav0\ndetail: \"quoted: text\"\n"));
  std::printf("wrote the generated seeds into %s\n", out_dir.c_str());
  return 0;
}
