# Through the warehouse's doorway and back, the planner reading the scenario's solids.
# build/bin/autotrans mission config/missions/warehouse_known.yaml
format: autotrans-mission/1
name: warehouse-known
scenario: ../scenarios/warehouse.yaml
map: known
clock: lockstep
time_limit_s: 60
seed: 3
goals:
  - payload: [12.0, 2.0, 1.2]
    hold_s: 1.0
  - payload: [2.0, -1.0, 1.0]
