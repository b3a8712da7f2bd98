// cost_bench: microseconds per evaluation of the optimiser's cost and gradient
// (TrajectoryCost, what every L-BFGS iteration pays) at the seeds the planner builds for
// generated benchmark scenes, with the configured penalties and the scene's ESDF.
//
//   cost_bench [--family gap|squares|clutter] [--scenes N] [--repeats R] [--seed S]
//
// Prints per scene: pieces, samples, us per evaluation (median of 5 rounds of R calls).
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
  std::fprintf(stderr, "usage: cost_bench [--family gap|squares|clutter] [--scenes N] [--repeats R] [--seed S]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string family = "gap";
  int scenes = 5, repeats = 200;
  unsigned long seed = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (i + 1 >= argc) return usage();
    const char* value = argv[++i];
    if (arg == "--family") family = value;
    else if (arg == "--scenes") scenes = std::atoi(value);
    else if (arg == "--repeats") repeats = std::atoi(value);
    else if (arg == "--seed") seed = std::strtoul(value, nullptr, 10);
    else return usage();
  }
  if (scenes < 1 || repeats < 1) return usage();
  const PlannerParams params = PlannerParams::from_file(AUTOTRANS_SOURCE_DIR "/config/planner.yaml", {});
  std::vector<double> all;
  std::printf("%-14s %6s %8s %10s\n", "scene", "pieces", "samples", "us/eval");
  for (int index = 0; index < scenes; ++index) {
    const autotrans::planner::bench::FamilySeed at(params, family, seed, index);
    if (!at.found.search.ok()) {
      std::printf("%-14s no seed: %s\n", at.problem.name.c_str(), at.found.search.message.c_str());
      continue;
    }
    const ClearanceFieldRef<Esdf> field(*at.esdf);
    TrajectoryCost cost(at.settings.optimizer.cost, field);
    const int pieces = at.pieces();
    cost.set_boundary(at.head, at.tail, pieces);
    Eigen::VectorXd x, gradient;
    cost.pack(at.seed.intermediate_points, at.seed.durations, x);
    double checksum = 0.0;
    std::vector<double> rounds;
    for (int round = 0; round < 5; ++round) {
      const auto start = std::chrono::steady_clock::now();
      for (int r = 0; r < repeats; ++r) checksum += cost(x, gradient);
      rounds.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count() /
                       repeats);
    }
    std::sort(rounds.begin(), rounds.end());
    all.push_back(rounds[2]);
    std::printf("%-14s %6d %8d %10.2f   (checksum %.6g)\n", at.problem.name.c_str(), pieces,
                pieces * (at.settings.optimizer.cost.samples_per_piece + 1), rounds[2], checksum);
  }
  if (all.empty()) return 3;
  std::sort(all.begin(), all.end());
  std::printf("median us/eval over %zu scenes: %.2f\n", all.size(), all[all.size() / 2]);
  return 0;
}
