# The AutoTrans planner (schema: components/planner/core/src/planner_params.cpp,
# PlannerParams::schema). Every key is listed with its default; an unknown key is an
# error naming file and line. `--set key=value` (PlannerParams::from_file overrides)
# changes any key. The vehicle is the spec's default vehicle with the scenario's limits.
esdf:
  resolution: 0.1             # voxel edge, m
  max_distance: 3.0           # ESDF values are clamped to +-this, m
search:                       # kinodynamic A* front end (seed of the optimiser)
  position_resolution: 0.1    # position hash cell, m
  velocity_resolution: 0.5    # velocity hash cell, m/s
  primitive_duration: 0.25    # constant-acceleration primitive, s
  input_samples_per_axis: 3   # acceleration samples per axis on [-a_max, a_max]
  fallback_input_samples_per_axis: 5  # a second search with this many after "no path" (0: none)
  fallback_after_expansions: 600  # budget of the first search when a fallback follows
  lean_azimuths: 0            # swing inputs of the first (coarse) search: horizontal directions (0: none)
  fallback_lean_azimuths: 8   # swing inputs of the fallback search: 8 directions x lean_steps leans x 2 magnitudes
  lean_steps: 2               # swing inputs' cable leans, evenly spaced up to lean_max_deg (30, 60 deg)
  lean_max_deg: 60.0          # largest swing lean from vertical, deg (docs/benchmarks.md: 60 against 70 and 80)
  time_budget_ms: 0.0         # wall-clock budget of the whole seed search, ms (0: none); the participant sets its own
                              # (planner_participant.yaml search_time_budget_ms) in real time
  guide_resolution: 0.3       # m, cell of the fallback search's geodesic guide round solids (0: none)
  guide_margin: 3.0           # m, the guide covers the start-goal box grown by this
  guide_weight: 8.0           # factor of the detour time lambda_T (G - |goal - p|) / v_max in the heuristic
  guided_expansions: 30000    # budget of the guided fallback search; an unguided one gets the rest of max_expansions
  guided_first_expansions: 2000   # the guided fallback in stages: fine inputs this long (a slot's swing) ...
  guided_coarse_expansions: 5000  # ... then the coarse inputs, guided (a far door), then fine for guided_expansions (0: one stage)
  lambda_T: 10.0              # time weight of the search cost, m^2/s^4
  heuristic_weight: 8.0       # >= 1; 1 keeps the heuristic admissible, larger expands fewer nodes (docs/experiments.md: 3 -> 8)
  max_expansions: 50000       # nodes popped before "no path found"
  shot_interval: 3            # expansions between analytic shots to the goal
  shot_retries: 3             # slower shots tried when one breaks only dynamic limits
  shot_slowdown: 1.5          # duration factor of each slower shot
  safety_margin: 0.05         # clearance demanded beyond each bubble, m (0.1 leaves low slots no seed)
  check_spacing: 0.05         # largest body motion between collision samples, m (< 2 safety_margin)
pieces:                       # MINCO pieces of the seed: short near solids, long in free space (count clamped)
  target_duration: 1.0        # s, longest piece where the hanging system is within near_clearance of a solid
  target_duration_after_fallback: 0.7  # s, the same when the seed needed the fallback search (quick changes of lean)
  free_space_duration: 2.0    # s, longest piece elsewhere
  near_clearance: 0.5         # m, whole-body surface clearance below which target_duration applies
  near_clearance_after_fallback: 2.0  # m, the same for target_duration_after_fallback (a swing is set up early)
  min: 2
  max: 40
  shortest_duration: 0.25     # s, no seed piece is shorter: the shot of a millimetre move lasts ~40 ms, and
                              # a piece that short needs thrust ~ snap ~ d/T^4 the optimiser cannot undo
                              # (about sqrt(l/g) = 0.26 s, the cable's pendulum time)
cost:                         # the optimiser's cost (paper eq. (23))
  samples_per_piece: 12       # K trapezoid intervals per piece (doubled on the first retries)
  threads: 1                  # threads evaluating the pieces' quadratures; the same bits for any count
  energy_weight: 1.0          # snap energy weight, 1 (energy in m^2/s^7)
  time_weight: 100.0          # rho_T, cost per second of duration
  safety_margin: 0.1          # clearance demanded beyond each bubble, m
  cable_bubble_radius: 0.05   # largest cable sphere radius (search and optimiser), m
  collision: {weight: 1.0e6, smoothing: 0.05}     # smoothing width in m
  thrust: {weight: 1.0e4, smoothing: 0.1}         # N
  tilt: {weight: 1.0e4, smoothing: 0.01}          # cosine of the tilt
  speed: {weight: 1.0e4, smoothing: 0.05}         # m/s
  acceleration: {weight: 1.0e4, smoothing: 0.05}  # m/s^2
  cable_taut: {weight: 1.0e4, smoothing: 0.05}    # m/s^2
limit_fraction: 0.95          # plan for this fraction of v_max, a_max, thrust_max, tilt_max (and thrust_min, taut margin / it)
lbfgs:
  memory: 16                  # correction pairs
  gradient_tolerance: 1.0e-5  # converged when |g|_inf <= this * max(1, |x|_inf)
  relative_cost_tolerance: 1.0e-4  # stalled when the cost drops less than this over `past` iterations
  past: 3
  max_iterations: 300         # per optimisation (0: unbounded)
  max_line_search: 64         # cost evaluations per line search
retries:                      # after the independent check rejects the optimised trajectory
  count: 4                    # restarts: the first from the failed result, the others from the front end's seed
  weight_factor: 10.0         # penalty weights times this per restart ...
  stiffen: violated           # ... of the terms the check found broken (violated), or of every term (all)
  sample_doublings: 1         # the first restarts that also double cost.samples_per_piece
check:
  sample_step: 0.002          # s, sampling of the independent check (the spec asks <= 2 ms)
ipopt:                        # the offline-checking backend (--backend ipopt): same problem, explicit constraints
  max_iterations: 500         # Ipopt iteration cap
  tolerance: 1.0e-6           # Ipopt's tol
  max_cpu_seconds: 120.0      # Ipopt's max_cpu_time, s
  print_level: 0              # Ipopt's print_level (0: silent; 5: its usual log)
  acceptable_tolerance: 1.0e-2        # stop "acceptable" after acceptable_iterations iterates below this error ...
  acceptable_iterations: 10
  acceptable_objective_change: 1.0e-6 # ... whose relative objective change is below this
  samples_per_piece: 0        # constraint samples per piece (0: cost.samples_per_piece, the same problem)
  start: seed                 # seed: the front end's seed (as L-BFGS); lbfgs: the L-BFGS answer (checks its optimality)
