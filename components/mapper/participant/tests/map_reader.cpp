// Conformance helper (tests/conformance/mapper.sh): a reader of <vehicle>/map that does
// what the planner does with it (planner::OctomapMap::apply, every sample in order,
// increments ignored until a full map when one does not apply) and says what arrived.
// Prints "matched" once it has matched a writer of the map (a lockstep test starts the
// clock only then, so the first full map is not missed), then one line per sample ("version V full|incremental on B, N bytes: applied |
// ignored ... (at T s) occupied L stamp S wall W[ in box N]", T the reader's wall time since its start,
// L the occupied leaves of its map after the sample, S the sample's header stamp in s, W the wall
// clock in s since the epoch, N the occupied voxels in --box after the sample), then a summary:
//   first: full|incremental
//   applied: F full, I incremental; ignored: K
//   occupied voxels in box: N        (with --box; the planner's 0.1 m rasterisation)
//   occupied voxels in free box: N   (with --free-box)
// Exit 0 when a full map was applied, at least --min-increments increments applied on
// it, at least one occupied voxel lies in --box and none in --free-box; 1 otherwise.
//
// usage: mapper_map_reader --duration S [--box XMIN YMIN ZMIN XMAX YMAX ZMAX]
//                          [--free-box XMIN YMIN ZMIN XMAX YMAX ZMAX]
//                          [--min-increments N] [runtime flags]
#include <chrono>
#include <cstdio>
#include <optional>
#include <string>
#include <thread>

#include "autotrans/planner/octomap_map.hpp"
#include "autotrans/runtime/node.hpp"
#include "autotrans/runtime/sample_queue.hpp"

using namespace autotrans;

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  try {
    auto options = runtime::node_options_from_args("map-reader", args);
    double duration = 10.0;
    int min_increments = 0;
    using Box = std::pair<Eigen::Vector3d, Eigen::Vector3d>;
    std::optional<Box> box, free_box;
    for (std::size_t i = 0; i < args.size(); ++i) {
      if (args[i] == "--duration" && i + 1 < args.size()) {
        duration = std::stod(args[++i]);
      } else if (args[i] == "--min-increments" && i + 1 < args.size()) {
        min_increments = std::stoi(args[++i]);
      } else if ((args[i] == "--box" || args[i] == "--free-box") && i + 6 < args.size()) {
        Eigen::Vector3d lo, hi;
        const bool occupied = args[i] == "--box";
        for (int a = 0; a < 3; ++a) lo[a] = std::stod(args[++i]);
        for (int a = 0; a < 3; ++a) hi[a] = std::stod(args[++i]);
        (occupied ? box : free_box) = Box{lo, hi};
      } else {
        std::fprintf(stderr, "mapper_map_reader: unexpected argument %s\n", args[i].c_str());
        return 2;
      }
    }
    runtime::Node node(options);
    runtime::SampleQueue<msg::MapUpdate> updates(node, node.ns("map"), runtime::QosProfile::Latched, 256);
    planner::OctomapMap map;
    std::optional<bool> first_full;
    int fulls = 0, increments = 0, ignored = 0;
    bool waiting_for_full = true;
    const auto start = std::chrono::steady_clock::now();
    const auto end = start + std::chrono::duration<double>(duration);
    bool matched = false;
    // Occupied voxels of the planner's rasterisation whose centres lie in the box.
    const auto occupied_in = [&](const Box& b) {
      planner::OccupancyGrid grid;
      map.rasterize(b.first, b.second, 0.1, grid);
      long count = 0;
      for (int k = 0; k < grid.size.z(); ++k)
        for (int j = 0; j < grid.size.y(); ++j)
          for (int i = 0; i < grid.size.x(); ++i) {
            const Eigen::Vector3d c = grid.voxel_center(i, j, k);
            const bool inside = (c.array() >= b.first.array()).all() && (c.array() <= b.second.array()).all();
            count += inside && grid.occupied[grid.index(i, j, k)];
          }
      return count;
    };
    while (std::chrono::steady_clock::now() < end && !node.stopping()) {
      if (!matched && updates.subscription().matched() > 0) {
        matched = true;
        std::printf("matched\n");
        std::fflush(stdout);
      }
      for (const msg::MapUpdate& u : updates.take()) {
        if (!first_full) first_full = u.full();
        std::string what;
        if (!u.full() && waiting_for_full) {
          what = "ignored until a full map";
          ++ignored;
        } else if (auto refused = map.apply(u.octomap_binary(), u.full(), u.version(), u.base_version(), u.resolution())) {
          what = "ignored: " + *refused;
          waiting_for_full = true;
          ++ignored;
        } else {
          what = "applied";
          waiting_for_full = false;
          (u.full() ? fulls : increments)++;
        }
        const double wall_s =
            std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
        const std::string in_box = box ? " in box " + std::to_string(occupied_in(*box)) : "";
        std::printf("version %llu %s on %llu, %zu bytes: %s (at %.3f s) occupied %zu stamp %.3f wall %.3f%s\n",
                    static_cast<unsigned long long>(u.version()), u.full() ? "full" : "incremental",
                    static_cast<unsigned long long>(u.base_version()), u.octomap_binary().size(), what.c_str(),
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
                    map.occupied_leaves(), 1e-9 * static_cast<double>(u.header().stamp_ns()), wall_s,
                    in_box.c_str());
        std::fflush(stdout);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    std::printf("first: %s\n", !first_full ? "none" : *first_full ? "full" : "incremental");
    std::printf("applied: %d full, %d incremental; ignored: %d\n", fulls, increments, ignored);
    const long in_box = box ? occupied_in(*box) : 1, in_free_box = free_box ? occupied_in(*free_box) : 0;
    if (box) std::printf("occupied voxels in box: %ld\n", in_box);
    if (free_box) std::printf("occupied voxels in free box: %ld\n", in_free_box);
    std::fflush(stdout);
    return fulls > 0 && increments >= min_increments && in_box > 0 && in_free_box == 0 ? 0 : 1;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "mapper_map_reader: %s\n", error.what());
    return 2;
  }
}
