// optimizer_trace: how one L-BFGS optimisation of the planner goes, for diagnosing slow or
// rejected plans. For a generated benchmark scene it runs the planner's front end, builds
// the planner's MINCO seed, then minimises the planner's TrajectoryCost from it (one run,
// no retries) and prints the cost terms of the seed, of every `--every`-th accepted
// iteration, and of the result, then the independent check of the result.
//
//   optimizer_trace [--family gap|squares|clutter] [--scene N] [--seed S] [--every K]
//                   [--perturb A [--near D | --far D]] [--set key=value]...
//
// --perturb A: afterwards, restart L-BFGS (fresh memory) from the result with every
// decision variable moved by a uniform random amount in [-A, A] (points in m, virtual
// times unitless; fixed random seed) and print how many iterations it takes to settle
// again: how close a seed must be to the optimum for a short optimisation. With --near D
// only the interior points whose payload clearance (the planner's ESDF) is below D m move,
// with --far D only the others, and the virtual times stay: which part of a seed's error
// costs the iterations.
//
// Columns: iteration, accepted step, total cost J and its weighted terms (energy, time,
// collision, feasibility; trajectory_cost.hpp), |gradient|_inf, total duration (s).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "autotrans/planner/trajectory_check.hpp"
#include "family_seed.hpp"

namespace {

using namespace autotrans::planner;
using Clock = std::chrono::steady_clock;
namespace bench = autotrans::planner::bench;

int usage() {
  std::fprintf(stderr,
               "usage: optimizer_trace [--family gap|squares|clutter] [--scene N] [--seed S] [--every K] "
               "[--perturb A [--near D | --far D]] [--set key=value]...\n");
  return 2;
}

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

void print_terms(const char* label, double cost, const CostBreakdown& b, double gradient_norm, double duration) {
  std::printf("%-10s J %11.2f  energy %10.2f  time %8.2f  collision %10.2f  feasibility %9.2f  |g| %9.3g  T %6.2f\n",
              label, cost, b.energy, b.time, b.collision, b.feasibility, gradient_norm, duration);
}

}  // namespace

