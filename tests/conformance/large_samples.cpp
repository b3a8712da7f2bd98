// Large samples between two processes: a MapUpdate carrying a multi-megabyte
// OctoMap blob (latched, as the mapper sends whole maps) and a PointCloud of a
// depth camera frame (sensor profile). The receiver checks every byte.
//
// usage: large_samples send MAP_BYTES CLOUD_POINTS
//        large_samples receive MAP_BYTES CLOUD_POINTS   (exit 0 when both arrived intact)
#include <algorithm>
#include <cstdio>
#include <string>

#include "autotrans/runtime/node.hpp"
#include "autotrans/runtime/shutdown.hpp"

using namespace autotrans;

namespace {

uint8_t map_byte(size_t i) { return static_cast<uint8_t>((i * 2654435761u) >> 13); }
float cloud_value(size_t i) { return static_cast<float>(i % 9973) * 0.001f - 4.0f; }

// An OctoMap binary header (the runtime checks it against the message on receive), then
// pattern bytes as the node data.
msg::MapUpdate make_map(size_t bytes) {
  msg::MapUpdate map;
  map.version(7);
  map.full(true);
  map.resolution(0.08);
  const std::string header = "# Octomap OcTree binary file\nid OcTree\nsize 1\nres 0.08\ndata\n";
  map.octomap_binary().resize(std::max(bytes, header.size()));
  for (size_t i = 0; i < map.octomap_binary().size(); ++i)
    map.octomap_binary()[i] = i < header.size() ? static_cast<uint8_t>(header[i]) : map_byte(i);
  return map;
}

msg::PointCloud make_cloud(size_t points) {
  msg::PointCloud cloud;
  cloud.sensor_attitude().w(1.0);
  cloud.max_range(8.0f);
  cloud.points_xyz().resize(points * 3);
  for (size_t i = 0; i < points * 3; ++i) cloud.points_xyz()[i] = cloud_value(i);
  return cloud;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: large_samples send|receive MAP_BYTES CLOUD_POINTS [runtime flags]\n");
    return 2;
  }
  const std::string mode = argv[1];
  const size_t map_bytes = std::stoul(argv[2]), cloud_points = std::stoul(argv[3]);
  std::vector<std::string> args(argv + 4, argv + argc);
  auto options = runtime::node_options_from_args(mode == "send" ? "large-sender" : "large-receiver", args);
  // What the receiver's callbacks use lives longer than the node, whose receive threads
  // may still deliver a frame while main returns.
  std::atomic<bool> map_ok{false}, cloud_ok{false};
  const auto expected_map = make_map(mode == "send" ? 0 : map_bytes);
  const auto expected_cloud = make_cloud(mode == "send" ? 0 : cloud_points);
  runtime::Node node(options);
  if (mode == "send") {
    auto map_publisher = node.publisher<msg::MapUpdate>(node.ns("map"), runtime::QosProfile::Latched);
    auto cloud_publisher = node.publisher<msg::PointCloud>(node.ns("depth_points"), runtime::QosProfile::Sensor);
    auto map = make_map(map_bytes);
    if (!map_publisher->publish(map)) return 1;
    // Best effort: repeat the frame, as a camera does, until the receiver is done.
    while (!node.stopping()) {
      auto cloud = make_cloud(cloud_points);
      cloud_publisher->publish(cloud);
      runtime::wait_for_shutdown(std::chrono::milliseconds(100));
    }
    return 0;
  }
  auto maps = node.subscribe<msg::MapUpdate>(node.ns("map"), runtime::QosProfile::Latched, [&](const msg::MapUpdate& m) {
    const bool same = m.octomap_binary() == expected_map.octomap_binary() && m.version() == 7;
    std::printf("map: %zu bytes, %s\n", m.octomap_binary().size(), same ? "intact" : "CORRUPT");
    map_ok = map_ok || same;
  });
  auto clouds = node.subscribe<msg::PointCloud>(node.ns("depth_points"), runtime::QosProfile::Sensor,
                                                [&](const msg::PointCloud& c) {
    const bool same = c.points_xyz() == expected_cloud.points_xyz();
    if (!cloud_ok) std::printf("cloud: %zu points, %s\n", c.points_xyz().size() / 3, same ? "intact" : "CORRUPT");
    cloud_ok = cloud_ok || same;
  });
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!(map_ok && cloud_ok) && std::chrono::steady_clock::now() < end && !node.stopping())
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  std::fflush(stdout);
  return map_ok && cloud_ok ? 0 : 1;
}
