# autotrans-nmpc (schema: components/nmpc/participant/main.cpp, nmpc_schema).
# The model (masses, cable length, g) comes from config/vehicle.yaml.
# `--set key=value` overrides any key; an unknown key is an error.
rate_hz: 100                 # control rate, Hz
horizon: 20                  # shooting intervals N
step_s: 0.04                 # interval length, s (horizon 0.8 s)
weight:                      # diag(Q) per block, error-state order of nmpc/model.hpp
  quad_position: 50          # 1/m^2
  payload_position: 200      # 1/m^2
  quad_velocity: 5           # s^2/m^2
  payload_velocity: 10       # s^2/m^2
  cable_direction: 20
  cable_rate: 2              # s^2
  attitude: 5                # 1/rad^2
  thrust: 0.05               # diag(H): 1/N^2
  body_rates: 0.5            # s^2/rad^2
state_decay: 1.0             # b_x, eq. (23)
input_decay: 1.0             # b_u
terminal_factor: 10.0        # Q_e = terminal_factor exp(-b_x) Q
thrust_min: 0.5              # N
thrust_max: 40.0             # N
rate_max: 6.0                # rad/s per body axis
qp:
  max_iterations: 30
  tolerance: 1.0e-6
use_external_forces: true    # false: NMPC without force compensation (ablation)
external_forces_max_age_s: 0.5  # an older external_forces sample is dropped (the estimator gone): no force in the model, s
state_max_age_s: 0.05           # a state older than this is not flown on: no command (INDI's failsafe flies), s
tracking_error_bound: 0.3       # payload this far from its reference: tracking_status exceeded, the planner replans, m
tracking_status_rate_hz: 10     # rate of tracking_status, Hz
trajectory_file: ""           # autotrans-trajectory/1 file to track without a planner (empty: wait for the topic)
trajectory_start_s: 0.0      # clock time at which the file's t = 0, s
max_yaw_rate: 1.0            # the yaw reference turns toward a trajectory's yaw at most this fast (continuous), rad/s
