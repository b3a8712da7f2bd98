#pragma once
// The obstacle query the front end needs: Euclidean distance (m) from a world-frame point
// (ENU, m) to the nearest solid, positive in free space. The whole-body check assumes the
// field is 1-Lipschitz (|d(p) - d(q)| <= |p - q|), as an exact or ESDF distance is up to
// its interpolation error. Any class with a matching `distance` method (for example
// autotrans::planner::Esdf) can be passed through DistanceFieldRef without inheriting.
#include <Eigen/Core>

namespace autotrans::planner {

class DistanceField {
 public:
  virtual ~DistanceField() = default;
  /// Distance to the nearest solid, m (> 0 free, <= 0 inside or touching).
  [[nodiscard]] virtual double distance(const Eigen::Vector3d& point) const = 0;
};

/// Non-owning adapter: wraps any `Field` with `double distance(const Eigen::Vector3d&) const`.
template <class Field>
class DistanceFieldRef final : public DistanceField {
 public:
  explicit DistanceFieldRef(const Field& field) : field_(field) {}
  [[nodiscard]] double distance(const Eigen::Vector3d& point) const override {
    return field_.distance(point);
  }

 private:
  const Field& field_;
};

}  // namespace autotrans::planner
