#include "autotrans/sim/depth_camera.hpp"

#include <cmath>

namespace autotrans::sim {

using runtime::ConfigError;

void add_depth_schema(runtime::ParamSchema& s) {
  const double big = 1e9;
  s.number("depth.rate_hz", 20, -big, big, "depth frames per second")
      .integer("depth.width", 160, 1, 4096, "pixels")
      .integer("depth.height", 120, 1, 4096, "pixels")
      .number("depth.fov_h_deg", 87.0, 1.0, 179.0, "horizontal field of view, degrees")
      .number("depth.fov_v_deg", 58.0, 1.0, 179.0, "vertical field of view, degrees")
      .number("depth.min_range", 0.2, -big, big, "nearest return, m")
      .number("depth.max_range", 8.0, -big, big, "farthest return, m")
      .number("depth.noise_coefficient", 0.005, -big, big, "c in sigma = c r^2, 1/m")
      .number("depth.position_x", 0.12, -1, 1, "camera position, body x, m")
      .number("depth.position_y", 0.0, -1, 1, "camera position, body y, m")
      .number("depth.position_z", 0.02, -1, 1, "camera position, body z, m")
      .number("depth.pitch_deg", 0.0, -90, 90, "camera pitched down, degrees");
}

DepthCameraParams depth_from(const runtime::Params& p, double step) {
  DepthCameraParams d;
  d.rate_hz = p.number("depth.rate_hz");
  const double ratio = 1.0 / (step * d.rate_hz);
  if (!(d.rate_hz > 0) || ratio < 1 || std::abs(ratio - std::round(ratio)) > 1e-9)
    throw ConfigError(p.origin("depth.rate_hz"), 0, "depth.rate_hz", "must be positive and divide the step rate");
  d.width = static_cast<int>(p.integer("depth.width"));
  d.height = static_cast<int>(p.integer("depth.height"));
  d.fov_h = p.number("depth.fov_h_deg") * M_PI / 180;
  d.fov_v = p.number("depth.fov_v_deg") * M_PI / 180;
  d.min_range = p.number("depth.min_range");
  d.max_range = p.number("depth.max_range");
  if (d.min_range < 0 || d.max_range <= d.min_range)
    throw ConfigError(p.origin("depth.max_range"), 0, "depth.max_range", "needs 0 <= min_range < max_range");
  d.noise_coefficient = p.number("depth.noise_coefficient");
  if (d.noise_coefficient < 0)
    throw ConfigError(p.origin("depth.noise_coefficient"), 0, "depth.noise_coefficient", "must not be negative");
  d.position = {p.number("depth.position_x"), p.number("depth.position_y"), p.number("depth.position_z")};
  d.pitch = p.number("depth.pitch_deg") * M_PI / 180;
  return d;
}

DepthCamera::DepthCamera(const DepthCameraParams& params, uint64_t seed) : params_(params), random_(seed) {
  const double fx = 0.5 * params.width / std::tan(0.5 * params.fov_h);
  const double fy = 0.5 * params.height / std::tan(0.5 * params.fov_v);
  rays_.reserve(static_cast<size_t>(params.width * params.height));
  for (int v = 0; v < params.height; ++v)
    for (int u = 0; u < params.width; ++u)
      rays_.push_back(
          Eigen::Vector3d(1.0, -((u + 0.5) - 0.5 * params.width) / fx, -((v + 0.5) - 0.5 * params.height) / fy)
              .normalized());
  // Pitching down is a positive rotation about the body y axis (FLU).
  mount_ = Eigen::Quaterniond(Eigen::AngleAxisd(params.pitch, Eigen::Vector3d::UnitY()));
}

void DepthCamera::capture(const scenario::World& world, const Eigen::Vector3d& quad_position,
                          const Eigen::Quaterniond& quad_attitude, DepthFrame& frame) {
  frame.sensor_attitude = quad_attitude * mount_;
  frame.sensor_position = quad_position + quad_attitude * params_.position;
  const Eigen::Matrix3d to_world = frame.sensor_attitude.toRotationMatrix();
  frame.points_xyz.clear();
  frame.points_xyz.reserve(rays_.size() * 3);
  world_rays_.resize(rays_.size());
  for (std::size_t k = 0; k < rays_.size(); ++k) world_rays_[k] = to_world * rays_[k];
  world.raycast_image(frame.sensor_position, world_rays_, params_.width, params_.max_range, depths_);
  for (std::size_t k = 0; k < rays_.size(); ++k) {
    const Eigen::Vector3d& ray = rays_[k];
    const std::optional<double> hit = depths_[k] < 0.0 ? std::nullopt : std::optional<double>(depths_[k]);
    if (!hit || *hit < params_.min_range) continue;
    const double range = *hit + params_.noise_coefficient * (*hit) * (*hit) * normal_(random_);
    if (range < params_.min_range || range > params_.max_range) continue;
    frame.points_xyz.push_back(static_cast<float>(ray.x() * range));
    frame.points_xyz.push_back(static_cast<float>(ray.y() * range));
    frame.points_xyz.push_back(static_cast<float>(ray.z() * range));
  }
}

}  // namespace autotrans::sim
