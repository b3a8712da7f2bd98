// Bad problems and options throw std::invalid_argument naming the field.
#include <gtest/gtest.h>

#include <functional>
#include <stdexcept>
#include <string>

#include "ipopt_scenes.hpp"

namespace autotrans::planner {
namespace {

// Runs solve_with_ipopt on a problem and options changed by `edit`; returns the message.
std::string rejection(const std::function<void(IpoptProblem&, IpoptOptions&)>& edit) {
  static const auto esdf = testing::room_esdf({});
  IpoptProblem problem = testing::straight_problem(3, 1.0, 2, *esdf);
  IpoptOptions options;
  edit(problem, options);
  try {
    solve_with_ipopt(problem, options);
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "no exception";
}

void expect_named(const std::string& message, const std::string& field) {
  EXPECT_NE(message.find(field), std::string::npos) << message;
}

TEST(IpoptValidation, BadProblemsNameTheField) {
  expect_named(rejection([](IpoptProblem& p, IpoptOptions&) {
                 p.initial_durations.resize(0);
                 p.initial_points.resize(3, 0);
               }),
               "IpoptProblem.initial_durations");
  expect_named(rejection([](IpoptProblem& p, IpoptOptions&) { p.initial_durations(1) = 0.0; }),
               "IpoptProblem.initial_durations");
  expect_named(rejection([](IpoptProblem& p, IpoptOptions&) { p.initial_points.resize(3, 3); }),
               "IpoptProblem.initial_points");
  expect_named(rejection([](IpoptProblem& p, IpoptOptions&) { p.esdf = nullptr; }),
               "IpoptProblem.esdf");
  expect_named(rejection([](IpoptProblem& p, IpoptOptions&) { p.samples_per_piece = 0; }),
               "IpoptProblem.samples_per_piece");
  expect_named(rejection([](IpoptProblem& p, IpoptOptions&) { p.bubbles[1].cable_fraction = 1.5; }),
               "IpoptProblem.bubbles[1].cable_fraction");
  expect_named(rejection([](IpoptProblem& p, IpoptOptions&) { p.bubbles[0].radius = -0.1; }),
               "IpoptProblem.bubbles[0].radius");
  expect_named(rejection([](IpoptProblem& p, IpoptOptions&) { p.min_duration = 0.0; }),
               "IpoptProblem.min_duration");
  expect_named(rejection([](IpoptProblem& p, IpoptOptions&) { p.time_weight = -1.0; }),
               "IpoptProblem.time_weight");
  expect_named(rejection([](IpoptProblem& p, IpoptOptions&) { p.safety_margin = NAN; }),
               "IpoptProblem.safety_margin");
  expect_named(rejection([](IpoptProblem& p, IpoptOptions&) { p.tail(0, 0) = INFINITY; }),
               "IpoptProblem.tail");
  expect_named(rejection([](IpoptProblem& p, IpoptOptions&) { p.limits.max_speed = 0.0; }),
               "FeasibilityLimits.max_speed");
  expect_named(rejection([](IpoptProblem& p, IpoptOptions&) { p.system.cable_length = 0.0; }),
               "cable_length");
}

TEST(IpoptValidation, BadOptionsNameTheField) {
  expect_named(rejection([](IpoptProblem&, IpoptOptions& o) { o.max_iterations = 0; }),
               "IpoptOptions.max_iterations");
  expect_named(rejection([](IpoptProblem&, IpoptOptions& o) { o.tolerance = 0.0; }),
               "IpoptOptions.tolerance");
  expect_named(rejection([](IpoptProblem&, IpoptOptions& o) { o.max_cpu_seconds = -1.0; }),
               "IpoptOptions.max_cpu_seconds");
  expect_named(rejection([](IpoptProblem&, IpoptOptions& o) { o.print_level = 13; }),
               "IpoptOptions.print_level");
}

}  // namespace
}  // namespace autotrans::planner
