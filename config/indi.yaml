# autotrans-indi (schema: components/indi/participant/main.cpp, indi_schema).
# Inertia and the propeller model come from config/vehicle.yaml.
# `--set key=value` overrides any key; an unknown key is an error.
mode: indi                 # indi (INDI) or plain (nominal-model rate controller, ablation)
rate_hz: 500               # update rate, Hz: the IMU rate of config/sim.yaml
rate_gain:                 # K_omega, 1/s (mode indi; chosen by the grid of docs/control.md)
  x: 30
  y: 30
  z: 30
filter:
  cutoff_hz: 20.0          # Butterworth cut-off of gyro and rotor speeds, Hz (mode indi)
motor:                     # robustness to the true motor time constant (components/indi/README.md)
  estimate_time_constant: true   # estimate tau_m online from commands and measured speeds
  compensate_lag: true     # a motor slower than the model is driven harder by tau_hat / tau_m
  estimator:
    command_delay_samples: 2     # from a command to the measured speed it moves (2 ms telemetry + hold)
    forgetting_time: 2.0   # s
imu_max_age_s: 0.02        # an older gyro sample is not flown on: no motor_command (the flight controller's failsafe), s
rotor_speeds_max_age_s: 0.02  # with older rotor speeds INDI falls back to the rate PID (input_selection.hpp), s
failsafe:                  # NMPC gone / state gone (level_hold.hpp, docs/reliability.md)
  command_max_age_s: 0.05  # a rate_thrust_command older than this is not flown (5 NMPC periods), s
  state_max_age_s: 0.05    # the failsafe holds the height on a state no older than this, else descends, s
  level_gain: 4.0          # k_level, 1/s
  max_rate: 2.0            # levelling rate limit per body axis, rad/s
  position_gain: 4.0       # height hold k_p, 1/s^2
  velocity_gain: 4.0       # vertical velocity k_d, 1/s (critically damped with k_p 4)
  integral_gain: 1.0       # height hold k_i, 1/s^3 (takes up an unknown weight)
  integral_limit: 3.0      # bound on the integral's acceleration, m/s^2
  descent_speed: 0.5       # descent without state, m/s
  descent_delay: 1.0       # without state, v_z is held at 0 this long first (a short dropout costs no height), s
  brake_gain: 1.5          # without state, k_brake on the horizontal velocity integrated from the accelerometer, 1/s
  max_brake_acceleration: 2.0  # its bound, m/s^2 (a tilt of 11.5 degrees)
  brake_duration: 3.0      # without state, braking stops after this long (the integration drifts), s
pid:                       # mode plain: the baseline rate PID (rate_pid.hpp, ArduPilot's form);
  roll_pitch:              # gains and the grid that chose them: docs/control.md
    p: 30                  # K_p, 1/s
    i: 150                 # K_i, 1/s^2
    imax: 20               # integrator limit, rad/s^2
    d: 0                   # K_d on the measured angular acceleration
    ff: 0                  # K_ff on the commanded rate, 1/s
  yaw:                     # low: the rotors' reaction torque (docs/control.md)
    p: 5
    i: 10
    imax: 10
    d: 0
    ff: 0
  gyro_cutoff_hz: 40.0     # second-order low-pass on the gyro, Hz
  derivative_cutoff_hz: 20.0  # first-order low-pass on the measured angular acceleration, Hz
