# The autotrans-planner participant (schema: components/planner/participant/src/
# participant_params.cpp). The planning itself is set by config/planner.yaml; this file
# says when the participant replans and from where. Unknown keys are errors.
drift_threshold: 0.5        # replan when the payload is this far from the reference, m (the planner's own check)
state_max_age_s: 0.5        # a state older than this is not planned from (a first plan waits, a replan starts
                            # from the reference), s
tracking_status_max_age_s: 0.5  # replan when the NMPC's tracking_status (at most this old, s) says its bound is passed
replan_period: 0.1          # period of the goal, map and drift checks, s
look_ahead: 0.3             # the new trajectory starts this long after a replan begins, s
search_time_budget_ms: 80.0 # wall-clock budget of a replan's seed search in real time ("no path" within it), ms;
                            # a lockstep flight has none (expansion budgets only: it repeats)
braking_deceleration: 2.0   # a failed replan while the flown trajectory runs into a solid: stop at this, m/s^2
retry_period: 1.0           # ... and plan again this often from where the vehicle is, s
collision_clearance: 0.0    # replan when the remaining trajectory's surface clearance in the map drops below, m
goal_clearance: 0.1         # reject a goal whose hanging system has less surface clearance, m
map_margin: 3.0             # without --scenario the ESDF covers the vehicle, the goal and the remaining trajectory
                            # grown by this (clipped to bounds; beyond it counts as occupied), m; all of bounds
                            # when a plan finds no path in it
map_clearance: 0.05         # without --scenario a plan keeps this whole-body clearance in the ESDF (it reads up to
                            # 0.037 m more than the distance to the occupied voxels' faces at h = 0.1 m), m
goal_memory_s: 60.0         # a restarted planner takes up the goal it had accepted if at most this old, s (0: forget);
                            # kept from acceptance until a clean stop, so a clean restart never flies to an old goal
goal_file: ""               # where (empty: /tmp/autotrans-goal-<domain>-<vehicle>)
bounds:                     # planning region when the map comes from the mapper (no --scenario), m
  min: {x: -10.0, y: -10.0, z: 0.0}
  max: {x: 10.0, y: 10.0, z: 5.0}
