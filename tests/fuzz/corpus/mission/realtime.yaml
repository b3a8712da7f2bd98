format: autotrans-mission/1
name: realtime-every-field
scenario: ../scenarios/warehouse.yaml
vehicle: ../vehicle.yaml
map: known
clock: realtime
respawn: on-failure
security: true
time_limit_s: 30
seed: 4
disturbances:
  wind.mean_x: 1.0
arrival: {position_tolerance: 0.2, speed_tolerance: 0.3, hold_s: 0.25}
goals:
  - payload: [12.0, 2.0, 1.2]
    yaw: 1.5
    hold_s: 0.5
