# The whole stack in simulation, lockstep: the simulator bridge is the clock master;
# planner, state estimator, force estimator, NMPC and INDI answer every step they are due (the planner every
# replan_period, the simulation waiting while it plans), so that a run repeats exactly
# given the step at which the operator's goal entered (docs/lockstep.md).
#   build/bin/autotrans launch config/launch/fly_warehouse.yaml     (from the repository root:
#   the scenario paths in args are relative to the working directory)
#   build/bin/autotrans topic pub uav0/goal '{payload_position: {x: 12.0, y: 2.0, z: 1.2}, yaw: 0}'
# The bridge ends the run after 60 s of simulated time (or at a crash, exit 3).
format: autotrans-launch/1
vehicle: uav0
participants:
  - name: planner
    exec: autotrans-planner
    args: [--scenario, config/scenarios/warehouse.yaml, --clock, sim, --lockstep]
  - name: state_estimator
    exec: autotrans-state-estimator
    args: [--clock, sim, --lockstep]
  - name: estimator
    exec: autotrans-estimator
    args: [--clock, sim, --lockstep]
  - name: nmpc
    exec: autotrans-nmpc
    args: [--clock, sim, --lockstep]
  - name: indi
    exec: autotrans-indi
    args: [--clock, sim, --lockstep, --set, mode=indi]
  - name: sim
    exec: autotrans-sim-bridge
    args: [--scenario, config/scenarios/warehouse.yaml, --duration, "60", --lockstep,
           --participants, "uav0/planner,uav0/state_estimator,uav0/estimator,uav0/nmpc,uav0/indi"]
