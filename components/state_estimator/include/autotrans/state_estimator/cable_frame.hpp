// The "cable frame" in which the cable IMU reports (idl/state.idl, ImuSample on
// `<vehicle>/cable_imu`). World frame ENU (z up).
//
// Given the cable direction rho (unit, quadrotor mount -> payload):
//   z_c = -rho                                   (from the payload up the cable)
//   e   = e_x, or e_y when |z_c . e_x| > 0.9     (the cable within ~25.8 deg of the x axis)
//   x_c = (e - (e . z_c) z_c) / |e - (e . z_c) z_c|
//   y_c = z_c x x_c
// The frame is returned as the rotation matrix C = [x_c y_c z_c] (columns: the cable
// axes in world), so a vector v_c in the cable frame is C v_c in world.
//
// This is the rule of the simulator (sim::cable_frame, sim/src/simulator.cpp),
// re-implemented here so the estimator does not depend on the simulator; the unit
// tests check that the two agree. The frame jumps by a rotation about z_c where
// |z_c . e_x| crosses 0.9: an estimate of rho on the other side of that cone than
// the true cable would rotate the cable IMU's readings by about 90 deg, so the
// estimator is only meant for cables more than ~26 deg away from the horizontal x axis
// (a hanging or swinging payload is far from it).
#pragma once

#include <Eigen/Core>

namespace autotrans::state_estimator {

// |z_c . e_x| above which the reference axis switches from e_x to e_y.
inline constexpr double kCableFrameSwitch = 0.9;

// cable_direction need not be unit (it is normalised), must be non-zero.
Eigen::Matrix3d cable_frame(const Eigen::Vector3d& cable_direction);

// d (C(d) v) / d d: how a vector v given in the cable frame moves in world when the
// (not necessarily unit, non-zero) cable vector d changes, v held fixed. With
// n = |d|, z = -d/n, e the reference axis (index k) of the rule above,
// u = e - z_k z, s = |u|, x = u/s, y = z x x:
//   dz/dd = -(I - z z^T)/n,   dx/dz = -(I - x x^T)(z e^T + z_k I)/s,
//   dy/dz = -[x]x + [z]x dx/dz,
//   d(C v)/dd = (v_x dx/dz + v_y dy/dz + v_z I) dz/dd.
// The derivative of the branch in use (the frame jumps on the switching cone).
Eigen::Matrix3d cable_frame_jacobian(const Eigen::Vector3d& cable_direction, const Eigen::Vector3d& v);

}  // namespace autotrans::state_estimator
