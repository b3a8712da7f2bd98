#pragma once
// A necessary condition for the hanging system (payload sphere, quadrotor sphere, taut
// cable) to pass a window in a wall: when it fails, no trajectory passes the independent
// check (trajectory_check.hpp), whatever a planner tries. It is cheap (microseconds for
// tens of boxes) and is meant to reject such scenes before any search.
//
// Frames and units: world frame ENU (z up), metres, seconds, radians unless a name says
// _deg. A wall's normal n is horizontal; its along-wall axis is t = (-n_y, n_x, 0); its
// cross-section coordinates are (t, z), with t = t . p and z the world z.
//
// 1. The largest cable lean. Differential flatness of the taut cable: the cable points
//    from payload to quadrotor along w = a_L + g e_z (its unit vector). The check allows
//    |a_L| <= A and w_z >= tau (A = a_max (1 + tolerance), tau = taut_margin
//    (1 - tolerance): at least the check's own slack, so the bound stays necessary). So w
//    ranges over the ball of radius A about (0, 0, g) cut by the plane w_z = tau, and the
//    lean is the angle of w from +z. Every ray from the origin keeps its angle, so the
//    largest angle is on the set's boundary. On the sphere at height h,
//    tan^2(lean) = (A^2 - (h - g)^2) / h^2, whose derivative in h has the sign of
//    -(g h + A^2 - g^2): the angle grows as h falls down to h* = (g^2 - A^2) / g (the
//    cone from the origin tangent to the ball touches it there) and shrinks below h*.
//    - A < g and h* >= tau: the tangent circle is in the set: lean = asin(A / g).
//    - otherwise (A >= g, or h* < tau): the cut circle binds, h = tau, on the rim of the
//      disk |w_h| <= sqrt(A^2 - (g - tau)^2) (real here, because h* < tau implies
//      A > g - tau): lean = atan2(sqrt(A^2 - (g - tau)^2), tau).
//    The set is empty only when tau > g + A (an error), and the lean reaches 90 degrees
//    only for tau <= 0 (refused: the cable would not hang at all).
//
// 2. Walls and windows. A wall is a group of boxes (axis-aligned: yaw 0; turned: their
//    yaw; each box's two horizontal axes are both candidate normals) sharing one normal
//    (angle mod pi, to 1e-9 rad) and one slab a <= n.p <= b (to 1e-6 m), with the start
//    and the goal payload on opposite sides of the slab, each at least its check
//    tolerance beyond it (start_margin, goal_margin below: the check accepts a trajectory
//    that starts up to 1 mm off and ends up to 5 cm off, with a slight lean). Inside the
//    slab the group is a prism: its cross-section is the union of the boxes' rectangles
//    [t0, t1] x [z0, z1]. The cross-section region is the bounds' z range times the t
//    range the slab strip takes inside the bounds rectangle over the whole thickness (a
//    union: larger than each slice, so weaker); the bounds count as solid, so a window
//    touching the cross-section's edge ends there. The uncovered part of it is found
//    exactly by coordinate compression; edge-connected uncovered cells form a window,
//    reported by its bounding rectangle (larger than the opening, so weaker). Other
//    solids (cylinders, spheres, octomaps, other boxes) are ignored: fewer solids, weaker.
//
// 3. The condition (d = b - a, theta the lean bound, r_L, r_Q the radii, l the cable).
//    Let s_L(t), s_Q(t) be n . (payload, quadrotor), M = max and m = min of the two.
//    Say the start is before the slab (else flip n). At the start the system is at rest
//    (cable vertical to the check's 1e-3 tolerance) with M < a; at the end both ends are
//    past b (the margins of section 2 make sure of both).
//    (i) One window for everything. Let t1 be the last time with M <= a and t2 the first
//    time after it with m >= b. On (t1, t2) the cable always has a part strictly inside
//    the slab; that part is a segment whose projection stays in the closure of one window
//    (it cannot jump, and two windows' closures meet at most in corners, see (iv)); call
//    it W. Each end goes from <= a to >= b within [t1, t2], so each sphere's centre is
//    strictly inside the slab at some time there; the sphere then needs a disk of its
//    radius in the cross-section, centred on the cable, hence in W: W is at least
//    2 max(r_L, r_Q) wide and high.
//    (ii) The far face. Let t* be the first time after t1 with M = b. The leading end
//    (the one at s = b) has its sphere centred on the face, so its disk lies in W: that
//    centre is at least its radius R from W's top and bottom. The cable's other end is at
//    m = b - l sin(lean) |cos(azimuth)|, azimuth measured from n, and the part of the
//    cable inside the slab spans min(l sin(lean) |cos(azimuth)|, d) along n and therefore
//    a vertical extent of min(l cos(lean), d cos(lean) / (sin(lean) |cos(azimuth)|))
//    >= min(l cos(theta), d cot(theta)) (lean <= theta); it runs from the leading centre
//    down (quadrotor leading) or up (payload leading), inside W. (If the cable is parallel
//    to the face at t*, it was wholly and strictly inside the slab just before t*, which
//    gives the larger bound of the second case below.) Hence:
//    - l sin(theta) > d: height >= d cot(theta) + min(r_L, r_Q). Only the leading
//      sphere is known to be on the face, and either may lead (the lean may flip).
//    - l sin(theta) <= d: then m >= a at t*: the whole cable and both centres are in the
//      closed slab, both disks in W, the quadrotor l cos(lean) above the payload:
//      height >= l cos(theta) + r_L + r_Q.
//    and in both cases height >= 2 max(r_L, r_Q), width >= 2 max(r_L, r_Q) (from (i)).
//    (iii) A wall is passable only if one window meets that height and width; the same
//    argument at the near face gives nothing more. This is the bound as first proposed;
//    checking it left the formula as it was and changed two things around it: the start
//    and goal margins of section 2 (a goal within 5 cm of the far face is not beyond the
//    wall for the check), and (i), needed for one window to carry both requirements: the
//    first time M reaches b may come before an earlier pass is undone (the system may go
//    through one window, come back and pass another).
//    (iv) What it assumes of the check. The check measures clearance per solid at
//    samples: (a) where two boxes abut (or a box and the bounds), each one's distance is
//    0 on the common face, so a zero-radius cable lying exactly in a vertical seam plane
//    (t = const, cable azimuth exactly along n), or crossing exactly the line where two
//    windows touch at a corner, would pass; and (b) it samples every sample_step (1 to
//    2 ms), so a body may cut a corner by about speed x step/2 (a few mm) between
//    samples. The condition treats a wall's boxes as one solid and time as continuous;
//    both exceptions need a trajectory placed exactly (measure zero) or mm-level gains,
//    and no tolerance is added for them.
#include <Eigen/Core>

