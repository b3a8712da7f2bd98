// cost_bench: microseconds per evaluation of the optimiser's cost and gradient
// (TrajectoryCost, what every L-BFGS iteration pays) at the seeds the planner builds for
// generated benchmark scenes, with the configured penalties and the scene's ESDF.
//
//   cost_bench [--family gap|squares|clutter] [--scenes N] [--repeats R] [--seed S] [--threads T]
//
// Prints per scene: pieces, samples, us per evaluation (median of 5 rounds of R calls).
// With --threads T > 1 it also times a cost with cost.threads = T on the same point, the
// rounds of both alternating, prints the ratio, and checks that both give the same bits.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "family_seed.hpp"

namespace {

using namespace autotrans::planner;

int usage() {
  std::fprintf(stderr, "usage: cost_bench [--family gap|squares|clutter] [--scenes N] [--repeats R] [--seed S] [--threads T]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string family = "gap";
  int scenes = 5, repeats = 200, threads = 1;
  unsigned long seed = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (i + 1 >= argc) return usage();
    const char* value = argv[++i];
    if (arg == "--family") family = value;
    else if (arg == "--scenes") scenes = std::atoi(value);
    else if (arg == "--repeats") repeats = std::atoi(value);
    else if (arg == "--seed") seed = std::strtoul(value, nullptr, 10);
    else if (arg == "--threads") threads = std::atoi(value);
    else return usage();
  }
  if (scenes < 1 || repeats < 1 || threads < 1 || threads > 64) return usage();
  const PlannerParams params = PlannerParams::from_file(AUTOTRANS_SOURCE_DIR "/config/planner.yaml", {});
  std::vector<double> all, all_parallel;
  bool differ = false;
  std::printf("%-14s %6s %8s %10s\n", "scene", "pieces", "samples", "us/eval");
  for (int index = 0; index < scenes; ++index) {
    const autotrans::planner::bench::FamilySeed at(params, family, seed, index);
    if (!at.found.search.ok()) {
      std::printf("%-14s no seed: %s\n", at.problem.name.c_str(), at.found.search.message.c_str());
      continue;
    }
    const ClearanceFieldRef<Esdf> field(*at.esdf);
    TrajectoryCostParams parallel_params = at.settings.optimizer.cost;
    parallel_params.threads = threads;
    TrajectoryCost cost(at.settings.optimizer.cost, field), parallel(parallel_params, field);
    const int pieces = at.pieces();
    cost.set_boundary(at.head, at.tail, pieces);
    parallel.set_boundary(at.head, at.tail, pieces);
    Eigen::VectorXd x, gradient, parallel_gradient;
    cost.pack(at.seed.intermediate_points, at.seed.durations, x);
    double checksum = 0.0;
    std::vector<double> rounds, parallel_rounds;
    auto time = [&](TrajectoryCost& evaluated, Eigen::VectorXd& g) {
      const auto start = std::chrono::steady_clock::now();
      for (int r = 0; r < repeats; ++r) checksum += evaluated(x, g);
      return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count() / repeats;
    };
    for (int round = 0; round < 5; ++round) {
      rounds.push_back(time(cost, gradient));
      if (threads > 1) parallel_rounds.push_back(time(parallel, parallel_gradient));
    }
    std::sort(rounds.begin(), rounds.end());
    all.push_back(rounds[2]);
    std::printf("%-14s %6d %8d %10.2f   (checksum %.6g)", at.problem.name.c_str(), pieces,
                pieces * (at.settings.optimizer.cost.samples_per_piece + 1), rounds[2], checksum);
    if (threads > 1) {
      std::sort(parallel_rounds.begin(), parallel_rounds.end());
      const bool same = cost(x, gradient) == parallel(x, parallel_gradient) && gradient == parallel_gradient;
      all_parallel.push_back(parallel_rounds[2]);
      std::printf("  %d threads %.2f us/eval (%.2fx), %s", threads, parallel_rounds[2],
                  rounds[2] / parallel_rounds[2], same ? "same bits" : "DIFFERENT RESULTS");
      if (!same) differ = true;
    }
    std::printf("\n");
  }
  if (all.empty()) return 3;
  std::sort(all.begin(), all.end());
  std::printf("median us/eval over %zu scenes: %.2f\n", all.size(), all[all.size() / 2]);
  if (!all_parallel.empty()) {
    std::sort(all_parallel.begin(), all_parallel.end());
    std::printf("median us/eval with %d threads: %.2f\n", threads, all_parallel[all_parallel.size() / 2]);
  }
  return differ ? 1 : 0;
}
