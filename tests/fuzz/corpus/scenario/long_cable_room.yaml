format: autotrans-scenario/1
name: long-cable-room
bounds:
  min: [-5.0, -5.0, 0.0]
  max: [5.0, 5.0, 4.0]
start:
  payload: [0.0, 0.0, 1.0]
goal:
  payload: [2.0, 0.0, 1.0]
limits:
  v_max: 1.0
  a_max: 1.0
obstacles:
  - box: {min: [0.8, -5.0, 2.5], max: [1.2, 5.0, 4.0]}   # a beam 1.5 m above the payload: the 1.0 m cable's quadrotor passes 0.32 m under it
