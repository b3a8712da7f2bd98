#include "autotrans/planner/octomap_map.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace autotrans::planner {
namespace {

// Index range [first, last] of the voxel centres origin + (i + 1/2) h inside [lo, hi]
// along one axis, or the voxel containing the middle when no centre is inside.
void covered_range(double lo, double hi, double origin, double h, int& first, int& last) {
  first = static_cast<int>(std::ceil((lo - origin) / h - 0.5));
  last = static_cast<int>(std::floor((hi - origin) / h - 0.5));
  if (first > last) first = last = static_cast<int>(std::floor((0.5 * (lo + hi) - origin) / h));
}

// OctoMap's own reader of the header lines after the first (protected in AbstractOcTree),
// so that the node data is checked where readBinary reads it.
struct OctomapHeader : octomap::AbstractOcTree {
  using octomap::AbstractOcTree::readHeader;
};

// Whether the node data from `begin` holds the tree it announces, depth first: 2 bytes per
// inner node, 2 bits per child (0 none, 1 free leaf, 2 occupied leaf, 3 inner node).
// OcTree::readBinary trusts it: past the end of the data it goes on with uninitialised
// bytes (an unbounded tree: a 265-byte update kept the planner busy without end) and it
// recurses once per level without a limit. So every inner node announced must be in the
// data, none deeper than OctoMap's 16 levels, and the nodes must be the header's count
// (readBinary refuses another count, but only after reading). Without recursion.
bool node_data_holds_the_tree(const std::vector<std::uint8_t>& blob, std::size_t begin, unsigned size) {
  constexpr std::size_t kTreeDepth = 16;
  std::vector<int> unread{1};  // per level from the root: inner nodes announced, not yet read
  std::size_t at = begin;
  unsigned long long nodes = 1;
  while (!unread.empty()) {
    if (unread.back() == 0) {
      unread.pop_back();
      continue;
    }
    --unread.back();
    if (unread.size() > kTreeDepth || at > blob.size() || blob.size() - at < 2) return false;
    int inner = 0;
    for (std::size_t byte = at; byte < at + 2; ++byte)
      for (int child = 0; child < 4; ++child) {
        const int code = (blob[byte] >> (2 * child)) & 3;
        if (code != 0) ++nodes;
        if (code == 3) ++inner;
      }
    at += 2;
    unread.push_back(inner);
  }
  return nodes == size;
}

std::unique_ptr<octomap::OcTree> read_tree(const std::vector<std::uint8_t>& blob) {
  std::istringstream in(std::string(blob.begin(), blob.end()), std::ios::binary);
  // What readBinary reads before the data: its first line, then the header.
  std::string first_line, id;
  unsigned size = 0;
  double resolution = 0;
  std::getline(in, first_line);
  if (!OctomapHeader::readHeader(in, id, size, resolution)) return nullptr;
  const std::streamoff data = in.tellg();
  if (size > 0 && (data < 0 || !node_data_holds_the_tree(blob, static_cast<std::size_t>(data), size))) return nullptr;
  in.clear();
  in.seekg(0);
  auto tree = std::make_unique<octomap::OcTree>(0.1);
  if (!tree->readBinary(in)) return nullptr;
  return tree;
}

// Indices i of the finest voxels [i h, (i + 1) h) that overlap both [lo, hi] and the
// region's [region_lo, region_hi] along one axis (empty when last < first). Leaf faces lie
// on the lattice up to OctoMap's float coordinates (about 1e-6 h), hence the 1e-3 voxel
// tolerance.
void overlapping_voxels(double lo, double hi, double region_lo, double region_hi, double h, long long& first,
                        long long& last) {
  const double from = std::max(lo, region_lo), to = std::min(hi, region_hi);
  first = static_cast<long long>(std::floor(from / h + 1e-3));
  last = static_cast<long long>(std::ceil(to / h - 1e-3)) - 1;
  if (to <= from) last = first - 1;
}

}  // namespace

OctomapMap::OctomapMap() = default;
OctomapMap::OctomapMap(const MapUpdateLimits& limits) : limits_(limits) {}
OctomapMap::OctomapMap(OctomapMap&&) noexcept = default;
OctomapMap& OctomapMap::operator=(OctomapMap&&) noexcept = default;
OctomapMap::~OctomapMap() = default;

std::size_t OctomapMap::occupied_leaves() const {
  std::size_t count = 0;
  if (!tree_) return 0;
  for (auto it = tree_->begin_leafs(), end = tree_->end_leafs(); it != end; ++it)
    if (tree_->isNodeOccupied(*it)) ++count;
  return count;
}

