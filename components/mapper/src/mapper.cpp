#include "autotrans/mapper/mapper.hpp"

#include <octomap/OcTree.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "autotrans/runtime/params.hpp"

namespace autotrans::mapper {
namespace {

void require(bool ok, const char* field, const std::string& rule) {
  if (!ok) throw std::invalid_argument(std::string("MapperParams.") + field + " must be " + rule);
}

// A rule joining two keys, reported at the key whose value came last from a file (or
// from --set), so the message points at a line the user can change.
[[noreturn]] void refuse(const runtime::Params& values, const std::string& key, const std::string& message) {
  const std::string& origin = values.origin(key);
  const auto colon = origin.rfind(':');
  if (colon != std::string::npos && colon + 1 < origin.size() &&
      origin.find_first_not_of("0123456789", colon + 1) == std::string::npos)
    throw runtime::ConfigError(origin.substr(0, colon), std::stoi(origin.substr(colon + 1)), key, message);
  throw runtime::ConfigError("", 0, key, message + " (value from " + origin + ")");
}

std::vector<std::uint8_t> blob_of(const octomap::OcTree& tree) {
  std::ostringstream out(std::ios::binary);
  tree.writeBinaryConst(out);
  const std::string bytes = out.str();
  return {bytes.begin(), bytes.end()};
}

// Nodes with children: writeBinary spends 2 bytes on each (its children's states), so
// this decides which of two blobs is smaller without writing the larger one.
std::size_t inner_nodes(const octomap::OcTree& tree) { return tree.size() - tree.getNumLeafNodes(); }

}  // namespace

void MapperParams::validate() const {
  require(std::isfinite(resolution) && resolution >= 1e-3 && resolution <= 10.0, "resolution",
          "in [0.001, 10] m (MapUpdate's range)");
  require(prob_miss > 0.0 && prob_miss < 0.5, "prob_miss", "in (0, 0.5): a miss must lower the occupancy");
  require(prob_hit > 0.5 && prob_hit < 1.0, "prob_hit", "in (0.5, 1): a hit must raise the occupancy");
  require(clamping_min > 0.0 && clamping_min < occupancy_threshold, "clamping_min",
          "in (0, occupancy_threshold): a clamped free leaf must read free");
  require(clamping_max < 1.0 && clamping_max > occupancy_threshold, "clamping_max",
          "in (occupancy_threshold, 1): a clamped occupied leaf must read occupied");
  require(std::isfinite(max_range), "max_range", "finite (<= 0: unlimited)");
  require(std::isfinite(rate_hz) && rate_hz > 0.0, "rate_hz", "finite and > 0");
  require(std::isfinite(full_period_s) && full_period_s > 0.0, "full_period_s", "finite and > 0");
  require(max_incremental_voxels >= 1, "max_incremental_voxels", ">= 1");
  require(std::isfinite(checkpoint_period_s) && checkpoint_period_s > 0.0, "checkpoint_period_s", "finite and > 0");
}

runtime::ParamSchema MapperParams::schema() {
  const MapperParams d;
  runtime::ParamSchema s;
  s.number("resolution", d.resolution, 1e-3, 10.0, "leaf edge of the map, m")
      .number("prob_hit", d.prob_hit, 0.5 + 1e-6, 1.0 - 1e-6, "occupancy probability of a voxel a point ends in")
      .number("prob_miss", d.prob_miss, 1e-6, 0.5 - 1e-6, "occupancy probability of a voxel a ray passes through")
      .number("clamping_min", d.clamping_min, 1e-6, 1.0 - 1e-6, "lowest occupancy probability a leaf keeps")
      .number("clamping_max", d.clamping_max, 1e-6, 1.0 - 1e-6, "highest occupancy probability a leaf keeps")
      .number("occupancy_threshold", d.occupancy_threshold, 1e-6, 1.0 - 1e-6,
              "a leaf above this probability is occupied")
      .number("max_range", d.max_range, 0.1, 1000.0, "rays are cut at this range (and at the cloud's own), m")
      .boolean("discretize", d.discretize, "cast one ray per endpoint voxel (OctoMap's discretised insertion)")
      .number("rate_hz", d.rate_hz, 0.1, 100.0, "map updates per second")
      .number("full_period_s", d.full_period_s, 0.01, 3600.0,
              "a full map at least this often once increments went out, s")
      .integer("max_incremental_voxels", d.max_incremental_voxels, 1, std::int64_t{1} << 40,
               "an update changing more finest voxels goes out as a full map")
      .text("checkpoint_file", d.checkpoint_file, {},
            "the map is checkpointed to this file and restored from it at start; empty: no checkpoint")
      .number("checkpoint_period_s", d.checkpoint_period_s, 0.05, 3600.0,
              "a checkpoint at least this often while frames arrive, s");
  return s;
}

MapperParams MapperParams::from(const runtime::Params& values) {
  MapperParams p;
  p.resolution = values.number("resolution");
  p.prob_hit = values.number("prob_hit");
  p.prob_miss = values.number("prob_miss");
  p.clamping_min = values.number("clamping_min");
  p.clamping_max = values.number("clamping_max");
  p.occupancy_threshold = values.number("occupancy_threshold");
  p.max_range = values.number("max_range");
  p.discretize = values.boolean("discretize");
  p.rate_hz = values.number("rate_hz");
  p.full_period_s = values.number("full_period_s");
  p.max_incremental_voxels = values.integer("max_incremental_voxels");
  p.checkpoint_file = values.text("checkpoint_file");
  p.checkpoint_period_s = values.number("checkpoint_period_s");
  if (!(p.clamping_min < p.occupancy_threshold))
    refuse(values, "clamping_min", "must be below occupancy_threshold (" + std::to_string(p.occupancy_threshold) +
                                       "): a clamped free leaf must read free");
  if (!(p.clamping_max > p.occupancy_threshold))
    refuse(values, "clamping_max", "must be above occupancy_threshold (" + std::to_string(p.occupancy_threshold) +
                                       "): a clamped occupied leaf must read occupied");
  p.validate();  // the schema's ranges already hold every other rule
  return p;
}

std::unique_ptr<octomap::OcTree> make_tree(const MapperParams& params) {
  auto tree = std::make_unique<octomap::OcTree>(params.resolution);
  tree->setProbHit(params.prob_hit);
  tree->setProbMiss(params.prob_miss);
  tree->setClampingThresMin(params.clamping_min);
  tree->setClampingThresMax(params.clamping_max);
  tree->setOccupancyThres(params.occupancy_threshold);
  return tree;
}

Mapper::Mapper(const MapperParams& params) : params_(params) {
  params_.validate();
  tree_ = make_tree(params_);
  tree_->enableChangeDetection(true);
}

Mapper::~Mapper() = default;

void Mapper::fuse(const float* xyz, std::size_t count, const Eigen::Vector3d& position,
                  const Eigen::Quaterniond& attitude, double sensor_max_range) {
  octomap::Pointcloud points;
  points.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    const float* p = xyz + 3 * i;
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) {
      ++counters_.points_dropped;
      continue;
    }
    points.push_back(p[0], p[1], p[2]);
  }
  const Eigen::Quaterniond q = attitude.normalized();
  const octomath::Pose6D pose(octomath::Vector3(static_cast<float>(position.x()), static_cast<float>(position.y()),
                                                static_cast<float>(position.z())),
                              octomath::Quaternion(static_cast<float>(q.w()), static_cast<float>(q.x()),
                                                   static_cast<float>(q.y()), static_cast<float>(q.z())));
  fuse(points, pose, sensor_max_range);
}

