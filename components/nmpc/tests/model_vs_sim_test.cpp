// Independent check: the NMPC model and the simulator's physics (autotrans_sim, rotors,
// rigid-body attitude) describe the same system. For one state, the same total thrust
// (equal rotor speeds, no rotor acceleration) and the same body rates, with a zero cable
// mount offset and no drag, both must give the same accelerations and tension.
#include <gtest/gtest.h>

#include <cmath>

#include "autotrans/nmpc/model.hpp"
#include "autotrans/sim/physics.hpp"
#include "test_states.hpp"

namespace {

autotrans::vehicle::Vehicle vehicle() {
  autotrans::vehicle::Vehicle v =
      autotrans::vehicle::load_vehicle_file(std::string(AUTOTRANS_SOURCE_DIR) + "/config/vehicle.yaml");
  v.cable_mount = Eigen::Vector3d::Zero();
  return v;
}

}  // namespace

TEST(ModelVsSimulator, AccelerationsAndTensionAgree) {
  using namespace autotrans::nmpc;
  const autotrans::vehicle::Vehicle v = vehicle();
  ModelParams params;
  params.quad_mass = v.quad_mass;
  params.payload_mass = v.payload_mass;
  params.cable_length = v.cable_length;
  params.gravity = v.gravity;
  const PayloadModel model(params);
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const State x = test::swinging_state(params, seed);
    Input u = test::some_input();
    ExternalForces forces = test::some_forces();
    // Equal rotor speeds: the collective thrust is 4 k_f n^2 and the rotor torques are
    // (nearly) balanced; rotor torques do not enter the translational dynamics.
    const double speed = std::sqrt(u(0) / (4 * v.rotor.thrust_coefficient));
    ASSERT_LT(speed, v.rotor.max_speed);
    autotrans::sim::PhysicsState s;
    using namespace index;
    s.quad_position = x.segment<3>(kQuadPosition);
    s.quad_velocity = x.segment<3>(kQuadVelocity);
    s.payload_position = x.segment<3>(kPayloadPosition);
    s.payload_velocity = x.segment<3>(kPayloadVelocity);
    s.quad_attitude = Eigen::Quaterniond(x(kAttitude), x(kAttitude + 1), x(kAttitude + 2), x(kAttitude + 3));
    s.body_rates = u.tail<3>();
    s.rotor_speeds = Eigen::Vector4d::Constant(speed);
    s.cable_taut = true;
    autotrans::sim::Physics physics(v, autotrans::sim::Aerodynamics{});
    physics.set_state(s);
    physics.set_external_forces(forces.on_quad, forces.on_payload);
    const double sim_tension = physics.step(1e-6, s.rotor_speeds, Eigen::Vector3d::Zero()).tension;
    const Accelerations acc = model.accelerations(x, u, forces);
    // Tolerance: both are closed forms of the same equations; only rounding differs.
    EXPECT_NEAR(acc.tension, sim_tension, 1e-9) << "seed " << seed;
    EXPECT_LT((acc.quad - physics.quad_acceleration()).norm(), 1e-9) << "seed " << seed;
    EXPECT_LT((acc.payload - physics.payload_acceleration()).norm(), 1e-9) << "seed " << seed;
    EXPECT_GT(acc.tension, 0.5);  // a taut-cable case, not a trivial one
  }
}
