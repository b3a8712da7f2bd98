// The hybrid A* loop of the kinodynamic front end (see kinodynamic_astar.hpp).
#include "autotrans/planner/kinodynamic_astar.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace autotrans::planner {
namespace {

constexpr std::uint64_t kEmptyKey = ~std::uint64_t{0};

std::uint64_t mix(std::uint64_t key) {  // splitmix64 finaliser
  key ^= key >> 30;
  key *= 0xbf58476d1ce4e5b9ULL;
  key ^= key >> 27;
  key *= 0x94d049bb133111ebULL;
  return key ^ (key >> 31);
}

bool open_after(const auto& lhs, const auto& rhs) {  // min-heap on priority, then node index
  if (lhs.priority != rhs.priority) return lhs.priority > rhs.priority;
  return lhs.node > rhs.node;
}

const KinodynamicAstarParams& validated(const KinodynamicAstarParams& params) {
  params.validate();
  return params;
}

// The swing inputs of KinodynamicAstarParams::lean_input_azimuths. The cable direction is
// w / |w| with w = u + g e_z; for the unit direction d at lean phi, w = s d and
// |s d - g e_z|^2 = s^2 - 2 s g cos(phi) + g^2 <= a_max^2 gives
// s in [g cos(phi) - r, g cos(phi) + r], r = sqrt(a_max^2 - g^2 sin^2(phi)),
// and the taut cable needs s cos(phi) >= tension_epsilon.
void append_lean_inputs(const KinodynamicAstarParams& p, std::vector<Eigen::Vector3d>& inputs) {
  if (p.lean_input_azimuths <= 0) return;
  const double g = p.gravity, pi = std::numbers::pi;
  for (int step = 1; step <= p.lean_input_steps; ++step) {
    const double lean = p.lean_input_max_deg * pi / 180.0 * step / p.lean_input_steps;
    const double reach = p.a_max * p.a_max - g * g * std::sin(lean) * std::sin(lean);
    if (reach < 0.0) continue;  // this lean needs more than a_max
    const double s_low = std::max(g * std::cos(lean) - std::sqrt(reach), p.tension_epsilon / std::cos(lean));
    const double s_high = (g * std::cos(lean) + std::sqrt(reach)) * (1.0 - 1e-9);
    if (s_low > s_high) continue;
    for (int k = 0; k < p.lean_input_azimuths; ++k) {
      const double azimuth = 2.0 * pi * k / p.lean_input_azimuths;
      const Eigen::Vector3d d(std::sin(lean) * std::cos(azimuth), std::sin(lean) * std::sin(azimuth), std::cos(lean));
      for (const double s : {s_high, s_low}) inputs.push_back(s * d - g * Eigen::Vector3d::UnitZ());
    }
  }
}

}  // namespace

// ---- cell table: linear probing, power-of-two capacity, load <= 1/2 ----
void KinodynamicAstar::CellTable::reset() {
  if (keys_.empty()) {
    keys_.assign(std::size_t{1} << 14, kEmptyKey);
    values_.assign(keys_.size(), -1);
  } else {
    std::fill(keys_.begin(), keys_.end(), kEmptyKey);
  }
  size_ = 0;
}

std::int32_t KinodynamicAstar::CellTable::find(std::uint64_t key) const {
  const std::size_t mask = keys_.size() - 1;
  for (std::size_t slot = mix(key) & mask;; slot = (slot + 1) & mask) {
    if (keys_[slot] == key) return values_[slot];
    if (keys_[slot] == kEmptyKey) return -1;
  }
}

void KinodynamicAstar::CellTable::insert(std::uint64_t key, std::int32_t node) {
  if (2 * (size_ + 1) > keys_.size()) grow();
  const std::size_t mask = keys_.size() - 1;
  std::size_t slot = mix(key) & mask;
  while (keys_[slot] != kEmptyKey && keys_[slot] != key) slot = (slot + 1) & mask;
  if (keys_[slot] == kEmptyKey) ++size_;
  keys_[slot] = key;
  values_[slot] = node;
}

void KinodynamicAstar::CellTable::grow() {
  std::vector<std::uint64_t> old_keys(keys_.size() * 2, kEmptyKey);
  std::vector<std::int32_t> old_values(keys_.size() * 2, -1);
  old_keys.swap(keys_);
  old_values.swap(values_);
  size_ = 0;
  for (std::size_t i = 0; i < old_keys.size(); ++i) {
    if (old_keys[i] != kEmptyKey) insert(old_keys[i], old_values[i]);
  }
}

