// Conformance helper playing the mapper: publishes one full MapUpdate on
// <vehicle>/map (latched) whose OctoMap (0.1 m leaves) fills the given boxes, waits
// until the planner acknowledged it, and exits.
//
// usage: planner_map_publisher VERSION [XMIN YMIN ZMIN XMAX YMAX ZMAX]... [runtime flags]
#include <octomap/OcTree.h>

#include <cstdio>
#include <string>

#include "autotrans/planner/octomap_map.hpp"
#include "autotrans/runtime/node.hpp"

using namespace autotrans;

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  try {
    auto options = runtime::node_options_from_args("map-publisher", args);
    if (args.empty() || (args.size() - 1) % 6 != 0) {
      std::fprintf(stderr, "usage: planner_map_publisher VERSION [XMIN YMIN ZMIN XMAX YMAX ZMAX]...\n");
      return 2;
    }
    const double leaf = 0.1;
    octomap::OcTree tree(leaf);
    for (size_t b = 1; b + 5 < args.size(); b += 6) {
      double v[6];
      for (int i = 0; i < 6; ++i) v[i] = std::stod(args[b + static_cast<size_t>(i)]);
      for (double x = v[0] + leaf / 2; x < v[3]; x += leaf)
        for (double y = v[1] + leaf / 2; y < v[4]; y += leaf)
          for (double z = v[2] + leaf / 2; z < v[5]; z += leaf)
            tree.updateNode(octomap::point3d(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)), true);
    }
    runtime::Node node(options);
    auto publisher = node.publisher<msg::MapUpdate>(node.ns("map"), runtime::QosProfile::Latched);
    if (!publisher->wait_for_matched(1, std::chrono::seconds(10))) {
      std::fprintf(stderr, "planner_map_publisher: no reader on %s\n", publisher->topic().c_str());
      return 1;
    }
    msg::MapUpdate update;
    update.version(std::stoull(args[0]));
    update.full(true);
    update.resolution(leaf);
    update.octomap_binary(planner::octomap_blob(tree));
    if (!publisher->publish(update) || !publisher->flush(std::chrono::seconds(5))) return 1;
    std::printf("published map version %s with %zu leaves\n", args[0].c_str(), tree.getNumLeafNodes());
    return 0;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "planner_map_publisher: %s\n", error.what());
    return 2;
  }
}
