#include "autotrans/planner/ipopt_backend.hpp"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "ipopt_tnlp.hpp"

namespace autotrans::planner {

namespace {

void require(bool ok, const std::string& field, const std::string& rule) {
  if (!ok) throw std::invalid_argument(field + " must be " + rule);
}

const char* status_name(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception: return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    case Ipopt::Internal_Error: return "Internal_Error";
  }
  return "Unknown_Status";
}

void set_options(Ipopt::IpoptApplication& app, const IpoptOptions& options, int variables) {
  Ipopt::OptionsList& list = *app.Options();
  list.SetIntegerValue("print_level", options.print_level);
  if (options.print_level == 0) list.SetStringValue("sb", "yes");  // no banner
  list.SetIntegerValue("max_iter", options.max_iterations);
  list.SetNumericValue("tol", options.tolerance);
  list.SetNumericValue("max_cpu_time", options.max_cpu_seconds);
  list.SetNumericValue("acceptable_tol", options.acceptable_tolerance);
  list.SetIntegerValue("acceptable_iter", options.acceptable_iterations);
  list.SetNumericValue("acceptable_obj_change_tol", options.acceptable_objective_change);
  list.SetStringValue("hessian_approximation", "limited-memory");
  // scalar2 (initial Hessian y.y / s.y) and a history of up to n pairs: with the default
  // scalar1 and 6 pairs the strongly curved durations (J ~ T^-7) made Ipopt stall.
  list.SetStringValue("limited_memory_initialization", "scalar2");
  list.SetIntegerValue("limited_memory_max_history", std::clamp(variables, 6, 20));
  list.SetStringValue("linear_solver", "mumps");
}

}  // namespace

void IpoptProblem::validate() const {
  const Eigen::Index pieces = initial_durations.size();
  require(pieces >= 1, "IpoptProblem.initial_durations", "of size M >= 1");
  require(initial_durations.allFinite() && initial_durations.minCoeff() > 0.0,
          "IpoptProblem.initial_durations", "finite and > 0");
  require(initial_points.cols() == pieces - 1, "IpoptProblem.initial_points",
          "3 x (M - 1) = 3 x " + std::to_string(pieces - 1) + ", got 3 x " +
              std::to_string(initial_points.cols()));
  require(initial_points.allFinite(), "IpoptProblem.initial_points", "finite");
  require(head.allFinite(), "IpoptProblem.head", "finite");
  require(tail.allFinite(), "IpoptProblem.tail", "finite");
  system.validate();
  limits.validate();
  for (std::size_t b = 0; b < bubbles.size(); ++b) {
    const std::string name = "IpoptProblem.bubbles[" + std::to_string(b) + "]";
    require(bubbles[b].cable_fraction >= 0.0 && bubbles[b].cable_fraction <= 1.0,
            name + ".cable_fraction", "in [0, 1]");
    require(std::isfinite(bubbles[b].radius) && bubbles[b].radius >= 0.0, name + ".radius",
            "finite and >= 0");
  }
  require(std::isfinite(safety_margin) && safety_margin >= 0.0, "IpoptProblem.safety_margin",
          "finite and >= 0");
  require(std::isfinite(time_weight) && time_weight >= 0.0, "IpoptProblem.time_weight",
          "finite and >= 0");
  require(samples_per_piece >= 1, "IpoptProblem.samples_per_piece", ">= 1");
  require(esdf != nullptr, "IpoptProblem.esdf", "set (not null)");
  require(std::isfinite(min_duration) && min_duration > 0.0, "IpoptProblem.min_duration",
          "finite and > 0");
}

void IpoptOptions::validate() const {
  require(max_iterations > 0, "IpoptOptions.max_iterations", "> 0");
  require(std::isfinite(tolerance) && tolerance > 0.0, "IpoptOptions.tolerance", "finite and > 0");
  require(std::isfinite(max_cpu_seconds) && max_cpu_seconds > 0.0,
          "IpoptOptions.max_cpu_seconds", "finite and > 0");
  require(print_level >= 0 && print_level <= 12, "IpoptOptions.print_level", "in 0..12");
  require(std::isfinite(acceptable_tolerance) && acceptable_tolerance > 0.0, "IpoptOptions.acceptable_tolerance",
          "finite and > 0");
  require(acceptable_iterations >= 0, "IpoptOptions.acceptable_iterations", ">= 0");
  require(acceptable_objective_change > 0.0, "IpoptOptions.acceptable_objective_change", "> 0");
}

IpoptResult solve_with_ipopt(const IpoptProblem& problem, const IpoptOptions& options) {
  problem.validate();
  options.validate();

  Ipopt::SmartPtr<MincoTnlp> tnlp = new MincoTnlp(problem);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = new Ipopt::IpoptApplication();
  set_options(*app, options, tnlp->nlp().variables());

  IpoptResult result;
  const auto start = std::chrono::steady_clock::now();
  Ipopt::ApplicationReturnStatus status = app->Initialize("");  // no ipopt.opt file
  if (status == Ipopt::Solve_Succeeded) status = app->OptimizeTNLP(tnlp);
  result.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  result.status = status_name(status);
  result.success =
      status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
  if (Ipopt::SmartPtr<Ipopt::SolveStatistics> statistics = app->Statistics();
      Ipopt::IsValid(statistics)) {
    result.iterations = statistics->IterationCount();
  }

  MincoNlp& nlp = tnlp->nlp();
  const Eigen::VectorXd& x = tnlp->final_x();
  nlp.unpack(x.data(), result.points, result.durations);
  result.energy = nlp.energy(x.data());
  result.cost = result.energy + problem.time_weight * result.durations.sum();
  result.max_violation = nlp.max_violation(x.data());
  return result;
}

}  // namespace autotrans::planner
