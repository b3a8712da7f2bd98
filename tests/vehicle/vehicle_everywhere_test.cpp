// One vehicle description for every part: a temporary vehicle file with a longer cable,
// a larger quadrotor sphere and a heavier payload, read once through the vehicle
// library, reaches the planner (search, optimiser, its hanging-system checks and the
// trajectory's record), the independent check, the NMPC's model, the force estimator
// and the simulator (its physics and its crash detector), each with the new numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "autotrans/control_config/vehicle_models.hpp"
#include "autotrans/planner/planner.hpp"
#include "autotrans/planner/trajectory_check.hpp"
#include "autotrans/runtime/params.hpp"
#include "autotrans/sim/crash.hpp"
#include "autotrans/sim/simulator.hpp"
#include "autotrans/vehicle/vehicle.hpp"

namespace autotrans {
namespace {

namespace fs = std::filesystem;
const std::string kConfig = std::string(AUTOTRANS_SOURCE_DIR) + "/config";

constexpr double kCable = 1.0, kQuadRadius = 0.22, kPayloadMass = 0.35;

// config/vehicle.yaml with three values changed, written to a temporary file.
std::string long_cable_file() {
  const fs::path dir = fs::path(::testing::TempDir()) / "vehicle_everywhere";
  fs::create_directories(dir);
  std::ifstream in(kConfig + "/vehicle.yaml");
  std::ofstream out(dir / "vehicle.yaml");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("cable_length:", 0) == 0) line = "cable_length: " + std::to_string(kCable);
    if (line.rfind("quad_radius:", 0) == 0) line = "quad_radius: " + std::to_string(kQuadRadius);
    if (line.rfind("payload_mass:", 0) == 0) line = "payload_mass: " + std::to_string(kPayloadMass);
    out << line << "\n";
  }
  return (dir / "vehicle.yaml").string();
}

// An open room with its ceiling `ceiling` m above the payload at start and goal. At 1.45 m
// the default vehicle hangs (0.668 + 0.18 = 0.848 m) under it with 0.60 m to spare, the
// long-cable one (1.0 + 0.22 = 1.22 m) with 0.23 m; at 1.2 m only the default fits.
scenario::Scenario room(double ceiling) {
  scenario::Scenario s;
  s.name = "room";
  s.bounds = {Eigen::Vector3d(-3, -3, 0), Eigen::Vector3d(5, 3, 0.5 + ceiling)};
  s.start.payload = Eigen::Vector3d(0, 0, 0.5);
  s.goal.payload = Eigen::Vector3d(2, 0, 0.5);
  return s;
}

planner::PlannerParams planner_params() { return planner::PlannerParams::from_file(kConfig + "/planner.yaml", {}); }

TEST(VehicleEverywhere, EveryPartSeesTheTemporaryVehicle) {
  const vehicle::Vehicle v = vehicle::load_vehicle_file(long_cable_file());
  ASSERT_EQ(v.cable_length, kCable);
  ASSERT_EQ(v.quad_radius, kQuadRadius);
  ASSERT_EQ(v.payload_mass, kPayloadMass);
  const scenario::Scenario problem = room(1.45);

  // The planner's search and optimiser.
  const planner::PlannerSettings settings = planner::planner_settings(planner_params(), v, problem);
  EXPECT_EQ(settings.search.cable_length, kCable);
  EXPECT_EQ(settings.search.quadrotor_radius, kQuadRadius);
  EXPECT_EQ(settings.optimizer.cost.system.cable_length, kCable);
  EXPECT_EQ(settings.optimizer.cost.system.payload_mass, kPayloadMass);
  EXPECT_EQ(settings.optimizer.cost.quadrotor_radius, kQuadRadius);

  // The independent check.
  const planner::CheckLimits limits = planner::CheckLimits::for_vehicle(v, problem);
  EXPECT_EQ(limits.cable_length, kCable);
  EXPECT_EQ(limits.quadrotor_radius, kQuadRadius);
  EXPECT_EQ(limits.payload_mass, kPayloadMass);

  // The controllers' models.
  EXPECT_EQ(control_config::model_of(v).cable_length, kCable);
  EXPECT_EQ(control_config::model_of(v).payload_mass, kPayloadMass);
  EXPECT_EQ(control_config::estimator_of(v).window.payload_mass, kPayloadMass);

  // The simulator: its true vehicle hangs the payload 1.0 m below the quadrotor, and its
  // crash detector uses the larger sphere.
  runtime::Params sim_values(sim::sim_schema());
  sim_values.load_file(kConfig + "/sim.yaml");
  sim::Simulator simulator(v, sim::sim_from(sim_values));
  EXPECT_EQ(simulator.true_vehicle().cable_length, kCable);
  simulator.reset(problem.start.payload, 0.0);
  const sim::PhysicsState& state = simulator.physics().state();
  // (From the cable mount: config/sim.yaml offsets it from the centre of mass.)
  EXPECT_NEAR((simulator.physics().mount_position() - state.payload_position).norm(), kCable, 1e-12);
  // A ceiling 0.2 m above the quadrotor's centre: clear for r_Q = 0.18, a contact for 0.22.
  scenario::Scenario low = problem;
  low.bounds.max.z() = state.quad_position.z() + 0.2;
  EXPECT_TRUE(sim::CrashDetector(low, simulator.true_vehicle()).check(simulator.physics()).has_value());
  EXPECT_FALSE(sim::CrashDetector(low, vehicle::default_vehicle()).check(simulator.physics()).has_value());
}

// The planner plans for the vehicle it is given: its trajectory records that vehicle, the
// cable hangs 1.0 m along it, and a ceiling the default vehicle fits under refuses it.
TEST(VehicleEverywhere, ThePlannerPlansForTheGivenVehicle) {
  const vehicle::Vehicle v = vehicle::load_vehicle_file(long_cable_file());
  const scenario::World world(room(1.45));
  const planner::PlanOutcome outcome = planner::Planner(world, v, planner_params()).plan();
  ASSERT_EQ(outcome.exit_code, 0) << outcome.file.reason;
  EXPECT_TRUE(outcome.check.valid);
  EXPECT_EQ(outcome.file.vehicle.at("cable_length"), kCable);
  EXPECT_EQ(outcome.file.vehicle.at("quad_radius"), kQuadRadius);
  EXPECT_TRUE(vehicle::planning_mismatches(outcome.file.vehicle, v).empty());
  EXPECT_FALSE(vehicle::planning_mismatches(outcome.file.vehicle, vehicle::default_vehicle()).empty());
  // The check with the long cable sees the quadrotor 1.22 m above the payload at rest:
  // under a 1.45 m ceiling that leaves it at most 0.23 m (the default vehicle: 0.60 m).
  EXPECT_LT(outcome.check.min_clearance_quadrotor, 1.45 - kCable - kQuadRadius + 1e-6);
  const planner::CheckReport as_default = planner::check_trajectory(
      world, outcome.file.trajectory, planner::CheckLimits::for_vehicle(vehicle::default_vehicle(), world.scenario()));
  EXPECT_GT(as_default.min_clearance_quadrotor, outcome.check.min_clearance_quadrotor + 0.3);

  const scenario::World low(room(1.2));
  EXPECT_EQ(planner::Planner(low, vehicle::default_vehicle(), planner_params()).plan().exit_code, 0);
  const planner::PlanOutcome refused = planner::Planner(low, v, planner_params()).plan();
  EXPECT_NE(refused.exit_code, 0);
  EXPECT_NE(refused.file.reason.find("start in collision"), std::string::npos) << refused.file.reason;
}

}  // namespace
}  // namespace autotrans
