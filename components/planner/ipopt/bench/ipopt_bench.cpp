// Times a typical offline solve: M = 5 pieces, 16 samples per piece, payload and
// quadrotor bubbles, one box 0.1 m beside the straight initial line (tests/ipopt_scenes.hpp).
// Usage: ipopt_bench [repeats (default 5)] [print_level (default 0)]. Not a test.
#include <algorithm>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "ipopt_scenes.hpp"

int main(int argc, char** argv) {
  using namespace autotrans::planner;
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
  IpoptOptions options;
  options.print_level = argc > 2 ? std::atoi(argv[2]) : 0;

  const auto esdf = testing::room_esdf({testing::kBesideLine});
  const IpoptProblem problem = testing::straight_problem(5, 0.8, 16, *esdf);
  std::vector<double> seconds, cpu_seconds;
  IpoptResult result;
  for (int r = 0; r < repeats; ++r) {
    const std::clock_t start = std::clock();
    result = solve_with_ipopt(problem, options);
    cpu_seconds.push_back(double(std::clock() - start) / CLOCKS_PER_SEC);
    seconds.push_back(result.seconds);
  }
  std::sort(seconds.begin(), seconds.end());
  std::sort(cpu_seconds.begin(), cpu_seconds.end());
  std::printf("M = 5, K = 16, %d constraints: status %s, %d iterations, cost %.6f, energy %.6f, "
              "total time %.4f s, max violation %.2e\n",
              5 * 16 * 8, result.status.c_str(), result.iterations, result.cost, result.energy,
              result.durations.sum(), result.max_violation);
  std::printf("solve wall time over %d runs: min %.3f s, median %.3f s, max %.3f s\n", repeats,
              seconds.front(), seconds[seconds.size() / 2], seconds.back());
  std::printf("solve process CPU time over %d runs: min %.3f s, median %.3f s, max %.3f s\n",
              repeats, cpu_seconds.front(), cpu_seconds[cpu_seconds.size() / 2],
              cpu_seconds.back());
  std::fflush(stdout);
  return 0;
}