void Mapper::fuse(const octomap::Pointcloud& sensor_points, const octomath::Pose6D& sensor_pose,
                  double sensor_max_range) {
  double range = params_.max_range > 0.0 ? params_.max_range : -1.0;
  if (sensor_max_range > 0.0 && (range < 0.0 || sensor_max_range < range)) range = sensor_max_range;
  octomap::Pointcloud world_points(sensor_points);
  world_points.transform(sensor_pose);
  // Not lazy: inner nodes stay current and equal siblings are pruned as they form.
  tree_->insertPointCloud(world_points, sensor_pose.trans(), range, false, params_.discretize);
  ++counters_.clouds_fused;
  counters_.points_fused += sensor_points.size();
}

void Mapper::restore(std::unique_ptr<octomap::OcTree> tree, std::uint64_t next_version) {
  if (!tree) throw std::invalid_argument("Mapper::restore: no tree");
  if (next_version == 0) throw std::invalid_argument("Mapper::restore: next_version must be >= 1");
  if (counters_.updates > 0 || counters_.clouds_fused > 0)
    throw std::logic_error("Mapper::restore: the mapper has already fused or published");
  if (!(std::abs(tree->getResolution() - params_.resolution) <= 1e-9 * params_.resolution))
    throw std::invalid_argument("Mapper::restore: the tree's resolution is not the mapper's");
  tree->setProbHit(params_.prob_hit);
  tree->setProbMiss(params_.prob_miss);
  tree->setClampingThresMin(params_.clamping_min);
  tree->setClampingThresMax(params_.clamping_max);
  tree->setOccupancyThres(params_.occupancy_threshold);
  tree->enableChangeDetection(true);
  tree->resetChangeDetection();
  tree_ = std::move(tree);
  version_ = next_version - 1;
  last_full_s_.reset();
  increments_since_full_ = 0;
}

