format: autotrans-scenario/1
name: low-ceiling
bounds:
  min: [-5.0, -5.0, 0.0]
  max: [5.0, 5.0, 4.0]
start:
  payload: [0.0, 0.0, 1.0]
goal:
  payload: [2.0, 0.0, 1.0]
obstacles:
  - box: {min: [-1.0, -1.0, 2.3], max: [1.0, 1.0, 2.5]}