#include <string>
#include <vector>

#include "autotrans/planner/trajectory_check.hpp"
#include "autotrans/scenario/scenario.hpp"
#include "autotrans/vehicle/vehicle.hpp"

namespace autotrans::planner {

// The largest angle from +z (rad, in [0, pi/2)) of w = a + g e_z over |a| <= a_max,
// w_z >= taut_margin (section 1; pass the check's slackened limits). Throws
// std::invalid_argument for a_max < 0, taut_margin <= 0, gravity <= 0, non-finite input
// or an empty set (taut_margin > gravity + a_max).
double largest_cable_lean(double a_max, double taut_margin, double gravity);

// One opening of a wall: the bounding rectangle of edge-connected uncovered cells of the
// cross-section (section 2).
struct WallWindow {
  double width = 0.0;   // along t, m
  double height = 0.0;  // along z, m
  double t_min = 0.0, t_max = 0.0, z_min = 0.0, z_max = 0.0;  // cross-section coordinates, m
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // world, on the slab's mid-plane, m
};

struct Wall {
  double normal_deg = 0.0;  // direction of n from +x about +z, degrees in [0, 180)
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();  // n, unit, horizontal
  double slab_min = 0.0, slab_max = 0.0;  // a, b: the slab is a <= n.p <= b, m
  double thickness = 0.0;                 // b - a, m
  // Where the straight start-goal payload segment meets the slab's mid-plane (world, m),
  // and its fraction of that segment (walls are sorted by it).
  Eigen::Vector3d crossing = Eigen::Vector3d::Zero();
  double crossing_fraction = 0.0;
  std::vector<int> obstacles;  // indices into Scenario::obstacles, the wall's boxes
  std::vector<WallWindow> windows;
  // Filled by check_passages (find_walls leaves them): the need of section 3, whether a
  // window meets it, and the window nearest to meeting it (largest min(height /
  // need_height, width / need_width); -1 without windows).
  double need_height = 0.0, need_width = 0.0;  // m
  bool passable = true;
  int best_window = -1;
};

// The walls between start and goal (section 2), sorted along the start-goal segment.
// A wall needs n.start < a - start_margin and n.goal > b + goal_margin (or the mirror).
std::vector<Wall> find_walls(const scenario::Scenario& scenario, double start_margin = 0.0,
                             double goal_margin = 0.0);

// The window a wall of `thickness` (m) needs for the hanging system at lean bound `lean`
// (rad): section 3.
struct PassageNeed {
  double height = 0.0;  // m
  double width = 0.0;   // m
};
PassageNeed passage_need(double thickness, double lean, double cable_length, double payload_radius,
                         double quadrotor_radius);

struct PassageVerdict {
  bool impassable = false;  // some wall has no window meeting its need: no valid trajectory
  // One line when impassable: the first blocking wall (named by its crossing), its best
  // window and the need, e.g. "the wall at x = 10.00 m, y = 0.00 m (0.40 m thick): its best
  // window is 0.72 m high and 0.90 m wide; at the largest lean the limits allow (24.6 deg
  // from vertical: a_max 4.08 m/s^2, taut margin 0.49 m/s^2) the hanging system needs
  // 0.91 m high and 0.36 m wide", or "the wall at x = ... (0.40 m thick) closes the
  // volume: no opening". Empty otherwise.
  std::string reason;
  std::vector<Wall> walls;        // every wall found, with need and passable filled
  double largest_lean_rad = 0.0;  // section 1 at the check's slackened limits
  double a_max = 0.0;             // m/s^2, a_max (1 + tolerance) used for it
  double taut_margin = 0.0;       // m/s^2, taut_margin (1 - tolerance) used for it
  double need_height = 0.0, need_width = 0.0;  // m, of the blocking wall (0 if none)
  int blocking_wall = -1;                      // index into walls, -1 if none
};

// The condition for `scenario` against `limits` (a_max, taut_margin, tolerance, gravity,
// cable length, radii and the start/goal tolerances are read from it).
PassageVerdict check_passages(const scenario::Scenario& scenario, const CheckLimits& limits);
// The same with CheckLimits::for_vehicle(vehicle, scenario).
PassageVerdict check_passages(const scenario::Scenario& scenario, const vehicle::Vehicle& vehicle);

}  // namespace autotrans::planner
