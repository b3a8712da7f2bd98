# The simulator (schema: sim/src/sim_config.cpp, sim_schema). The true vehicle is
# config/vehicle.yaml plus the mismatches below; none of this is known to the
# controllers. Sensor noise, latency and the mount offset default to realistic
# values. `autotrans sim --set key=value` overrides any key.
step_s: 0.001                 # RK4 step, s (1 kHz)
seed: 1                       # every random process derives from it
added_mass: 0.0               # unknown mass hooked onto the payload, kg (AutoTrans: +0.05, +0.2)
added_mass_time: 0.0          # when, s (0: from the start)
wind:
  mean_x: 0.0                 # m/s, world frame (AutoTrans fan tests: 4.5 and 9)
  mean_y: 0.0
  mean_z: 0.0
  gust_sigma: 0.0             # Dryden-form gusts, standard deviation per axis, m/s
  gust_length: 20.0           # length scale L, m (correlation time L / |mean|)
aero:
  air_density: 1.225          # kg/m^3
  quad_drag_area: 0.02        # C_d A of the quadrotor, m^2 (quadratic drag in the relative wind)
  payload_drag_area: 0.006    # C_d A of the payload, m^2
  rotor_drag_x: 0.08          # linear rotor drag, body frame, N/(m/s)
  rotor_drag_y: 0.08
  rotor_drag_z: 0.0
mismatch:
  thrust_coefficient_scale: 1.0   # true k_f / nominal
  time_constant_scale: 1.0        # true motor time constant / nominal
  mount_offset_x: 0.01            # true cable mount - nominal, body frame, m
  mount_offset_y: -0.005
  mount_offset_z: -0.03
imu:                          # on the quadrotor (class of a BMI088 / ICM-42688)
  rate_hz: 500
  gyro_noise_density: 1.7e-4  # rad/s/sqrt(Hz)
  gyro_bias_walk: 2.0e-5      # rad/s^2/sqrt(Hz)
  accel_noise_density: 2.0e-3 # m/s^2/sqrt(Hz)
  accel_bias_walk: 3.0e-3     # m/s^3/sqrt(Hz)
cable_imu:                    # on the cable, as on the AutoTrans hardware
  rate_hz: 250
  gyro_noise_density: 1.7e-4
  gyro_bias_walk: 2.0e-5
  accel_noise_density: 2.0e-3
  accel_bias_walk: 3.0e-3
rotor_telemetry:              # bi-directional DShot-like
  rate_hz: 500
  noise_rpm: 30
  delay_s: 0.002
mocap:                        # the `mocap` topic: quadrotor pose and payload position
  rate_hz: 200
  position_noise: 0.0005      # m
  attitude_noise_deg: 0.2
  latency_s: 0.004
faults:                       # injected into the sensor streams, for tests; all off by default
  mocap_dropout_start_s: 0.0      # no frame is output (published) from this time, s ...
  mocap_dropout_duration_s: 0.0   # ... for this long, s (0: no dropout)
  mocap_outlier_time_s: 0.0       # the first frame output at or after this time, s, ...
  mocap_outlier_jump_x: 0.0       # ... has this added to its quadrotor position, world frame, m
  mocap_outlier_jump_y: 0.0       #     (all three 0: no outlier)
  mocap_outlier_jump_z: 0.0
  imu_dropout_start_s: 0.0        # no quadrotor IMU sample from this time, s ...
  imu_dropout_duration_s: 0.0     # ... for this long, s (0: none)
  rotor_speeds_dropout_start_s: 0.0     # no rotor speed telemetry from this time, s ...
  rotor_speeds_dropout_duration_s: 0.0  # ... for this long, s (0: none)
  push_start_s: 0.0               # a force pushes the payload from this time, s ...
  push_duration_s: 0.0            # ... for this long, s (0: none) ...
  push_force_x: 0.0               # ... this force, world frame, N
  push_force_y: 0.0
  push_force_z: 0.0
bridge_failsafe:               # autotrans-sim-bridge's own failsafe, as a flight controller's (docs/reliability.md)
  motor_command_max_age_s: 0.1  # an older motor_command is not applied (INDI gone), s
  descent_speed: 0.5            # the bridge then levels and descends at this speed, m/s
  level_gain: 4.0               # k_level, 1/s (components/indi/include/autotrans/indi/level_hold.hpp)
  velocity_gain: 4.0            # vertical velocity k_d, 1/s
  rate_p: 30                    # its rate PID (rate_pid.hpp), roll and pitch: K_p, 1/s
  rate_i: 150                   # K_i, 1/s^2
  yaw_p: 5                      # yaw: K_p, 1/s
  yaw_i: 10                     # K_i, 1/s^2
depth:                        # depth camera on the quadrotor (about a RealSense D435, reduced resolution)
  rate_hz: 20
  width: 160
  height: 120
  fov_h_deg: 87.0
  fov_v_deg: 58.0
  min_range: 0.2              # m
  max_range: 8.0              # m
  noise_coefficient: 0.005    # range noise sigma = c r^2, 1/m
  position_x: 0.12            # camera position in the body frame, m
  position_y: 0.0
  position_z: 0.02
  pitch_deg: 0.0              # pitched down, degrees
