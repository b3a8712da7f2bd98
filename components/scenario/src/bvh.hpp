// Bounding-volume hierarchy of axis-aligned boxes (world frame, m), built once by
// median splits along the widest axis of the items' centres.
//
// One traversal serves every query: best_first() visits nodes nearest-first by a
// caller's lower bound (signed distance to the node box for points, a clearance
// bound for segments, the entry parameter for rays) and skips a node whose bound
// exceeds the best value found so far. A node box contains its items' boxes, so any
// bound that holds for a box holds for what is inside it. No allocation per query.
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <vector>

namespace autotrans::scenario {

struct Aabb {
  Eigen::Vector3d lo;
  Eigen::Vector3d hi;
};

class Bvh {
 public:
  struct Node {
    Eigen::Vector3d lo = Eigen::Vector3d::Zero();
    Eigen::Vector3d hi = Eigen::Vector3d::Zero();
    std::uint32_t first = 0;  // leaf: first position in items(); inner: right child
    std::uint32_t count = 0;  // leaf: number of items; inner: 0 (left child follows the node)
  };

  // Item i has box boxes[i]; leaves hold at most leaf_size items.
  void build(const std::vector<Aabb>& boxes, std::uint32_t leaf_size);

  bool empty() const { return nodes_.empty(); }
  const std::vector<Node>& nodes() const { return nodes_; }
  // Item indices in leaf order.
  const std::vector<std::uint32_t>& items() const { return items_; }

  // bound(node) -> lower bound for the node's items; visit(item, best) may lower best.
  template <class Bound, class Visit>
  void best_first(double& best, const Bound& bound, const Visit& visit) const {
    if (nodes_.empty()) return;
    struct Pending {
      std::uint32_t node;
      double bound;
    };
    std::array<Pending, kMaxDepth + 2> stack;
    int top = 0;
    stack[top++] = {0, bound(nodes_[0])};
    while (top > 0) {
      const Pending pending = stack[--top];
      if (pending.bound > best) continue;
      const Node& node = nodes_[pending.node];
      if (node.count > 0) {
        for (std::uint32_t k = node.first; k < node.first + node.count; ++k) visit(items_[k], best);
        continue;
      }
      const std::uint32_t left = pending.node + 1, right = node.first;
      const double left_bound = bound(nodes_[left]), right_bound = bound(nodes_[right]);
      // Push the farther child first so the nearer is taken next.
      if (left_bound <= right_bound) {
        if (right_bound <= best) stack[top++] = {right, right_bound};
        if (left_bound <= best) stack[top++] = {left, left_bound};
      } else {
        if (left_bound <= best) stack[top++] = {left, left_bound};
        if (right_bound <= best) stack[top++] = {right, right_bound};
      }
    }
  }

  static constexpr int kMaxDepth = 60;

 private:
  void build_node(const std::vector<Aabb>& boxes, std::vector<Eigen::Vector3d>& centres,
                  std::uint32_t begin, std::uint32_t end, std::uint32_t leaf_size, int depth);

  std::vector<Node> nodes_;
  std::vector<std::uint32_t> items_;
};

}  // namespace autotrans::scenario
