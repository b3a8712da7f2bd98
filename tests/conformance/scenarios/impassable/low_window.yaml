format: autotrans-scenario/1
name: low-window
# A 0.4 m wall with one window 0.72 m high and 0.9 m wide: lower than the hanging system
# can become at the default vehicle's a_max (4 m/s^2, lean up to 24.6 deg), so no
# trajectory exists and the planner says so before searching (exit 3).
bounds:
  min: [-3.0, -4.0, 0.0]
  max: [5.0, 4.0, 4.0]
start:
  payload: [-1.5, 0.0, 1.3]
goal:
  payload: [3.5, 0.0, 1.3]
obstacles:
  - box: {min: [0.8, -4.0, 0.0], max: [1.2, 4.0, 1.0]}
  - box: {min: [0.8, -4.0, 1.72], max: [1.2, 4.0, 4.0]}
  - box: {min: [0.8, -4.0, 1.0], max: [1.2, -0.45, 1.72]}
  - box: {min: [0.8, 0.45, 1.0], max: [1.2, 4.0, 1.72]}
