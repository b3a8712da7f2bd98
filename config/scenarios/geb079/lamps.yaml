format: autotrans-scenario/1
name: geb079-lamps
bounds:
  min: [-8.0, -7.52, -0.32]
  max: [30.96, 7.44, 2.80]
start:
  payload: [-5.25, 0.0, 1.1]
goal:
  payload: [8.75, 0.0, 1.1]
obstacles:
  - octomap: {file: ../../../../shared/data/geb079.bt}
