// Scenario files (autotrans-scenario/1, components/scenario): what `autotrans plan`,
// `check`, `sim`, a mission and the planner participant read. An input is a file's
// bytes. Any input must either load or be refused with a ScenarioError; a loaded one
// must pass validate_scenario, save and load back to an equal Scenario, and make a World
// whose queries at its start and goal are defined.
#include <cmath>
#include <cstdlib>
#include <cstdio>

#include "autotrans/scenario/scenario.hpp"
#include "autotrans/scenario/world.hpp"
#include "fuzz_input.hpp"

using namespace autotrans;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = fuzz::as_file(data, size, "scenario.yaml");
  scenario::Scenario loaded;
  try {
    loaded = scenario::load_scenario(path);
  } catch (const scenario::ScenarioError&) {
    return 0;  // refused, with file, line and key
  }
  scenario::validate_scenario(loaded);  // must not throw for a loaded scenario
  const std::string copy = (fuzz::work_dir() / "saved.yaml").string();
  scenario::save_scenario(loaded, copy);
  scenario::Scenario again = scenario::load_scenario(copy);
  // Relative paths were resolved against the first file's directory: the same one.
  if (!(again == loaded)) {
    std::fprintf(stderr, "save_scenario then load_scenario gave another scenario\n");
    std::abort();
  }
  try {
    const scenario::World world(loaded);
    const double d_start = world.signed_distance(loaded.start.payload);
    const double d_goal = world.signed_distance(loaded.goal.payload);
    if (std::isnan(d_start) || std::isnan(d_goal)) {
      std::fprintf(stderr, "signed distance NaN at the start or the goal\n");
      std::abort();
    }
    (void)world.sphere_contact(loaded.goal.payload, 0.1);
    (void)world.segment_clearance(loaded.start.payload, loaded.goal.payload);
  } catch (const scenario::ScenarioError&) {
    // an octomap file it names that cannot be read
  }
  return 0;
}
