format: autotrans-scenario/1
name: geb079-north_room
bounds:
  min: [-8.0, -7.52, -0.32]
  max: [30.96, 7.44, 2.80]
start:
  payload: [-3.0, -0.1, 0.9]
goal:
  payload: [-5.5, 4.5, 0.9]
obstacles:
  - octomap: {file: ../../../../shared/data/geb079.bt}
