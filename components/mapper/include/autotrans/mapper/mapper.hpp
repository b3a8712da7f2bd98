#pragma once
// The mapper: depth points fused into an OctoMap occupancy octree with OctoMap's own
// probabilistic update (octomap::OcTree::insertPointCloud: free-space ray casting from
// the sensor origin to each point, hit / miss log-odds, clamping, a maximum range), and
// the map handed out as versioned blobs in the format of MapUpdate (idl/perception.idl):
//  - a full map: the whole tree as octomap::OcTree::writeBinaryConst writes it (each leaf
//    occupied or free by the tree's occupancy threshold; unknown space absent);
//  - an incremental one: an octree holding only the finest leaves whose occupancy
//    (free / occupied, or unknown -> known) changed since the previous version, each
//    with its current state, written the same way; it applies to `base_version`, the
//    version before it (planner::OctomapMap::apply). Eight sibling changes of one state
//    are written as their parent leaf (OctoMap's lossless pruning of the change tree),
//    which covers exactly the same finest voxels.
// The changes come from OctoMap's change detection (enableChangeDetection), which
// records every finest key that was created or whose occupancy flipped (and forgets a
// key that flipped back).
//
// Frames and units: the world frame is ENU, metres; points are in the sensor frame
// (x forward, y left, z up) and the sensor pose rotates and moves them into the world.
// No DDS in here.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace octomap {
class OcTree;
class Pointcloud;
}  // namespace octomap
namespace octomath {
class Pose6D;
}

namespace autotrans::runtime {
class ParamSchema;
class Params;
}  // namespace autotrans::runtime

namespace autotrans::mapper {

struct MapperParams {
  double resolution = 0.1;             // m, finest leaf edge
  double prob_hit = 0.7;               // P(occupied | a point ends in the voxel), OctoMap's default
  double prob_miss = 0.4;              // P(occupied | a ray passes through), OctoMap's default
  double clamping_min = 0.1192;        // probability bounds of a leaf (OctoMap's defaults)
  double clamping_max = 0.971;
  double occupancy_threshold = 0.5;    // a leaf is occupied above this probability
  double max_range = 8.0;              // m; longer rays are cut here and leave no hit; <= 0: unlimited
  // OctoMap's discretised insertion: rays are cast once per endpoint voxel (from the
  // origin to that voxel's centre) instead of once per point; faster for dense clouds,
  // not the same map (graph2tree's -discretize). Off by default.
  bool discretize = false;
  double rate_hz = 10.0;               // map updates published per second (the participant)
  double full_period_s = 2.0;          // s: a full map at least this often once anything changed
  // Above this many changed finest voxels an update goes out as a full map (the planner
  // refuses increments over 2^21 voxels in its bounds: MapUpdateLimits).
  std::int64_t max_incremental_voxels = 1 << 20;
  // The checkpoint (checkpoint.hpp; the participant): "" none; otherwise the file the
  // whole tree is written to every checkpoint_period_s of the clock while frames arrive,
  // and read at start when it exists (an unreadable or damaged one is refused).
  std::string checkpoint_file;
  double checkpoint_period_s = 1.0;

  // Throws std::invalid_argument naming the field ("MapperParams.prob_miss").
  void validate() const;
  // The schema of config/mapper.yaml, and the parameters from values read against it;
  // a rule that joins keys (prob_miss < prob_hit, clamping_min < occupancy_threshold <
  // clamping_max) throws runtime::ConfigError naming the file, line and key.
  static runtime::ParamSchema schema();
  static MapperParams from(const runtime::Params& values);
};

// One map update as it goes on the wire (MapUpdate without the header).
struct MapBlob {
  std::uint64_t version = 0;
  std::uint64_t base_version = 0;  // incremental only: the version it applies to
  bool full = true;
  double resolution = 0.0;         // m
  std::vector<std::uint8_t> octomap_binary;
  std::size_t changed_voxels = 0;  // incremental: finest voxels it changes
};

struct MapperCounters {
  std::uint64_t clouds_fused = 0;
  std::uint64_t points_fused = 0;
  std::uint64_t points_dropped = 0;  // non-finite coordinates (the runtime already drops such clouds)
  std::uint64_t updates = 0, full_updates = 0;
  std::uint64_t bytes = 0;           // octomap_binary bytes of all updates
};

class Mapper {
 public:
  explicit Mapper(const MapperParams& params);
  ~Mapper();
  Mapper(const Mapper&) = delete;
  Mapper& operator=(const Mapper&) = delete;

  // Fuses one depth frame: `xyz` holds `count` points as float triplets in the sensor
  // frame, the sensor at `position` (world, m) with `attitude` (sensor to world).
  // `sensor_max_range` is the cloud's own (PointCloud.max_range); rays are cut at the
  // smaller of it and the parameter.
  void fuse(const float* xyz, std::size_t count, const Eigen::Vector3d& position, const Eigen::Quaterniond& attitude,
            double sensor_max_range);
  // The same for a cloud already in OctoMap's types (a ScanGraph's scan and pose): the
  // points are moved into the world with OctoMap's own pose transform and the ray origin
  // is the pose's translation.
  void fuse(const octomap::Pointcloud& sensor_points, const octomath::Pose6D& sensor_pose,
            double sensor_max_range);

  // The next update, or nothing when nothing changed since the last one and no full map
  // is due. At `now_s` (the caller's clock, s) a full map is due when none was published
  // yet, when increments went out and full_period_s passed since the last full map (so a
  // reader that missed one recovers), or when `force_full`; an increment whose blob
  // would be larger than the full map's, or that changes more than
  // max_incremental_voxels, goes out as a full map instead. Each update is the next
  // version (1, 2, ...; after restore(), next_version and on).
  std::optional<MapBlob> next_update(double now_s, bool force_full = false);

  // Goes on from a checkpoint's tree (checkpoint.hpp) instead of the current one: the
  // tree gets this mapper's parameters and change detection, and the next update is a
  // full map of it with version `next_version` (>= 1), then one more each update as
  // always. Called before anything was fused or published.
  void restore(std::unique_ptr<octomap::OcTree> tree, std::uint64_t next_version);

  // The full map of the current tree (no new version; tests, tools).
  std::vector<std::uint8_t> full_blob() const;
  const octomap::OcTree& tree() const { return *tree_; }
  std::uint64_t version() const { return version_; }
  const MapperCounters& counters() const { return counters_; }
  const MapperParams& params() const { return params_; }

 private:
  std::vector<std::uint8_t> incremental_blob(std::size_t& changed_voxels, std::size_t& inner_nodes) const;
  std::size_t full_inner_nodes() const;

  MapperParams params_;
  std::unique_ptr<octomap::OcTree> tree_;
  std::uint64_t version_ = 0;
  std::optional<double> last_full_s_;
  std::uint64_t increments_since_full_ = 0;
  MapperCounters counters_;
};

// OcTree configured with the parameters' sensor model, clamping and threshold.
std::unique_ptr<octomap::OcTree> make_tree(const MapperParams& params);

}  // namespace autotrans::mapper
