format: autotrans-scenario/1
name: geb079-long_corridor
bounds:
  min: [-8.0, -7.52, -0.32]
  max: [30.96, 7.44, 2.80]
start:
  payload: [-5.25, -0.05, 0.9]
goal:
  payload: [9.75, -0.05, 0.9]
obstacles:
  - octomap: {file: ../../../../shared/data/geb079.bt}