int main(int argc, char** argv) {
  std::string family = "gap";
  int scene = 0, every = 10;
  double perturb = 0.0;
  enum class Moved { kAll, kNear, kFar } moved_part = Moved::kAll;
  double part_clearance = 0.0;
  unsigned long seed = 1;
  std::vector<std::string> overrides;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (i + 1 >= argc) return usage();
    const char* value = argv[++i];
    if (arg == "--family") family = value;
    else if (arg == "--scene") scene = std::atoi(value);
    else if (arg == "--seed") seed = std::strtoul(value, nullptr, 10);
    else if (arg == "--every") every = std::atoi(value);
    else if (arg == "--perturb") perturb = std::atof(value);
    else if (arg == "--near" || arg == "--far") {
      moved_part = arg == "--near" ? Moved::kNear : Moved::kFar;
      part_clearance = std::atof(value);
    }
    else if (arg == "--set") overrides.emplace_back(value);
    else return usage();
  }
  if (scene < 0 || every < 1 || !(perturb >= 0.0) || !(part_clearance >= 0.0)) return usage();
  try {
    const PlannerParams params = PlannerParams::from_file(AUTOTRANS_SOURCE_DIR "/config/planner.yaml", overrides);
    const bench::FamilySeed at(params, family, seed, scene);
    std::printf("%s: front end %.2f ms, %d expansions, fallback %s: %s\n", at.problem.name.c_str(), at.frontend_ms,
                at.found.search.expansions, at.found.used_fallback ? "yes" : "no", at.found.search.message.c_str());
    if (!at.found.search.ok()) return 3;
    const ClearanceFieldRef<Esdf> field(*at.esdf);
    TrajectoryCost cost(at.settings.optimizer.cost, field);
    cost.set_boundary(at.head, at.tail, at.pieces());
    Eigen::VectorXd x, gradient;
    cost.pack(at.seed.intermediate_points, at.seed.durations, x);
    std::printf("%d pieces, %d samples per piece\n", at.pieces(), at.settings.optimizer.cost.samples_per_piece);
    const double seed_cost = cost(x, gradient);
    print_terms("seed", seed_cost, cost.breakdown(), gradient.lpNorm<Eigen::Infinity>(), cost.durations().sum());

    autotrans::optim::Lbfgs solver(cost.dimension(), at.settings.optimizer.lbfgs);
    const Clock::time_point optimise_start = Clock::now();
    const auto run = solver.minimize(
        [&](const Eigen::VectorXd& point, Eigen::VectorXd& g) { return cost(point, g); }, x,
        [&](const autotrans::optim::LbfgsStep& step) {
          if (step.iteration % every != 0) return;
          char label[32];
          std::snprintf(label, sizeof label, "it %d", step.iteration);
          // The cost's breakdown is that of its last evaluation, the accepted trial.
          print_terms(label, step.cost, cost.breakdown(), step.gradient.lpNorm<Eigen::Infinity>(),
                      cost.durations().sum());
        });
    const double optimise_ms = ms_since(optimise_start);
    const double final_cost = cost(x, gradient);
    print_terms("result", final_cost, cost.breakdown(), gradient.lpNorm<Eigen::Infinity>(), cost.durations().sum());
    std::printf("L-BFGS: %s after %d iterations, %d evaluations, %.2f ms (%.1f us per evaluation)\n",
                autotrans::optim::to_string(run.status), run.iterations, run.evaluations, optimise_ms,
                1e3 * optimise_ms / std::max(1, run.evaluations));

    if (perturb > 0.0) {
      std::mt19937_64 rng(7);
      std::uniform_real_distribution<double> shift(-perturb, perturb);
      Eigen::VectorXd moved = x;
      const int interior = 3 * (cost.pieces() - 1);
      int moved_points = 0;
      for (int k = 0; k < interior / 3; ++k) {
        Eigen::Vector3d unused;
        const bool near = at.esdf->distance(x.segment<3>(3 * k), unused) < part_clearance;
        const bool move = moved_part == Moved::kAll || (moved_part == Moved::kNear) == near;
        for (int a = 0; a < 3; ++a) {
          const double amount = shift(rng);  // drawn for every variable: the same stream in every mode
          if (move) moved(3 * k + a) += amount;
        }
        moved_points += move ? 1 : 0;
      }
      for (Eigen::Index i = interior; i < moved.size(); ++i) {
        const double amount = shift(rng);
        if (moved_part == Moved::kAll) moved(i) += amount;
      }
      const double moved_cost = cost(moved, gradient);
      autotrans::optim::Lbfgs restart(cost.dimension(), at.settings.optimizer.lbfgs);
      const auto again = restart.minimize(
          [&](const Eigen::VectorXd& point, Eigen::VectorXd& g) { return cost(point, g); }, moved);
      std::printf("perturbed by up to %g (%d of %d points%s): J %.2f -> %.2f (optimum %.2f) after %d iterations: %s\n",
                  perturb, moved_points, interior / 3, moved_part == Moved::kAll ? " and the times" : "", moved_cost, again.cost, final_cost, again.iterations, autotrans::optim::to_string(again.status));
      cost(x, gradient);  // the check below reads the optimum's trajectory
    }
    const CheckReport report =
        check_trajectory(*at.world, to_payload_trajectory(cost.minco()), CheckLimits::for_vehicle(autotrans::vehicle::default_vehicle(), at.problem));
    std::printf("check: %s; clearance payload %.3f cable %.3f quadrotor %.3f m, tilt max %.1f deg, speed max %.2f m/s\n",
                report.valid ? "valid" : report.failures.front().c_str(), report.min_clearance_payload,
                report.min_clearance_cable, report.min_clearance_quadrotor, report.max_tilt_deg, report.max_speed);
    return report.valid ? 0 : 1;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "optimizer_trace: %s\n", error.what());
    return 2;
  }
}
