format: autotrans-scenario/1
name: octomap-and-vehicle
seed: 7
vehicle: vehicle.yaml
bounds:
  min: [-2.0, -2.0, 0.0]
  max: [2.0, 2.0, 2.5]
start:
  payload: [-1.5, 0.0, 0.9]
  yaw: 0.25
goal:
  payload: [1.5, 0.0, 0.9]
limits: {v_max: 2.0, a_max: 3.0}
obstacles:
  - octomap: {file: missing.bt, offset: [0.0, 0.0, 0.1]}
  - box: {center: [0, 0.5, 1], size: [0.2, 0.2, 2], yaw: 30}
