#include "autotrans/sim/rotor_model.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "autotrans/vehicle/vehicle.hpp"

using namespace autotrans::sim;
namespace vehicle = autotrans::vehicle;

namespace {

vehicle::Vehicle defaults() { return vehicle::load_vehicle_file(std::string(AUTOTRANS_SOURCE_DIR) + "/config/vehicle.yaml"); }

}  // namespace

TEST(RotorModel, AllocationMatchesHandComputedTorques) {
  const vehicle::Vehicle v = defaults();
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