// ---- search ----
KinodynamicAstar::KinodynamicAstar(const KinodynamicAstarParams& params)
    : params_(validated(params)),
      bubbles_(params.cable_length, params.payload_radius, params.quadrotor_radius,
               params.cable_bubble_radius) {
  const int n = params_.input_samples_per_axis;
  const double step = 2.0 * params_.a_max / (n - 1);
  for (int ix = 0; ix < n; ++ix) {
    for (int iy = 0; iy < n; ++iy) {
      for (int iz = 0; iz < n; ++iz) {
        const Eigen::Vector3d u(-params_.a_max + ix * step, -params_.a_max + iy * step,
                                -params_.a_max + iz * step);
        const bool within_norm = u.norm() <= params_.a_max * (1.0 + 1e-12);
        const bool taut = u.z() >= -params_.gravity + params_.tension_epsilon;
        if (within_norm && taut) inputs_.push_back(u);
      }
    }
  }
  append_lean_inputs(params_, inputs_);
  const Eigen::Array3d extent = params_.bounds_max - params_.bounds_min;
  position_cells_ = (extent / params_.position_resolution).floor().cast<int>() + 1;
  velocity_cells_ = static_cast<int>(std::floor(2.0 * params_.v_max / params_.velocity_resolution)) + 1;
  const double cells = static_cast<double>(position_cells_.prod()) * std::pow(velocity_cells_, 3);
  if (!(cells < 9.0e18)) {
    throw std::invalid_argument(
        "KinodynamicAstarParams.position_resolution: too many hash cells for the bounds");
  }
}

bool KinodynamicAstar::in_bounds(const Eigen::Vector3d& position) const {
  return (position.array() >= params_.bounds_min.array()).all() &&
         (position.array() <= params_.bounds_max.array()).all();
}

std::uint64_t KinodynamicAstar::cell_key(const Eigen::Vector3d& position,
                                         const Eigen::Vector3d& velocity) const {
  std::uint64_t key = 0;
  for (int axis = 0; axis < 3; ++axis) {
    const double cell =
        std::floor((position(axis) - params_.bounds_min(axis)) / params_.position_resolution);
    key = key * static_cast<std::uint64_t>(position_cells_(axis)) +
          static_cast<std::uint64_t>(std::clamp(cell, 0.0, position_cells_(axis) - 1.0));
  }
  for (int axis = 0; axis < 3; ++axis) {
    const double cell = std::floor((velocity(axis) + params_.v_max) / params_.velocity_resolution);
    key = key * static_cast<std::uint64_t>(velocity_cells_) +
          static_cast<std::uint64_t>(std::clamp(cell, 0.0, velocity_cells_ - 1.0));
  }
  return key;
}

double KinodynamicAstar::heuristic(const Eigen::Vector3d& position,
                                   const Eigen::Vector3d& velocity,
                                   const Eigen::Vector3d& goal) const {
  double cost = optimal_obvp_to_rest(goal - position, velocity, params_.lambda_T).cost;
  if (guide_ != nullptr) {
    const double detour = guide_->distance(position) - (goal - position).norm();
    if (std::isfinite(detour) && detour > 0.0) cost += params_.guide_weight * params_.lambda_T * detour / params_.v_max;
  }
  return params_.heuristic_weight * cost;
}

void KinodynamicAstar::push_open(std::int32_t node, const Eigen::Vector3d& goal) {
  const Node& n = nodes_[static_cast<std::size_t>(node)];
  open_.push_back({n.cost_to_come + heuristic(n.position, n.velocity, goal), n.cost_to_come, node});
  std::push_heap(open_.begin(), open_.end(),
                 [](const OpenEntry& a, const OpenEntry& b) { return open_after(a, b); });
}

