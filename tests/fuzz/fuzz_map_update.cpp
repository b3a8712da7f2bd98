// A received MapUpdate sample (idl/perception.idl) as autotrans-planner takes it in map
// mode: CDR bytes through MapUpdatePubSubType, the subscribers' validation (the OctoMap
// header against the message: runtime::validation_error), then OctomapMap::apply onto
// the map the planner holds (a small full map, version 1) and the rasterisation its
// ESDF is built from. An input is the serialized payload. tests/conformance/
// planner_hostile_map.sh is the end-to-end case of the same path. Nothing may crash,
// leak or run away (libFuzzer's -timeout and -rss_limit_mb stand for "run away").
#include <octomap/OcTree.h>

#include <cstdio>
#include <cstdlib>

#include "autotrans/planner/occupancy_grid.hpp"
#include "autotrans/planner/octomap_map.hpp"
#include "autotrans/runtime/validation.hpp"
#include "fuzz_sample.hpp"

using namespace autotrans;

namespace {

// The planning region: smaller than config/planner_participant.yaml's 20 x 20 x 5 m so
// that the incremental limit (2^21 voxels, MapUpdateLimits) is never what a run costs.
const scenario::Bounds kRegion{Eigen::Vector3d(-2, -2, 0), Eigen::Vector3d(2, 2, 2)};

const std::vector<std::uint8_t>& base_blob() {
  static const std::vector<std::uint8_t> blob = [] {
    octomap::OcTree tree(0.1);
    for (int i = 0; i < 5; ++i) tree.updateNode(octomap::point3d(0.05f + 0.1f * i, 0.05f, 0.55f), true);
    tree.updateNode(octomap::point3d(-0.55f, 0.35f, 0.05f), false);
    return planner::octomap_blob(tree);
  }();
  return blob;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  msg::MapUpdate update;
  if (!fuzz::as_sample(data, size, update)) return 0;
  if (runtime::validation_error(update)) return 0;
  planner::OctomapMap map(planner::MapUpdateLimits{kRegion, 1 << 21});
  if (map.apply(base_blob(), true, 1, 0, 0.1)) {
    std::fprintf(stderr, "the base map does not apply\n");
    std::abort();
  }
  const bool applied = !map.apply(update.octomap_binary(), update.full(), update.version(), update.base_version(),
                                  update.resolution());
  if (applied) {
    (void)map.occupied_leaves();
    planner::OccupancyGrid grid;
    map.rasterize(Eigen::Vector3d(-1, -1, 0), Eigen::Vector3d(1, 1, 1.5), 0.1, grid);
  }
  return 0;
}
