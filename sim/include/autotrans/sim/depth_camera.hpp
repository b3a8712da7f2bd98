// A depth camera fixed on the quadrotor, ray cast against the scenario's exact
// geometry. Pinhole model: pixel (u, v) of a W x H image with horizontal and
// vertical fields of view fov_h, fov_v looks along the sensor-frame ray
//     (1, -(u + 1/2 - W/2) / f_x, -(v + 1/2 - H/2) / f_y),  f_x = (W/2) / tan(fov_h/2),
// sensor frame x forward, y left, z up (FLU, as the body). The camera sits at
// `position` in the body frame, pitched down by `pitch`. Each return within
// [min_range, max_range] gives one point (sensor frame, m) at the measured range
// r + N(0, (c r^2)^2), the quadratic growth of stereo depth error.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <random>
#include <vector>

#include "autotrans/runtime/params.hpp"
#include "autotrans/scenario/world.hpp"

namespace autotrans::sim {

struct DepthCameraParams {
  double rate_hz = 20;
  int width = 160, height = 120;
  double fov_h = 87.0 * M_PI / 180, fov_v = 58.0 * M_PI / 180;  // rad
  double min_range = 0.2, max_range = 8.0;                       // m
  double noise_coefficient = 0.005;                              // c, 1/m
  Eigen::Vector3d position = Eigen::Vector3d(0.12, 0, 0.02);     // body frame, m
  double pitch = 0.0;                                            // rad, down positive
};

// Schema keys "depth.*" of config/sim.yaml.
void add_depth_schema(runtime::ParamSchema& schema);
DepthCameraParams depth_from(const runtime::Params& params, double step);

struct DepthFrame {
  Eigen::Vector3d sensor_position;     // world, m
  Eigen::Quaterniond sensor_attitude;  // sensor to world
  std::vector<float> points_xyz;       // sensor frame, 3 per return
};

class DepthCamera {
 public:
  DepthCamera(const DepthCameraParams& params, uint64_t seed);
  // Fills `frame` (its buffer is reused: no allocation after the first frame).
  void capture(const scenario::World& world, const Eigen::Vector3d& quad_position,
               const Eigen::Quaterniond& quad_attitude, DepthFrame& frame);
  const DepthCameraParams& params() const { return params_; }
  const std::vector<Eigen::Vector3d>& rays() const { return rays_; }  // unit, sensor frame

 private:
  DepthCameraParams params_;
  std::vector<Eigen::Vector3d> rays_;
  std::vector<Eigen::Vector3d> world_rays_;  // per frame, kept to avoid reallocation
  std::vector<double> depths_;
  Eigen::Quaterniond mount_;  // sensor to body
  std::mt19937_64 random_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace autotrans::sim