std::optional<std::string> OctomapMap::apply(const std::vector<std::uint8_t>& blob, bool full, std::uint64_t version,
                                             std::uint64_t base_version, double resolution) {
  const std::string name = std::string(full ? "map" : "incremental map") + " version " + std::to_string(version);
  if (blob.empty()) return name + ": the OctoMap binary is empty";
  std::unique_ptr<octomap::OcTree> update = read_tree(blob);
  if (!update) return name + ": the OctoMap binary cannot be read";
  if (!(std::abs(update->getResolution() - resolution) <= 1e-9 * resolution))
    return name + ": the OctoMap's resolution " + std::to_string(update->getResolution()) + " m is not the message's " +
           std::to_string(resolution) + " m";
  if (full) {
    tree_ = std::move(update);
    version_ = version;
    return std::nullopt;
  }
  if (!tree_ || base_version != version_)
    return "incremental map version " + std::to_string(version) + " applies to version " +
           std::to_string(base_version) + ", the planner holds " + (tree_ ? std::to_string(version_) : "none");
  if (std::abs(update->getResolution() - tree_->getResolution()) > 1e-9)
    return "incremental map version " + std::to_string(version) + " has another resolution than its base";
  // Each changed leaf replaces the base's value on every finest voxel it covers inside
  // the region; counted first, so an update beyond the limit changes nothing.
  const double h = tree_->getResolution();
  const auto voxel_ranges = [&](const octomap::OcTree::leaf_iterator& it, long long first[3], long long last[3]) {
    const octomap::point3d c = it.getCoordinate();
    const double half = 0.5 * it.getSize();
    const double centre[3] = {c.x(), c.y(), c.z()};
    for (int a = 0; a < 3; ++a)
      overlapping_voxels(centre[a] - half, centre[a] + half, limits_.region.min[a], limits_.region.max[a], h, first[a],
                         last[a]);
  };
  double changed = 0.0;
  for (auto it = update->begin_leafs(), end = update->end_leafs(); it != end; ++it) {
    long long first[3], last[3];
    voxel_ranges(it, first, last);
    double voxels = 1.0;
    for (int a = 0; a < 3; ++a) voxels *= static_cast<double>(std::max(0LL, last[a] - first[a] + 1));
    changed += voxels;
    if (changed > limits_.max_changed_voxels)
      return name + " changes more than " + std::to_string(static_cast<long long>(limits_.max_changed_voxels)) +
             " voxels inside the planning bounds (a leaf of " + std::to_string(it.getSize()) +
             " m); a change that large must come as a full map";
  }
  for (auto it = update->begin_leafs(), end = update->end_leafs(); it != end; ++it) {
    const float value = update->isNodeOccupied(*it) ? tree_->getClampingThresMaxLog() : tree_->getClampingThresMinLog();
    long long first[3], last[3];
    voxel_ranges(it, first, last);
    for (long long i = first[0]; i <= last[0]; ++i)
      for (long long j = first[1]; j <= last[1]; ++j)
        for (long long k = first[2]; k <= last[2]; ++k)
          tree_->setNodeValue(octomap::point3d(static_cast<float>((i + 0.5) * h), static_cast<float>((j + 0.5) * h),
                                               static_cast<float>((k + 0.5) * h)),
                              value, true);
  }
  tree_->updateInnerOccupancy();
  version_ = version;
  return std::nullopt;
}

void OctomapMap::rasterize(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double resolution,
                           OccupancyGrid& grid) const {
  const Eigen::Vector3d origin = ((lo.array() / resolution).floor() - 1.0).matrix() * resolution;
  const Eigen::Vector3i size = (((hi - origin).array() / resolution).ceil() + 1.0).cast<int>().matrix();
  grid.reset(origin, resolution, size);
  for (int k = 0; k < size.z(); ++k)
    for (int j = 0; j < size.y(); ++j)
      for (int i = 0; i < size.x(); ++i) {
        const Eigen::Vector3d c = grid.voxel_center(i, j, k);
        if ((c.array() < lo.array()).any() || (c.array() > hi.array()).any()) grid.occupied[grid.index(i, j, k)] = 1;
      }
  if (!tree_) return;
  for (auto it = tree_->begin_leafs(), end = tree_->end_leafs(); it != end; ++it) {
    if (!tree_->isNodeOccupied(*it)) continue;
    const octomap::point3d p = it.getCoordinate();
    const Eigen::Vector3d centre(p.x(), p.y(), p.z());
    const double half = 0.5 * it.getSize();
    int first[3], last[3];
    for (int a = 0; a < 3; ++a) {
      covered_range(centre[a] - half, centre[a] + half, origin[a], resolution, first[a], last[a]);
      first[a] = std::max(first[a], 0);
      last[a] = std::min(last[a], size[a] - 1);
    }
    for (int k = first[2]; k <= last[2]; ++k)
      for (int j = first[1]; j <= last[1]; ++j)
        for (int i = first[0]; i <= last[0]; ++i) grid.occupied[grid.index(i, j, k)] = 1;
  }
}

std::vector<std::uint8_t> octomap_blob(const octomap::OcTree& tree) {
  std::ostringstream out(std::ios::binary);
  tree.writeBinaryConst(out);
  const std::string bytes = out.str();
  return {bytes.begin(), bytes.end()};
}

}  // namespace autotrans::planner
