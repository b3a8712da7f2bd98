// Conformance helper playing the mapper: publishes one full MapUpdate on
// <vehicle>/map (latched) whose OctoMap (0.1 m leaves) fills the given boxes, waits
// until the planner acknowledged it, and exits. Playing a hostile mapper:
//   --root-leaf BASE   an incremental update on BASE of 61 bytes whose root is one leaf
//                      (it covers 65536^3 finest voxels)
//   --resolution R     the message says R m although the blob's leaves are 0.1 m
//
// usage: planner_map_publisher VERSION [XMIN YMIN ZMIN XMAX YMAX ZMAX]... [--root-leaf BASE]
//                              [--resolution R] [runtime flags]
#include <octomap/OcTree.h>

#include <cstdio>
#include <optional>
#include <string>

#include "autotrans/planner/octomap_map.hpp"
#include "autotrans/runtime/node.hpp"

using namespace autotrans;

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  try {
    auto options = runtime::node_options_from_args("map-publisher", args);
    std::optional<std::uint64_t> root_leaf_base;
    double message_resolution = 0.1;
    for (auto it = args.begin(); it != args.end();) {
      if ((*it == "--root-leaf" || *it == "--resolution") && std::next(it) != args.end()) {
        if (*it == "--root-leaf") root_leaf_base = std::stoull(*std::next(it));
        else message_resolution = std::stod(*std::next(it));
        it = args.erase(it, std::next(it, 2));
      } else {
        ++it;
      }
    }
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
    update.resolution(message_resolution);
    update.octomap_binary(planner::octomap_blob(tree));
    if (root_leaf_base) {
      const std::string header = "# Octomap OcTree binary file\nid OcTree\nsize 1\nres 0.1\ndata\n";
      std::vector<std::uint8_t> blob(header.begin(), header.end());
      blob.push_back(0);  // the root's 8 children: none, so the root is a leaf
      blob.push_back(0);
      update.full(false);
      update.base_version(*root_leaf_base);
      update.octomap_binary(blob);
    }
    if (!publisher->publish(update) || !publisher->flush(std::chrono::seconds(5))) return 1;
    std::printf("published map version %s (%s, %zu bytes)\n", args[0].c_str(), update.full() ? "full" : "incremental",
                update.octomap_binary().size());
    return 0;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "planner_map_publisher: %s\n", error.what());
    return 2;
  }
}
