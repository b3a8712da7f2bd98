# An example problem to start from: carry the payload 12 m through a wall's doorway
# and past shelving. Format: ../shared/specs/scenario-v1.md.
format: autotrans-scenario/1
name: warehouse
bounds:
  min: [-1.0, -4.0, 0.0]
  max: [14.0, 4.0, 3.5]
start:
  payload: [0.0, -2.0, 1.0]
goal:
  payload: [12.0, 2.0, 1.2]
obstacles:
  # A wall across the hall with a 1.6 m wide doorway, 2.6 m high.
  - box: {min: [5.0, -4.0, 0.0], max: [5.3, -0.2, 3.5]}
  - box: {min: [5.0, 1.4, 0.0], max: [5.3, 4.0, 3.5]}
  - box: {min: [5.0, -0.2, 2.6], max: [5.3, 1.4, 3.5]}
  # Shelving and a pillar behind it.
  - box: {min: [7.5, -3.0, 0.0], max: [8.5, -0.5, 2.2]}
  - box: {center: [9.5, 2.2, 1.0], size: [1.8, 0.6, 2.0], yaw: 25}
  - cylinder: {center: [10.5, -1.0], radius: 0.25, z: [0.0, 3.5]}
  - sphere: {center: [3.0, 0.5, 2.5], radius: 0.4}
