// Times one IndiController::update (filters, propeller model, exact allocation)
// on the nominal vehicle with noisy inputs. Not a test: prints the numbers.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <vector>

#include "autotrans/indi/indi_controller.hpp"

int main() {
  using namespace autotrans::indi;
  IndiParams params;
  params.loop.inertia = Eigen::Vector3d(2.64e-3, 2.64e-3, 4.96e-3).asDiagonal();
  const double rpm = 2 * M_PI / 60;
  // config/vehicle.yaml
  params.loop.propeller = {8.98132e-9 / (rpm * rpm), 1.3e-10 / (rpm * rpm), 0.26, M_PI / 4, 2e-5, 0.0333,
                           1200 * rpm, 45000 * rpm};
  IndiController controller(params);
  std::mt19937_64 random(1);
  std::normal_distribution<double> noise(0.0, 1.0);
  const int warmup = 10000, runs = 200000;
  std::vector<double> nanoseconds;
  nanoseconds.reserve(runs);
  RateCommand command;
  command.collective_thrust = 14.06;
  double checksum = 0;
  for (int k = 0; k < warmup + runs; ++k) {
    command.body_rates = Eigen::Vector3d(0.3 * std::sin(k * 1e-3), 0.2, (k / 500) % 2 ? 3.0 : -3.0);
    const Eigen::Vector3d gyro = command.body_rates + 0.01 * Eigen::Vector3d(noise(random), noise(random), noise(random));
    const Eigen::Vector4d speeds = Eigen::Vector4d::Constant(2070) + 3 * Eigen::Vector4d(noise(random), noise(random), noise(random), noise(random));
    const auto start = std::chrono::steady_clock::now();
    const RotorCommand out = controller.update(command, gyro, speeds);
    const auto stop = std::chrono::steady_clock::now();
    checksum += out.allocation.rotor_speeds.sum();
    if (k >= warmup) nanoseconds.push_back(std::chrono::duration<double, std::nano>(stop - start).count());
  }
  std::sort(nanoseconds.begin(), nanoseconds.end());
  std::printf("IndiController::update over %d calls: median %.0f ns, p99 %.0f ns, max %.0f ns (checksum %.3g)\n", runs,
              nanoseconds[runs / 2], nanoseconds[runs * 99 / 100], nanoseconds.back(), checksum);
  return 0;
}
