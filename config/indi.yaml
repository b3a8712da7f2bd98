# autotrans-indi (schema: components/indi/participant/main.cpp, indi_schema).
# Inertia and the propeller model come from config/vehicle.yaml.
# `--set key=value` overrides any key; an unknown key is an error.
mode: indi                 # indi (INDI) or plain (nominal-model rate controller, ablation)
rate_hz: 500               # update rate, Hz: the IMU rate of config/sim.yaml
rate_gain:                 # K_omega, 1/s
  x: 20
  y: 20
  z: 20
filter:
  cutoff_hz: 10.0          # Butterworth cut-off of gyro and rotor speeds, Hz
