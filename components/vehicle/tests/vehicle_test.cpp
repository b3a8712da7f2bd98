#include "autotrans/vehicle/vehicle.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <unistd.h>

using namespace autotrans::vehicle;
using autotrans::runtime::ConfigError;
using autotrans::runtime::Params;

namespace {

const std::string kConfig = std::string(AUTOTRANS_SOURCE_DIR) + "/config/vehicle.yaml";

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

std::string temporary_file(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / (name + "." + std::to_string(::getpid()) + ".yaml");
  std::ofstream(path) << text;
  return path.string();
}

}  // namespace

// The spec's default vehicle (scenario-v1.md, "Default vehicle"), value for value.
TEST(Vehicle, DefaultsAreTheSpecsDefaultVehicle) {
  const Vehicle v = default_vehicle();
  EXPECT_EQ(v.quad_mass, 1.150);
  EXPECT_EQ(v.payload_mass, 0.283);
  EXPECT_EQ(v.cable_length, 0.668);
  EXPECT_EQ(v.gravity, 9.81);
  EXPECT_EQ(v.quad_radius, 0.18);
  EXPECT_EQ(v.payload_radius, 0.12);
  EXPECT_EQ(v.thrust_min, 0.5);
  EXPECT_EQ(v.thrust_max, 40.0);
  EXPECT_EQ(v.tilt_max_deg, 60.0);
  EXPECT_EQ(v.v_max, 3.0);
  EXPECT_EQ(v.a_max, 4.0);
  EXPECT_EQ(v.taut_margin, 0.5);
  EXPECT_NEAR(v.tilt_max(), M_PI / 3, 1e-15);
  // 8.98132e-9 N/rpm^2 in N/(rad/s)^2: times (60 / 2 pi)^2.
  EXPECT_NEAR(v.rotor.thrust_coefficient, 8.98132e-9 * std::pow(60.0 / (2 * M_PI), 2), 1e-18);
  EXPECT_NEAR(v.rotor.max_speed, 45000 * 2 * M_PI / 60, 1e-9);
}

// The repository's vehicle file is the default vehicle: every planning quantity equal.
TEST(Vehicle, RepositoryFileIsTheDefaultVehicle) {
  const Vehicle file = load_vehicle_file(kConfig);
  EXPECT_TRUE(planning_mismatches(planning_record(file), default_vehicle()).empty());
  EXPECT_EQ(file.inertia, default_vehicle().inertia);
  EXPECT_EQ(file.rotor.thrust_coefficient, default_vehicle().rotor.thrust_coefficient);
}

TEST(Vehicle, NonPhysicalValuesNameTheKey) {
  EXPECT_EQ(error_key("quad_mass=-1"), "quad_mass");
  EXPECT_EQ(error_key("cable_length=0"), "cable_length");
  EXPECT_EQ(error_key("rotor.min_rpm=50000"), "rotor.min_rpm");
  EXPECT_EQ(error_key("inertia.zz=1"), "inertia");
  EXPECT_EQ(error_key("rotor.max_rpm=5000"), "rotor.max_rpm");  // cannot lift
  EXPECT_EQ(error_key("thrust_min=50"), "thrust_min");
  EXPECT_EQ(error_key("thrust_max=10"), "thrust_max");  // 14.06 N weight
  EXPECT_EQ(error_key("v_max=0"), "v_max");
  EXPECT_EQ(error_key("taut_margin=10"), "taut_margin");
  EXPECT_EQ(error_key("payload_radius=-0.1"), "payload_radius");
}

TEST(Vehicle, FileErrorsNameFileAndLine) {
  const std::string path = temporary_file("vehicle_bad", "quad_mass: 1.2\ncable_length: -1.0\n");
  try {
    load_vehicle_file(path);
    FAIL() << "a negative cable length was accepted";
  } catch (const ConfigError& error) {
    EXPECT_EQ(error.key(), "cable_length");
    EXPECT_NE(std::string(error.what()).find(path + ":2"), std::string::npos) << error.what();
  }
  const std::string typo = temporary_file("vehicle_typo", "cable_lenght: 1.0\n");
  try {
    load_vehicle_file(typo);
    FAIL() << "an unknown key was accepted";
  } catch (const ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find(typo + ":1"), std::string::npos) << error.what();
  }
  std::remove(path.c_str());
  std::remove(typo.c_str());
}

TEST(Vehicle, OverridesApplyAfterTheFile) {
  const Vehicle v = load_vehicle_file(kConfig, {"cable_length=1.0", "payload_radius=0.15"});
  EXPECT_EQ(v.cable_length, 1.0);
  EXPECT_EQ(v.payload_radius, 0.15);
  EXPECT_EQ(v.quad_mass, 1.150);
}

TEST(Vehicle, PlanningMismatchesNameEveryChangedQuantity) {
  const Vehicle nominal = default_vehicle();
  Vehicle longer = nominal;
  longer.cable_length = 1.0;
  longer.quad_radius = 0.2;
  const auto lines = planning_mismatches(planning_record(longer), nominal);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0], "cable_length: planned for 1 m, this vehicle has 0.668 m");
  EXPECT_EQ(lines[1], "quad_radius: planned for 0.2 m, this vehicle has 0.18 m");
  // Quantities that do not shape a plan (inertia, rotors) do not make a mismatch.
  Vehicle stiffer = nominal;
  stiffer.inertia *= 2;
  stiffer.rotor.time_constant = 0.05;
  EXPECT_TRUE(planning_mismatches(planning_record(stiffer), nominal).empty());
  // A partial record compares what it has; an unknown key is named.
  std::map<std::string, double> partial{{"cable_length", 0.668}, {"wing_span", 2.0}};
  const auto partial_lines = planning_mismatches(partial, nominal);
  ASSERT_EQ(partial_lines.size(), 1u);
  EXPECT_NE(partial_lines[0].find("wing_span"), std::string::npos);
}