KinodynamicAstarResult KinodynamicAstar::search(const Eigen::Vector3d& start_position,
                                                const Eigen::Vector3d& start_velocity,
                                                const Eigen::Vector3d& goal_position,
                                                const DistanceField& field) {
  const KinodynamicAstarParams& p = params_;
  KinodynamicAstarResult result;
  const auto fail = [&](SearchStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    return result;
  };
  const Eigen::Vector3d hanging(0.0, 0.0, -1.0);  // rho at rest
  if (!in_bounds(start_position)) return fail(SearchStatus::kStartOutsideBounds, "start outside bounds");
  if (!in_bounds(goal_position)) return fail(SearchStatus::kGoalOutsideBounds, "goal outside bounds");
  if (start_velocity.norm() > p.v_max) return fail(SearchStatus::kStartInfeasible, "start speed above v_max");
  if (!bubbles_.clear(field, start_position, hanging, p.safety_margin)) {
    return fail(SearchStatus::kStartInCollision, "start in collision");
  }
  if (!bubbles_.clear(field, goal_position, hanging, p.safety_margin)) {
    return fail(SearchStatus::kGoalInCollision, "goal in collision");
  }

  nodes_.clear();
  open_.clear();
  cells_.reset();
  nodes_.push_back({start_position, start_velocity, Eigen::Vector3d::Zero(), 0.0, -1, false});
  cells_.insert(cell_key(start_position, start_velocity), 0);
  push_open(0, goal_position);
  const auto heap_order = [](const OpenEntry& a, const OpenEntry& b) { return open_after(a, b); };
  const double tau = p.primitive_duration;

  while (!open_.empty()) {
    std::pop_heap(open_.begin(), open_.end(), heap_order);
    const OpenEntry entry = open_.back();
    open_.pop_back();
    const std::int32_t current = entry.node;
    if (nodes_[static_cast<std::size_t>(current)].closed ||
        entry.cost_to_come != nodes_[static_cast<std::size_t>(current)].cost_to_come) {
      continue;  // stale entry of a node improved or expanded since
    }
    if (result.expansions >= p.max_expansions) break;
    if (result.expansions % 16 == 0 && std::chrono::steady_clock::now() > deadline_) {
      return fail(SearchStatus::kNoPathFound,
                  "no path found within the time budget (" + std::to_string(result.expansions) + " expansions)");
    }
    nodes_[static_cast<std::size_t>(current)].closed = true;
    const Eigen::Vector3d position = nodes_[static_cast<std::size_t>(current)].position;
    const Eigen::Vector3d velocity = nodes_[static_cast<std::size_t>(current)].velocity;
    const double cost_to_come = nodes_[static_cast<std::size_t>(current)].cost_to_come;
    const std::uint64_t current_key = cell_key(position, velocity);

    if (result.expansions % p.shot_interval == 0) {
      ++result.shots_tried;
      const ObvpOptimum optimum = optimal_obvp_to_rest(goal_position - position, velocity, p.lambda_T);
      // The cost-optimal duration first; when only the speed/acceleration/tension limits
      // fail, slower shots (duration x shot_slowdown, up to shot_retries times) are tried.
      double duration = optimum.duration;
      for (int attempt = 0; duration > 0.0 && attempt <= p.shot_retries; ++attempt) {
        const CubicSegment shot = obvp_cubic_to_rest(position, velocity, goal_position, duration);
        const Eigen::Vector3d& incoming = nodes_[static_cast<std::size_t>(current)].input;
        SegmentCheck check = check_segment(shot, field);
        if (check == SegmentCheck::kFeasible && p.check_joint_swing &&
            !joint_is_clear(position, incoming, shot.acceleration(0.0), field)) {
          check = SegmentCheck::kCollision;
        }
        if (check == SegmentCheck::kFeasible) {
          result.status = SearchStatus::kSuccess;
          result.message = "success";
          ++result.expansions;
          result.path = build_path(current, shot);
          return result;
        }
        if (check != SegmentCheck::kLimitViolated) break;
        duration *= p.shot_slowdown;
      }
    }
    ++result.expansions;

    for (const Eigen::Vector3d& u : inputs_) {
      const CubicSegment primitive = CubicSegment::constant_acceleration(position, velocity, u, tau);
      const Eigen::Vector3d end_position = primitive.position(tau);
      const Eigen::Vector3d end_velocity = primitive.velocity(tau);
      if (end_velocity.norm() > p.v_max || !in_bounds(end_position)) continue;
      const std::uint64_t key = cell_key(end_position, end_velocity);
      if (key == current_key) continue;
      const std::int32_t existing = cells_.find(key);
      const double cost = cost_to_come + (u.squaredNorm() + p.lambda_T) * tau;  // eq. (17)
      if (existing >= 0) {
        const Node& other = nodes_[static_cast<std::size_t>(existing)];
        if (other.closed || cost >= other.cost_to_come) continue;
      }
      if (check_segment(primitive, field) != SegmentCheck::kFeasible) continue;
      const Eigen::Vector3d& incoming = nodes_[static_cast<std::size_t>(current)].input;
      if (p.check_joint_swing && !joint_is_clear(position, incoming, u, field)) continue;
      const Node child{end_position, end_velocity, u, cost, current, false};
      std::int32_t index = existing;
      if (existing >= 0) {
        nodes_[static_cast<std::size_t>(existing)] = child;
      } else {
        index = static_cast<std::int32_t>(nodes_.size());
        nodes_.push_back(child);
        cells_.insert(key, index);
      }
      push_open(index, goal_position);
    }
  }
  return fail(SearchStatus::kNoPathFound,
              "no path found within " + std::to_string(result.expansions) + " expansions");
}

KinodynamicPath KinodynamicAstar::build_path(std::int32_t last_node, const CubicSegment& shot) const {
  KinodynamicPath path;
  for (std::int32_t node = last_node; nodes_[static_cast<std::size_t>(node)].parent >= 0;
       node = nodes_[static_cast<std::size_t>(node)].parent) {
    const Node& child = nodes_[static_cast<std::size_t>(node)];
    const Node& parent = nodes_[static_cast<std::size_t>(child.parent)];
    path.segments.push_back(CubicSegment::constant_acceleration(
        parent.position, parent.velocity, child.input, params_.primitive_duration));
  }
  std::reverse(path.segments.begin(), path.segments.end());
  path.segments.push_back(shot);
  double effort = 0.0;
  for (const CubicSegment& segment : path.segments) effort += segment.control_effort();
  path.cost = effort + params_.lambda_T * path.duration();
  return path;
}

}  // namespace autotrans::planner
