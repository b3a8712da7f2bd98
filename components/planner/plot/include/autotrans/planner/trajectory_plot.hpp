// Pictures of a planned trajectory: a top view (x right, y up) and a side view
// (x right, z up) side by side in one PNG, drawn with OpenCV.
//
// Obstacles: a pixel of the top view is dark when the vertical segment through its
// centre meets a solid, a pixel of the side view when the horizontal segment along y
// does; both segments span the band of heights (top) or of y (side) that the body
// sweeps along the trajectory (the whole bounds without one). So both views are exact
// projections of the solids the body could meet: a doorway under a lintel shows open. Paths: the payload coloured by speed (blue slow .. red at
// v_max), the quadrotor in grey, and at a few instants the whole body: payload and
// quadrotor spheres and the cable. World frame ENU, metres.
#pragma once

#include <string>

#include "autotrans/planner/trajectory.hpp"
#include "autotrans/scenario/world.hpp"
#include "autotrans/vehicle/vehicle.hpp"

namespace autotrans::planner {

struct PlotOptions {
  // The body drawn is the vehicle's (cable length, radii, g); v_max starts as its speed limit.
  explicit PlotOptions(const vehicle::Vehicle& vehicle)
      : v_max(vehicle.v_max),
        cable_length(vehicle.cable_length),
        payload_radius(vehicle.payload_radius),
        quadrotor_radius(vehicle.quad_radius),
        gravity(vehicle.gravity) {}
  double pixels_per_metre = 40.0;  // scale of both views (shrunk to fit max_width)
  int max_width = 2400;            // px, of the whole picture
  int body_snapshots = 6;          // instants at which the whole body is drawn
  double v_max;                    // m/s, red end of the speed colours
  double cable_length;             // m
  double payload_radius;           // m
  double quadrotor_radius;         // m
  double gravity;                  // m/s^2
};

// Writes the PNG (to a temporary file renamed into place); throws std::runtime_error
// naming the path when it cannot be written. An empty trajectory draws the scene,
// start and goal only.
void plot_trajectory(const scenario::World& world, const PayloadTrajectory& trajectory,
                     const std::string& png_path, const PlotOptions& options);

}  // namespace autotrans::planner
