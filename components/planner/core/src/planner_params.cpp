// PlannerParams: the schema of config/planner.yaml, the conversion of its values, and
// validation. The schema's defaults are the struct's defaults (PlannerParams() reads them),
// and the planner test asserts that config/planner.yaml repeats them exactly.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "autotrans/planner/planner.hpp"
#include "autotrans/runtime/params.hpp"

namespace autotrans::planner {
namespace {

constexpr double kBig = 1e12;

// One "<prefix>.weight" / "<prefix>.smoothing" pair of a penalty term.
void penalty_schema(runtime::ParamSchema& s, const std::string& prefix, double weight,
                    double smoothing, const std::string& what, const std::string& unit) {
  s.number(prefix + ".weight", weight, 0.0, kBig, "weight of the " + what + " penalty, 1")
      .number(prefix + ".smoothing", smoothing, 1e-9, kBig,
              "smoothing width mu of the " + what + " penalty, " + unit);
}

PenaltyTerm penalty_from(const runtime::Params& p, const std::string& prefix) {
  return {p.number(prefix + ".weight"), p.number(prefix + ".smoothing")};
}

int integer(const runtime::Params& p, const std::string& key) {
  return static_cast<int>(p.integer(key));
}

// Fills `out` from `p`; cross-field rules are ConfigErrors naming the key's origin.
void fill(const runtime::Params& p, PlannerParams& out) {
  out.esdf.resolution = p.number("esdf.resolution");
  out.esdf.max_distance = p.number("esdf.max_distance");

  KinodynamicAstarParams& a = out.astar;
  a.position_resolution = p.number("search.position_resolution");
  a.velocity_resolution = p.number("search.velocity_resolution");
  a.primitive_duration = p.number("search.primitive_duration");
  a.input_samples_per_axis = integer(p, "search.input_samples_per_axis");
  a.lambda_T = p.number("search.lambda_T");
  a.heuristic_weight = p.number("search.heuristic_weight");
  a.guide_weight = p.number("search.guide_weight");
  a.max_expansions = integer(p, "search.max_expansions");
  a.shot_interval = integer(p, "search.shot_interval");
  a.shot_retries = integer(p, "search.shot_retries");
  a.shot_slowdown = p.number("search.shot_slowdown");
  a.safety_margin = p.number("search.safety_margin");
  a.check_spacing = p.number("search.check_spacing");
  a.cable_bubble_radius = p.number("cost.cable_bubble_radius");
  out.fallback_input_samples_per_axis = integer(p, "search.fallback_input_samples_per_axis");
  out.fallback_after_expansions = integer(p, "search.fallback_after_expansions");
  out.fallback_lean_azimuths = integer(p, "search.fallback_lean_azimuths");
  out.search_time_budget_ms = p.number("search.time_budget_ms");
  a.lean_input_azimuths = integer(p, "search.lean_azimuths");
  a.lean_input_steps = integer(p, "search.lean_steps");
  a.lean_input_max_deg = p.number("search.lean_max_deg");
  out.guide.resolution = p.number("search.guide_resolution");
  out.guide.margin = p.number("search.guide_margin");
  out.guided_expansions = integer(p, "search.guided_expansions");
  out.guided_first_expansions = integer(p, "search.guided_first_expansions");
  out.guided_coarse_expansions = integer(p, "search.guided_coarse_expansions");
  if (!(a.check_spacing < 2.0 * a.safety_margin)) {
    throw runtime::ConfigError(p.origin("search.check_spacing"), 0, "search.check_spacing",
                               "must be below 2 * search.safety_margin");
  }

  out.target_piece_duration = p.number("pieces.target_duration");
  out.target_piece_duration_after_fallback = p.number("pieces.target_duration_after_fallback");
  out.free_piece_duration = p.number("pieces.free_space_duration");
  out.near_clearance = p.number("pieces.near_clearance");
  out.near_clearance_after_fallback = p.number("pieces.near_clearance_after_fallback");
  if (out.free_piece_duration < std::max(out.target_piece_duration, out.target_piece_duration_after_fallback)) {
    throw runtime::ConfigError(p.origin("pieces.free_space_duration"), 0, "pieces.free_space_duration",
                               "must be >= pieces.target_duration and pieces.target_duration_after_fallback");
  }
  out.min_pieces = integer(p, "pieces.min");
  out.max_pieces = integer(p, "pieces.max");
  out.shortest_piece_duration = p.number("pieces.shortest_duration");
  if (out.shortest_piece_duration > std::min(out.target_piece_duration, out.target_piece_duration_after_fallback)) {
    throw runtime::ConfigError(p.origin("pieces.shortest_duration"), 0, "pieces.shortest_duration",
                               "must be <= pieces.target_duration and pieces.target_duration_after_fallback");
  }
  if (out.min_pieces > out.max_pieces) {
    throw runtime::ConfigError(p.origin("pieces.max"), 0, "pieces.max", "must be >= pieces.min");
  }

  TrajectoryCostParams& c = out.optimizer.cost;
  c.samples_per_piece = integer(p, "cost.samples_per_piece");
  c.threads = integer(p, "cost.threads");
  c.energy_weight = p.number("cost.energy_weight");
  c.time_weight = p.number("cost.time_weight");
  c.safety_margin = p.number("cost.safety_margin");
  c.cable_bubble_radius = p.number("cost.cable_bubble_radius");
  c.collision = penalty_from(p, "cost.collision");
  c.feasibility.thrust = penalty_from(p, "cost.thrust");
  c.feasibility.tilt = penalty_from(p, "cost.tilt");
  c.feasibility.speed = penalty_from(p, "cost.speed");
  c.feasibility.acceleration = penalty_from(p, "cost.acceleration");
  c.feasibility.cable_taut = penalty_from(p, "cost.cable_taut");
  out.limit_fraction = p.number("limit_fraction");

  optim::LbfgsParams& l = out.optimizer.lbfgs;
  l.memory = integer(p, "lbfgs.memory");
  l.gradient_tolerance = p.number("lbfgs.gradient_tolerance");
  l.relative_cost_tolerance = p.number("lbfgs.relative_cost_tolerance");
  l.past = integer(p, "lbfgs.past");
  l.max_iterations = integer(p, "lbfgs.max_iterations");
  l.max_line_search = integer(p, "lbfgs.max_line_search");

  out.retry.count = integer(p, "retries.count");
  out.retry.weight_factor = p.number("retries.weight_factor");
  out.retry.stiffen_all = p.text("retries.stiffen") == "all";
  out.retry.sample_doublings = integer(p, "retries.sample_doublings");
  out.check_sample_step = p.number("check.sample_step");

  out.ipopt.max_iterations = integer(p, "ipopt.max_iterations");
  out.ipopt.tolerance = p.number("ipopt.tolerance");
  out.ipopt.max_cpu_seconds = p.number("ipopt.max_cpu_seconds");
  out.ipopt.print_level = integer(p, "ipopt.print_level");
  out.ipopt.acceptable_tolerance = p.number("ipopt.acceptable_tolerance");
  out.ipopt.acceptable_iterations = integer(p, "ipopt.acceptable_iterations");
  out.ipopt.acceptable_objective_change = p.number("ipopt.acceptable_objective_change");
  out.ipopt_samples_per_piece = integer(p, "ipopt.samples_per_piece");
  out.ipopt_start = p.text("ipopt.start") == "lbfgs" ? PlannerParams::IpoptStart::kLbfgs : PlannerParams::IpoptStart::kSeed;
}

void require(bool ok, const std::string& field, const std::string& rule) {
  if (!ok) throw std::invalid_argument("PlannerParams." + field + " must be " + rule);
}

}  // namespace

runtime::ParamSchema PlannerParams::schema() {
  runtime::ParamSchema s;
  s.number("esdf.resolution", 0.1, 0.01, 1.0, "voxel edge of the ESDF, m")
      .number("esdf.max_distance", 3.0, 0.1, 100.0, "ESDF values are clamped to this, m")
      .number("search.position_resolution", 0.1, 1e-3, 10.0, "A* position hash cell, m")
      .number("search.velocity_resolution", 0.5, 1e-3, 10.0, "A* velocity hash cell, m/s")
      .number("search.primitive_duration", 0.25, 0.01, 5.0, "A* motion primitive duration, s")
      .integer("search.input_samples_per_axis", 3, 2, 15, "A* acceleration samples per axis")
      .number("search.lambda_T", 10.0, 0.0, kBig, "A* time weight, m^2/s^4")
      .number("search.heuristic_weight", 8.0, 1.0, 100.0, "A* heuristic inflation, 1")
      .integer("search.fallback_after_expansions", 600, 1, 100000000,
               "first-search budget when a fallback follows")
      .number("search.guide_resolution", 0.3, 0.0, 10.0,
              "cell of the fallback search's geodesic guide, m (0: no guide)")
      .number("search.guide_weight", 8.0, 0.0, 1000.0, "factor of the guide's detour term in the heuristic, 1")
      .integer("search.guided_expansions", 30000, 0, 100000000,
               "budget of the guided fallback search; an unguided one gets the rest")
      .integer("search.guided_first_expansions", 2000, 0, 100000000,
               "a first, short guided search with the fine inputs (0: no stages)")
      .integer("search.guided_coarse_expansions", 5000, 0, 100000000,
               "then a guided search with the coarse inputs (0: no stages)")
      .number("search.guide_margin", 3.0, 0.0, 1000.0, "the guide covers the start-goal box grown by this, m")
      .integer("search.fallback_input_samples_per_axis", 5, 0, 15,
               "input samples per axis of a second search after no path (0: none)")
      .number("search.time_budget_ms", 0.0, 0.0, 1e7,
              "wall-clock budget of the seed search, ms (0: expansion budgets only)")
      .integer("search.fallback_lean_azimuths", 8, 0, 64,
               "swing inputs of the fallback search: horizontal directions (0: none)")
      .integer("search.lean_azimuths", 0, 0, 64,
               "swing inputs of the first (coarse) search: horizontal directions (0: none)")
      .integer("search.lean_steps", 2, 1, 16, "swing inputs: cable leans evenly spaced up to lean_max_deg")
      .number("search.lean_max_deg", 60.0, 1.0, 89.0, "swing inputs: the largest cable lean from vertical, degrees")
      .integer("search.max_expansions", 50000, 1, 100000000, "A* node budget")
      .integer("search.shot_interval", 3, 1, 1000, "expansions between analytic shots")
      .integer("search.shot_retries", 3, 0, 100, "slower shots tried after a limit violation")
      .number("search.shot_slowdown", 1.5, 1.000001, 100.0, "duration factor per slower shot")
      .number("search.safety_margin", 0.05, 0.0, 10.0, "A* clearance beyond each bubble, m")
      .number("search.check_spacing", 0.05, 1e-4, 10.0,
              "A* collision sample spacing (body motion), m; < 2 search.safety_margin")
      .number("pieces.target_duration", 1.0, 0.01, 100.0, "MINCO piece duration aimed at, s")
      .number("pieces.target_duration_after_fallback", 0.7, 0.01, 100.0,
              "the same when the seed came from the fallback search, s")
      .number("pieces.free_space_duration", 2.0, 0.01, 100.0,
              "MINCO piece duration aimed at away from solids, s")
      .number("pieces.near_clearance", 0.5, 0.0, 100.0,
              "whole-body clearance below which pieces.target_duration applies, m")
      .number("pieces.near_clearance_after_fallback", 2.0, 0.0, 100.0,
              "the same for pieces.target_duration_after_fallback, m")
      .integer("pieces.min", 2, 1, 10000, "fewest MINCO pieces")
      .integer("pieces.max", 40, 1, 10000, "most MINCO pieces")
      .number("pieces.shortest_duration", 0.25, 0.0, 100.0, "no seed piece is shorter, s")
      .integer("cost.samples_per_piece", 12, 1, 1000, "quadrature intervals K per piece")
      .integer("cost.threads", 1, 1, 64, "threads evaluating the pieces' quadratures (same results for any count)")
      .number("cost.energy_weight", 1.0, 0.0, kBig, "weight of the snap energy, 1")
      .number("cost.time_weight", 100.0, 0.0, kBig, "rho_T, cost per second of duration")
      .number("cost.safety_margin", 0.1, 0.0, 10.0, "optimiser clearance beyond each bubble, m")
      .number("cost.cable_bubble_radius", 0.05, 1e-3, 10.0,
              "largest cable sphere radius (search and optimiser), m");
  penalty_schema(s, "cost.collision", 1.0e6, 0.05, "collision", "m");
  penalty_schema(s, "cost.thrust", 1.0e4, 0.1, "thrust", "N");
  penalty_schema(s, "cost.tilt", 1.0e4, 0.01, "tilt", "1 (cosine)");
  penalty_schema(s, "cost.speed", 1.0e4, 0.05, "speed", "m/s");
  penalty_schema(s, "cost.acceleration", 1.0e4, 0.05, "acceleration", "m/s^2");
  penalty_schema(s, "cost.cable_taut", 1.0e4, 0.05, "cable-taut", "m/s^2");
  s.number("limit_fraction", 0.95, 1e-3, 1.0, "fraction of the vehicle limits planned for")
      .integer("lbfgs.memory", 16, 1, 1000, "correction pairs kept")
      .number("lbfgs.gradient_tolerance", 1e-5, 0.0, kBig, "stop when |g|_inf <= this max(1,|x|_inf)")
      .number("lbfgs.relative_cost_tolerance", 1e-4, 0.0, 1.0, "stop on relative decrease below this")
      .integer("lbfgs.past", 3, 1, 1000, "iterations of the relative decrease test")
      .integer("lbfgs.max_iterations", 300, 0, 1000000, "iteration cap (0: none)")
      .integer("lbfgs.max_line_search", 64, 1, 1000, "cost evaluations per line search")
      .integer("retries.count", 4, 0, 20, "optimiser restarts after a failed check")
      .number("retries.weight_factor", 10.0, 1.000001, 1e6, "penalty weight factor per retry")
      .text("retries.stiffen", "violated", {"violated", "all"},
            "penalty terms a retry stiffens: those the check found broken, or all")
      .integer("retries.sample_doublings", 1, 0, 20, "the first retries that double cost.samples_per_piece")
      .number("check.sample_step", 0.002, 1e-5, 0.002, "independent check sampling, s")
      .integer("ipopt.max_iterations", 500, 1, 100000, "Ipopt backend: iteration cap")
      .number("ipopt.tolerance", 1e-6, 1e-12, 1.0, "Ipopt backend: convergence tolerance (tol)")
      .number("ipopt.max_cpu_seconds", 120.0, 0.1, 1e6, "Ipopt backend: CPU time cap, s")
      .integer("ipopt.print_level", 0, 0, 12, "Ipopt backend: Ipopt's print_level (0 silent)")
      .number("ipopt.acceptable_tolerance", 1e-2, 1e-12, 1e6, "Ipopt backend: acceptable_tol")
      .integer("ipopt.acceptable_iterations", 10, 0, 100000, "Ipopt backend: acceptable_iter")
      .number("ipopt.acceptable_objective_change", 1e-6, 1e-16, 1e20,
              "Ipopt backend: acceptable_obj_change_tol (relative)")
      .integer("ipopt.samples_per_piece", 0, 0, 1000,
               "Ipopt backend: constraint samples per piece (0: cost.samples_per_piece)")
      .text("ipopt.start", "seed", {"seed", "lbfgs"},
            "Ipopt backend: start from the front end's seed or from the L-BFGS answer");
  return s;
}

PlannerParams::PlannerParams() { fill(runtime::Params(schema()), *this); }

PlannerParams PlannerParams::from_params(const runtime::Params& values) {
  PlannerParams out;
  fill(values, out);
  return out;
}

PlannerParams PlannerParams::from_file(const std::string& yaml_path,
                                       const std::vector<std::string>& overrides) {
  runtime::Params values(schema());
  values.load_file(yaml_path);
  for (const std::string& assignment : overrides) values.set_from_string(assignment, "override");
  return from_params(values);
}

void PlannerParams::validate() const {
  astar.validate();
  optimizer.validate();
  esdf.validate();
  require(std::isfinite(target_piece_duration) && target_piece_duration > 0.0,
          "target_piece_duration", "finite and > 0");
  require(std::isfinite(free_piece_duration) &&
              free_piece_duration >= std::max(target_piece_duration, target_piece_duration_after_fallback),
          "free_piece_duration", ">= target_piece_duration and target_piece_duration_after_fallback");
  require(std::isfinite(near_clearance) && near_clearance >= 0.0, "near_clearance", "finite and >= 0");
  require(std::isfinite(near_clearance_after_fallback) && near_clearance_after_fallback >= 0.0,
          "near_clearance_after_fallback", "finite and >= 0");
  require(fallback_after_expansions >= 1, "fallback_after_expansions", ">= 1");
  require(guided_expansions >= 0, "guided_expansions", ">= 0");
  require(guided_first_expansions >= 0, "guided_first_expansions", ">= 0");
  require(guided_coarse_expansions >= 0, "guided_coarse_expansions", ">= 0");
  require(guide.resolution == 0.0 || (std::isfinite(guide.resolution) && guide.resolution > 0.0), "guide.resolution",
          "0 or finite and > 0");
  require(std::isfinite(guide.margin) && guide.margin >= 0.0, "guide.margin", "finite and >= 0");
  require(fallback_input_samples_per_axis == 0 || fallback_input_samples_per_axis >= 2,
          "fallback_input_samples_per_axis", "0 or >= 2");
  require(min_pieces >= 1 && max_pieces >= min_pieces, "min_pieces", ">= 1 and <= max_pieces");
  require(std::isfinite(shortest_piece_duration) && shortest_piece_duration >= 0.0 &&
              shortest_piece_duration <= std::min(target_piece_duration, target_piece_duration_after_fallback),
          "shortest_piece_duration", "in [0, min(target_piece_duration, target_piece_duration_after_fallback)]");
  require(limit_fraction > 0.0 && limit_fraction <= 1.0, "limit_fraction", "in (0, 1]");
  require(retry.count >= 0, "retry.count", ">= 0");
  require(retry.weight_factor > 1.0, "retry.weight_factor", "> 1");
  require(retry.sample_doublings >= 0, "retry.sample_doublings", ">= 0");
  require(check_sample_step > 0.0 && check_sample_step <= 0.002, "check_sample_step",
          "in (0, 0.002] s");
}

}  // namespace autotrans::planner
