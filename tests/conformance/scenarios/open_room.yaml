format: autotrans-scenario/1
name: open-room
bounds:
  min: [-5.0, -5.0, 0.0]
  max: [5.0, 5.0, 4.0]
start:
  payload: [0.0, 0.0, 1.0]
goal:
  payload: [2.0, 0.0, 1.0]