std::vector<std::uint8_t> Mapper::full_blob() const { return blob_of(*tree_); }

std::size_t Mapper::full_inner_nodes() const { return inner_nodes(*tree_); }

std::vector<std::uint8_t> Mapper::incremental_blob(std::size_t& changed_voxels, std::size_t& inner) const {
  octomap::OcTree change(params_.resolution);
  changed_voxels = 0;
  for (auto it = tree_->changedKeysBegin(), end = tree_->changedKeysEnd(); it != end; ++it) {
    const octomap::OcTreeNode* node = tree_->search(it->first);
    if (!node) continue;  // nothing ever removes a node; kept for safety of the search
    const bool occupied = tree_->isNodeOccupied(node);
    change.setNodeValue(it->first, occupied ? change.getClampingThresMaxLog() : change.getClampingThresMinLog(), true);
    ++changed_voxels;
  }
  change.updateInnerOccupancy();
  change.prune();
  inner = inner_nodes(change);
  return blob_of(change);
}

std::optional<MapBlob> Mapper::next_update(double now_s, bool force_full) {
  const bool changed = tree_->numChangesDetected() > 0;
  // No full map yet from this mapper (a fresh one, or one restored from a checkpoint).
  const bool full_due = force_full || !last_full_s_ ||
                        (increments_since_full_ > 0 && now_s - *last_full_s_ >= params_.full_period_s);
  if (!changed && !full_due) return std::nullopt;
  MapBlob blob;
  blob.resolution = params_.resolution;
  blob.full = full_due;
  if (!full_due) {
    std::size_t inner = 0;
    blob.octomap_binary = incremental_blob(blob.changed_voxels, inner);
    if (inner >= full_inner_nodes() ||
        blob.changed_voxels > static_cast<std::size_t>(params_.max_incremental_voxels)) {
      blob.full = true;
      blob.changed_voxels = 0;
    }
  }
  if (blob.full) {
    blob.octomap_binary = blob_of(*tree_);
    last_full_s_ = now_s;
    increments_since_full_ = 0;
    ++counters_.full_updates;
  } else {
    blob.base_version = version_;
    ++increments_since_full_;
  }
  blob.version = ++version_;
  tree_->resetChangeDetection();
  ++counters_.updates;
  counters_.bytes += blob.octomap_binary.size();
  return blob;
}

}  // namespace autotrans::mapper
