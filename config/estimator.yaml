# autotrans-estimator (schema: components/estimator/participant/main.cpp,
# estimator_schema). Masses and the propeller model come from config/vehicle.yaml.
# `--set key=value` overrides any key; an unknown key is an error.
rate_hz: 100                        # update and publish rate, Hz
window:
  size: 20                          # samples in the sliding window
  huber_threshold: 0.1              # d, N
  regularization: 10.0              # k_r
  regularization_threshold: 1.0     # d_r, N
filter:
  cutoff_hz: 10.0                   # Butterworth cut-off of the inputs, Hz
solver:
  max_iterations: 200               # L-BFGS iterations per update
  gradient_tolerance: 1.0e-7        # N
quad_acceleration_source: state     # state (motion capture) or imu
