// The planning benchmark's scenario families (AutoTrans Table I), generated from a
// seed so that every run plans the same problems:
//   squares  12 random axis-aligned cubes in a 3-D volume between start and goal;
//   gap      a thin wall across the whole volume with one slot lower than the
//            hanging system (payload bottom to quadrotor top, 0.968 m), so it passes
//            only with the cable swung through; a_max raised to 10 m/s^2 as the
//            scenario spec suggests;
//   clutter  a forest of vertical cylinders (trunks) with a few boxes;
//   floating obstacles anywhere in 3-D (not one of the paper's): a volume 3 to 8 m wide
//            and 2.2 to 4 m high (faces anywhere on the ESDF lattice), boxes at any height
//            (shelves and blocks the payload fits under but the hanging system may
//            not), floor-to-ceiling cylinders and spheres; start and goal at random
//            sides and heights at the two ends. A robustness family for the front end;
//            a dense draw can close every way (no generator check that a path exists).
//   gap_wide one wall, or two in a row, each with one window a swing must pass (issue 18):
//            walls 0.2-0.4 m thick, windows 0.7-1.2 m wide and 0.75-1.0 m high, bottoms
//            0.75-1.5 m (60 %), or the window near the floor (20 %) or the ceiling (20 %);
//            30 % of walls turned by up to 30 degrees, 25 % of scenes two walls; start and
//            goal off the windows' axis (y in [-2.5, 2.5], z in [0.8, 2.0]); a_max 10.
//   gap_heldout the same kinds of scene with wider ranges (walls 0.15-0.45 m, windows
//            0.65-1.3 x 0.78-1.05 m, bottoms 0.6-1.8 m, turns to 40 degrees) and its own
//            random stream: the held-out set, never used to tune the planner.
// Every generated scenario passes validate_scenario, and its start and goal keep the
// whole hanging system (both spheres and the cable) clear of every solid by at least
// `clearance`. World frame ENU, metres.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "autotrans/scenario/scenario.hpp"
#include "autotrans/vehicle/vehicle.hpp"

namespace autotrans::planner {

enum class ScenarioFamily { kSquares, kGap, kClutter, kFloating, kGapWide, kGapHeldOut };

const char* family_name(ScenarioFamily family);
// "squares", "gap", "clutter", "floating", "gap_wide" or "gap_heldout"; throws std::invalid_argument otherwise.
ScenarioFamily family_from_name(const std::string& name);

struct FamilyOptions {
  double length = 20.0;           // m, start-to-goal distance along x
  int square_count = 12;          // squares: number of cubes
  double clutter_density = 0.25;  // clutter: trunks per m^2 of floor between start and goal
  double floating_density = 0.15;  // floating: obstacles per m^3 of the volume between start and goal
  double clearance = 0.3;         // m, of the hanging system at start and goal
  // The vehicle whose hanging system (cable length, radii) start and goal keep clear.
  vehicle::Vehicle vehicle = vehicle::default_vehicle();
};

// Scenario number `index` of a family; the same (family, seed, index, options) give
// the same scenario. Its name is "<family>-<seed>-<index>".
scenario::Scenario generate_scenario(ScenarioFamily family, std::uint64_t seed, int index,
                                     const FamilyOptions& options = {});

}  // namespace autotrans::planner
