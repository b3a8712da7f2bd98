#include "autotrans/planner/map_field.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "autotrans/planner/replan.hpp"

namespace autotrans::planner {

MapField::MapField(const scenario::Bounds& bounds, double margin, const EsdfParams& esdf)
    : bounds_(bounds), margin_(margin), esdf_params_(esdf) {
  if (!(std::isfinite(margin) && margin > 0.0)) throw std::invalid_argument("MapField: margin must be finite and > 0");
  esdf.validate();
}

bool MapField::cover(const OctomapMap& map, const std::vector<Eigen::Vector3d>& points) {
  if (map.empty()) throw std::logic_error("MapField::cover: no map yet");
  const scenario::Bounds wanted = points.empty() ? bounds_ : map_region(points, margin_, bounds_);
  if (esdf_ && !stale_ && contains(region_, wanted)) return false;
  const auto start = std::chrono::steady_clock::now();
  map.rasterize(wanted.min, wanted.max, esdf_params_.resolution, grid_);
  esdf_ = std::make_unique<Esdf>(grid_, esdf_params_);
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
