// Generic (non-hover) states and inputs shared by the NMPC tests.
#pragma once

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <string>

#include "autotrans/nmpc/model.hpp"

namespace autotrans::nmpc::test {

// A swinging, tilted, moving state that satisfies the cable constraint exactly:
// x_L = x_Q + l rho, |rho| = 1, rho . rho_dot = 0, v_L = v_Q + l rho_dot, |q| = 1.
inline State swinging_state(const ModelParams& params, unsigned seed) {
  using namespace index;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(-1, 1);
  const Eigen::Vector3d x_q(uniform(rng), uniform(rng), 1.5 + uniform(rng));
  const Eigen::Vector3d v_q(uniform(rng), uniform(rng), uniform(rng));
  const Eigen::Vector3d rho = (Eigen::Vector3d(0.4 * uniform(rng), 0.4 * uniform(rng), -1)).normalized();
  Eigen::Vector3d rho_dot(uniform(rng), uniform(rng), uniform(rng));
  rho_dot -= rho.dot(rho_dot) * rho;
  const Eigen::Vector4d q = Eigen::Vector4d(1, 0.3 * uniform(rng), 0.3 * uniform(rng), uniform(rng)).normalized();
  State x;
  x.segment<3>(kQuadPosition) = x_q;
  x.segment<3>(kPayloadPosition) = x_q + params.cable_length * rho;
  x.segment<3>(kQuadVelocity) = v_q;
  x.segment<3>(kPayloadVelocity) = v_q + params.cable_length * rho_dot;
  x.segment<3>(kCableDirection) = rho;
  x.segment<3>(kCableRate) = rho_dot;
  x.segment<4>(kAttitude) = q;
  return x;
}

inline Input some_input() {
  Input u;
  u << 15.3, 0.7, -1.1, 0.4;
  return u;
}

inline ExternalForces some_forces() {
  ExternalForces f;
  f.on_quad = Eigen::Vector3d(0.8, -0.5, 0.3);
  f.on_payload = Eigen::Vector3d(-0.2, 0.6, -0.4);
  return f;
}

// Expects params.validate() to throw std::invalid_argument whose message names `field`.
template <class Params>
void expect_rejected_naming(const Params& params, const std::string& field) {
  try {
    params.validate();
    ADD_FAILURE() << "validate() accepted a bad " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

}  // namespace autotrans::nmpc::test
