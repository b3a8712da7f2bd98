# The demo (scripts/autotrans demo): an unknown course (the planner knows only what the
# depth camera has shown the mapper) through a window little taller than the hanging
# system and a field of pillars, with 50 g of unknown weight hooked on at 2 s and a
# moderate gusty wind.
format: autotrans-mission/1
name: demo
scenario: ../scenarios/demo_course.yaml
map: unknown
clock: lockstep
time_limit_s: 90
seed: 1
disturbances:
  added_mass: 0.05
  added_mass_time: 2.0
  wind.mean_x: 2.0
  wind.mean_y: -1.0
  wind.gust_sigma: 0.5
goals:
  - payload: [15.5, 1.0, 1.2]
    hold_s: 1.0
