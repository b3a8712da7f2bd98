# The demo's course (scripts/autotrans demo): a hall 18 m long with a wall whose window
# is a little taller than the hanging system (1.3 m high, 1.0 m wide, its sill 0.6 m above
# the floor: the whole body must thread it), then a field of pillars and
# turned crates. Format: ../shared/specs/scenario-v1.md.
format: autotrans-scenario/1
name: demo-course
bounds:
  min: [-1.0, -4.0, 0.0]
  max: [17.0, 4.0, 3.5]
start:
  payload: [0.0, 0.0, 1.0]
goal:
  payload: [15.5, 1.0, 1.2]
obstacles:
  # The wall at x = 5; its window spans y -0.5 .. 0.5 and z 0.6 .. 1.9.
  - box: {min: [5.0, -4.0, 0.0], max: [5.25, -0.5, 3.5]}
  - box: {min: [5.0, 0.5, 0.0], max: [5.25, 4.0, 3.5]}
  - box: {min: [5.0, -0.5, 0.0], max: [5.25, 0.5, 0.6]}
  - box: {min: [5.0, -0.5, 1.9], max: [5.25, 0.5, 3.5]}
  # Pillars and crates.
  - cylinder: {center: [8.0, -1.5], radius: 0.3, z: [0.0, 3.5]}
  - cylinder: {center: [9.0, 1.2], radius: 0.25, z: [0.0, 3.5]}
  - box: {center: [10.5, -0.3, 0.6], size: [0.8, 0.8, 1.2], yaw: 30}
  - cylinder: {center: [12.0, 2.0], radius: 0.3, z: [0.0, 3.5]}
  - cylinder: {center: [12.5, -1.8], radius: 0.25, z: [0.0, 3.5]}
  - box: {center: [13.5, 0.2, 1.0], size: [0.6, 1.2, 2.0], yaw: -20}
  - sphere: {center: [7.0, 0.3, 2.6], radius: 0.4}
