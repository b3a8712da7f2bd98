#include "bvh.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace autotrans::scenario {

namespace {

// Node boxes are widened by this much (m) so that a ray lying exactly in an item's
// face plane still enters the node; every bound stays a lower bound.
constexpr double kPad = 1e-9;

}  // namespace

void Bvh::build(const std::vector<Aabb>& boxes, std::uint32_t leaf_size) {
  nodes_.clear();
  items_.resize(boxes.size());
  std::iota(items_.begin(), items_.end(), 0u);
  if (boxes.empty()) return;
  std::vector<Eigen::Vector3d> centres(boxes.size());
  for (std::size_t i = 0; i < boxes.size(); ++i) centres[i] = 0.5 * (boxes[i].lo + boxes[i].hi);
  nodes_.reserve(2 * (boxes.size() / std::max<std::uint32_t>(leaf_size, 1) + 1));
  build_node(boxes, centres, 0, static_cast<std::uint32_t>(boxes.size()),
             std::max<std::uint32_t>(leaf_size, 1), 0);
}

void Bvh::build_node(const std::vector<Aabb>& boxes, std::vector<Eigen::Vector3d>& centres,
                     std::uint32_t begin, std::uint32_t end, std::uint32_t leaf_size, int depth) {
  if (depth > kMaxDepth) throw std::logic_error("Bvh: tree deeper than its traversal stack");
  const std::uint32_t index = static_cast<std::uint32_t>(nodes_.size());
  nodes_.push_back(Node{});
  Eigen::Vector3d lo = boxes[items_[begin]].lo, hi = boxes[items_[begin]].hi;
  Eigen::Vector3d centre_lo = centres[items_[begin]], centre_hi = centre_lo;
  for (std::uint32_t k = begin + 1; k < end; ++k) {
    lo = lo.cwiseMin(boxes[items_[k]].lo);
    hi = hi.cwiseMax(boxes[items_[k]].hi);
    centre_lo = centre_lo.cwiseMin(centres[items_[k]]);
    centre_hi = centre_hi.cwiseMax(centres[items_[k]]);
  }
  nodes_[index].lo = lo.array() - kPad;
  nodes_[index].hi = hi.array() + kPad;
  if (end - begin <= leaf_size) {
    nodes_[index].first = begin;
    nodes_[index].count = end - begin;
    return;
  }
  int axis = 0;
  (centre_hi - centre_lo).maxCoeff(&axis);
  const std::uint32_t middle = begin + (end - begin) / 2;
  std::nth_element(items_.begin() + begin, items_.begin() + middle, items_.begin() + end,
                   [&](std::uint32_t x, std::uint32_t y) { return centres[x][axis] < centres[y][axis]; });
  build_node(boxes, centres, begin, middle, leaf_size, depth + 1);
  nodes_[index].first = static_cast<std::uint32_t>(nodes_.size());
  nodes_[index].count = 0;
  build_node(boxes, centres, middle, end, leaf_size, depth + 1);
}

}  // namespace autotrans::scenario
