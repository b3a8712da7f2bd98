// Benchmark (not a test): how much faster than real time the simulator runs on
// one core. Measures Physics::step alone (RK4 + cable + rotors) and the whole
// Simulator::step (physics, wind, sensor models), hovering with a swing, over
// `--seconds` of simulated time, repeated `--repeats` times; prints the median.
//   sim_bench [--seconds 60] [--repeats 5]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>
#include <time.h>

#include "autotrans/sim/simulator.hpp"

using namespace autotrans::sim;
namespace vehicle = autotrans::vehicle;

namespace {

// CPU time of this thread, s: "on one core" even when the machine is shared.
double thread_seconds() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 60;
  int repeats = 5;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--seconds") seconds = std::stod(argv[i + 1]);
    if (flag == "--repeats") repeats = std::stoi(argv[i + 1]);
  }
  autotrans::runtime::Params sim_params(sim_schema());
  sim_params.load_file(std::string(AUTOTRANS_SOURCE_DIR) + "/config/sim.yaml");
  sim_params.set_from_string("wind.mean_x=4.5", "bench");
  sim_params.set_from_string("wind.gust_sigma=1.0", "bench");
  const vehicle::Vehicle nominal = vehicle::load_vehicle_file(std::string(AUTOTRANS_SOURCE_DIR) + "/config/vehicle.yaml");
  const SimParams params = sim_from(sim_params);
  const auto steps = static_cast<long>(seconds / params.step);

  std::vector<double> physics_factor, simulator_factor, physics_wall, simulator_wall;
  double checksum = 0;
  for (int r = 0; r < repeats; ++r) {
    {
      Physics physics(nominal, params.aero);
      physics.reset_hanging({0, 0, 1}, 0, Eigen::Vector4d::Zero());
      const Eigen::Vector4d hover = physics.hover_rotor_speeds();
      const auto start = std::chrono::steady_clock::now();
      const double cpu_start = thread_seconds();
      for (long k = 0; k < steps; ++k) {
        const double swing = 10 * std::sin(0.01 * static_cast<double>(k));
        physics.step(params.step, hover + Eigen::Vector4d(swing, -swing, 0, 0), Eigen::Vector3d(4.5, 0, 0));
      }
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      physics_factor.push_back(seconds / (thread_seconds() - cpu_start));
      physics_wall.push_back(seconds / wall);
      checksum += physics.state().payload_position.sum();
    }
    {
      Simulator simulator(nominal, params);
      simulator.reset({0, 0, 1}, 0);
      const Eigen::Vector4d hover = simulator.rotor_command();
      const auto start = std::chrono::steady_clock::now();
      const double cpu_start = thread_seconds();
      for (long k = 0; k < steps; ++k) {
        const double swing = 10 * std::sin(0.01 * static_cast<double>(k));
        simulator.set_rotor_command(hover + Eigen::Vector4d(swing, -swing, 0, 0));
        simulator.step();
      }
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      simulator_factor.push_back(seconds / (thread_seconds() - cpu_start));
      simulator_wall.push_back(seconds / wall);
      checksum += simulator.physics().state().payload_position.sum();
    }
  }
  const double physics_median = median(physics_factor), simulator_median = median(simulator_factor);
  std::printf("simulated %.0f s at %.0f Hz, %d repeats (checksum %.6g)\n", seconds, 1.0 / params.step, repeats, checksum);
  std::printf("(thread CPU time; wall-clock factor in brackets)\n");
  std::printf("physics alone      : %8.0fx real time (median), %.2f us per step  [wall %.0fx]\n", physics_median,
              1e6 * params.step / physics_median, median(physics_wall));
  std::printf("simulator + sensors: %8.0fx real time (median), %.2f us per step  [wall %.0fx]\n", simulator_median,
              1e6 * params.step / simulator_median, median(simulator_wall));
  std::printf("target 200x: physics alone at %.1fx the target\n", physics_median / 200.0);
  return 0;
}
