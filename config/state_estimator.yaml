# autotrans-state-estimator (schema: components/state_estimator/participant/main.cpp,
# state_estimator_schema; the filters: docs/state_estimator.md). The cable mount,
# cable length and gravity come from config/vehicle.yaml (the nominal vehicle). The
# noise figures are those of the sensors (config/sim.yaml for the simulator).
# `--set key=value` overrides any key; an unknown key is an error.
rate_hz: 500                  # update and publish rate, Hz (the quadrotor IMU's)
imu:                          # quadrotor IMU, body frame
  gyro_noise_density: 1.7e-4  # rad/s/sqrt(Hz)
  gyro_bias_walk: 2.0e-5      # rad/s^2/sqrt(Hz)
  accel_noise_density: 2.0e-3 # m/s^2/sqrt(Hz)
  accel_bias_walk: 3.0e-3     # m/s^3/sqrt(Hz)
cable_imu:                    # cable IMU, cable frame
  gyro_noise_density: 1.7e-4
  gyro_bias_walk: 2.0e-5
  accel_noise_density: 2.0e-3
  accel_bias_walk: 3.0e-3
imu_rate_hz: 500              # nominal rates, Hz (size the history only)
cable_imu_rate_hz: 250
mocap:
  position_sigma: 0.0005      # m per axis
  attitude_sigma_deg: 0.2     # degrees per axis
gate:                         # chi-square gates on the innovations (0.9999)
  quad: 27.86                 # 6 dof: quadrotor position and attitude
  payload: 21.11              # 3 dof: payload position
history_s: 0.1                # how late a motion-capture sample may arrive, s
timeout:                      # healthy (state published) only while each stream is younger
  mocap_s: 0.1
  imu_s: 0.02
  cable_imu_s: 0.02
cable_rate_blend_time_s: 0    # cable gyro blend into the cable direction rate, s (0: off, the rate from the
                              # estimated velocities alone: the better with the mount estimated, docs/state_estimator.md)
payload_process_noise: 0.02   # m/s^2/sqrt(Hz), added to the cable accelerometer's density
mount_estimation:             # the TRUE cable mount, for the cable IMU's frame (docs/state_estimator.md "Mount estimate")
  initial_sigma: 0.05         # m per axis: prior of the true mount around config/vehicle.yaml's (0: not estimated,
                              # the frame of the nominal mount); a lateral 5 cm offset tilts that frame by 4.3 deg
  cable_length_sigma: 0.001   # m: noise of the pseudo-measurement |mount -> payload| = cable_length (0: not applied)
  taut_specific_force: 2.0    # m/s^2: that pseudo-measurement only while the cable accelerometer reads more than
                              # this up the cable (a slack cable reads ~0)
  settle_sigma: 0.1           # m/s^2: state published only once the payload acceleration's standard deviation
                              # (bias and mount not yet learnt after a start) is at most this
