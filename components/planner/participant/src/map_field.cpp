#include "autotrans/planner/map_field.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>


namespace autotrans::planner {

scenario::Bounds map_region(const std::vector<Eigen::Vector3d>& points, double margin, double hanging_height,
                            const scenario::Bounds& bounds) {
  if (points.empty()) throw std::invalid_argument("map_region: no points");
  Eigen::Vector3d lo = points.front(), hi = points.front();
  for (const Eigen::Vector3d& p : points) {
    if (!p.allFinite()) throw std::invalid_argument("map_region: a point is not finite");
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  hi.z() += hanging_height;
  const Eigen::Vector3d grow = Eigen::Vector3d::Constant(margin);
  scenario::Bounds region{(lo - grow).cwiseMax(bounds.min), (hi + grow).cwiseMin(bounds.max)};
  region.min = region.min.cwiseMin(bounds.max);  // points beyond the bounds: a face of them
  region.max = region.max.cwiseMax(bounds.min);
  return region;
}

bool contains(const scenario::Bounds& outer, const scenario::Bounds& inner) {
  return (outer.min.array() <= inner.min.array()).all() && (inner.max.array() <= outer.max.array()).all();
}

std::vector<Eigen::Vector3d> sampled_positions(const PayloadTrajectory& trajectory, double from_time, double step) {
  std::vector<Eigen::Vector3d> out;
  const double end = trajectory.duration();
  for (double t = std::max(0.0, from_time); t < end; t += step) out.push_back(trajectory.position(t));
  out.push_back(trajectory.position(end));
  return out;
}

MapField::MapField(const scenario::Bounds& bounds, double margin, double hanging_height, const EsdfParams& esdf)
    : bounds_(bounds), margin_(margin), hanging_height_(hanging_height), esdf_params_(esdf) {
  if (!(std::isfinite(margin) && margin > 0.0)) throw std::invalid_argument("MapField: margin must be finite and > 0");
  if (!(std::isfinite(hanging_height) && hanging_height >= 0.0))
    throw std::invalid_argument("MapField: hanging_height must be finite and >= 0");
  esdf.validate();
}

bool MapField::cover(const OctomapMap& map, const std::vector<Eigen::Vector3d>& points) {
  if (map.empty()) throw std::logic_error("MapField::cover: no map yet");
  const scenario::Bounds wanted = points.empty() ? bounds_ : map_region(points, margin_, hanging_height_, bounds_);
  if (esdf_ && !stale_ && contains(region_, wanted)) return false;
  const auto start = std::chrono::steady_clock::now();
  map.rasterize(wanted.min, wanted.max, esdf_params_.resolution, grid_);
  if (esdf_) {
    esdf_->rebuild(grid_, esdf_params_);  // in place: no fresh pages for a box no larger than before
  } else {
    esdf_ = std::make_unique<Esdf>(grid_, esdf_params_);
  }
  region_ = wanted;
  stale_ = false;
  ++builds_;
  build_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return true;
}

const Esdf& MapField::esdf() const {
  if (!esdf_) throw std::logic_error("MapField::esdf: nothing built yet");
  return *esdf_;
}

}  // namespace autotrans::planner
