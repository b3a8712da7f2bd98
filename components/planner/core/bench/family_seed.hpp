#pragma once
// What the planner's L-BFGS backend starts from at a generated benchmark scene: the scene,
// its ESDF, the planner settings, the front end's search and the MINCO seed built from it
// exactly as Planner::plan does (search_seed, minco_seed_for), both ends at rest. Shared
// by the diagnostic tools cost_bench and optimizer_trace (not part of the library).
#include <chrono>
#include <memory>
#include <string>

#include "autotrans/planner/planner.hpp"
#include "autotrans/planner/scenario_families.hpp"

namespace autotrans::planner::bench {

struct FamilySeed {
  scenario::Scenario problem;
  std::unique_ptr<scenario::World> world;
  std::unique_ptr<Esdf> esdf;
  PlannerSettings settings;
  SeedSearch found;
  double frontend_ms = 0.0;  // wall time of search_seed
  MincoSeed seed;  // valid when found.search.ok()
  BoundaryState head = BoundaryState::Zero(), tail = BoundaryState::Zero();

  FamilySeed(const PlannerParams& params, const std::string& family, unsigned long family_seed, int index)
      : problem(generate_scenario(family_from_name(family), family_seed, index)),
        world(std::make_unique<scenario::World>(problem)),
        esdf(std::make_unique<Esdf>(*world, problem.bounds.min, problem.bounds.max, params.esdf)),
        settings(planner_settings(params, vehicle::default_vehicle(), problem)) {
    const auto start = std::chrono::steady_clock::now();
    found = search_seed(params, settings.search, problem.start.payload, Eigen::Vector3d::Zero(), problem.goal.payload,
                        DistanceFieldRef<Esdf>(*esdf));
    frontend_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (found.search.ok()) seed = minco_seed_for(params, settings.search, found, DistanceFieldRef<Esdf>(*esdf));
    head.col(0) = problem.start.payload;
    tail.col(0) = problem.goal.payload;
  }
  int pieces() const { return static_cast<int>(seed.durations.size()); }
};

}  // namespace autotrans::planner::bench
