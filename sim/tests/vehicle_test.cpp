#include "autotrans/sim/vehicle.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "autotrans/sim/rotor_model.hpp"

using namespace autotrans::sim;
using autotrans::runtime::ConfigError;
using autotrans::runtime::Params;

namespace {

VehicleParams defaults() {
  Params params(vehicle_schema());
  params.load_file(std::string(AUTOTRANS_SOURCE_DIR) + "/config/vehicle.yaml");
  return vehicle_from(params);
}

std::string error_key(const std::string& assignment) {
  Params params(vehicle_schema());
  params.set_from_string(assignment, "--set");
  try {
    vehicle_from(params);
  } catch (const ConfigError& error) {
    return error.key();
  }
  return "";
}

}  // namespace

TEST(Vehicle, RepositoryDefaultsAreTheIssueValues) {
  const VehicleParams v = defaults();
  EXPECT_DOUBLE_EQ(v.quad_mass, 1.150);
  EXPECT_DOUBLE_EQ(v.payload_mass, 0.283);
  EXPECT_DOUBLE_EQ(v.cable_length, 0.668);
  // 8.98132e-9 N/rpm^2 in N/(rad/s)^2: times (60 / 2 pi)^2.
  EXPECT_NEAR(v.rotor.thrust_coefficient, 8.98132e-9 * std::pow(60.0 / (2 * M_PI), 2), 1e-18);
  EXPECT_NEAR(v.rotor.max_speed, 45000 * 2 * M_PI / 60, 1e-9);
}

TEST(Vehicle, NonPhysicalValuesNameTheKey) {
  EXPECT_EQ(error_key("quad_mass=-1"), "quad_mass");
  EXPECT_EQ(error_key("cable_length=0"), "cable_length");
  EXPECT_EQ(error_key("rotor.min_rpm=50000"), "rotor.min_rpm");
  EXPECT_EQ(error_key("inertia.zz=1"), "inertia");
  EXPECT_EQ(error_key("rotor.max_rpm=5000"), "rotor.max_rpm");  // cannot lift
  EXPECT_EQ(error_key("thrust_min=50"), "thrust_min");
}

TEST(RotorModel, AllocationMatchesHandComputedTorques) {
  const VehicleParams v = defaults();
  const RotorModel model(v.rotor);
  const double kf = v.rotor.thrust_coefficient, km = v.rotor.drag_coefficient;
  const double arm = v.rotor.arm_length * std::sqrt(0.5);
  // Front-right rotor alone at r = (a, -a, 0) with f = (0, 0, F): tau = r x f = (-a F, -a F, 0).
  Eigen::Vector4d n(1000, 0, 0, 0);
  Eigen::Vector4d w = model.wrench(n, Eigen::Vector4d::Zero());
  EXPECT_NEAR(w(0), kf * 1e6, 1e-12);
  EXPECT_NEAR(w(1), -arm * kf * 1e6, 1e-12);
  EXPECT_NEAR(w(2), -arm * kf * 1e6, 1e-12);
  EXPECT_NEAR(w(3), -km * 1e6, 1e-15);  // counter-clockwise rotor turns the body clockwise
  // Equal speeds: no torque.
  w = model.wrench(Eigen::Vector4d::Constant(2000), Eigen::Vector4d::Zero());
  EXPECT_NEAR(w.tail<3>().norm(), 0, 1e-12);
  // Spinning up the clockwise pair yaws the body counter-clockwise (reaction of J_p n_dot).
  w = model.wrench(Eigen::Vector4d::Zero(), Eigen::Vector4d(0, 0, 100, 100));
  EXPECT_NEAR(w(3), 2 * v.rotor.rotor_inertia * 100, 1e-15);
  // G1^-1 inverts G1.
  const Eigen::Vector4d target(14.0, 0.01, -0.02, 0.003);
  EXPECT_NEAR((model.g1() * model.squared_speeds_for(target) - target).norm(), 0, 1e-9);
}
