format: autotrans-scenario/1
name: geb079-south_door
bounds:
  min: [-8.0, -7.52, -0.32]
  max: [30.96, 7.44, 2.80]
start:
  payload: [-2.0, 0.0, 0.9]
goal:
  payload: [-6.75, -2.8, 0.9]
obstacles:
  - octomap: {file: ../../../../shared/data/geb079.bt}
