# The vehicle (schema: sim/src/vehicle.cpp, vehicle_schema). Nominal values of the
# AutoTrans platform. The simulator's "true" vehicle is this one plus the
# mismatches of config/sim.yaml; controllers use this file as their model.
quad_mass: 1.150             # m_Q, kg
payload_mass: 0.283          # m_L, kg (nominal; unknown extra mass is a disturbance)
cable_length: 0.668          # l, m
gravity: 9.81                # m/s^2
inertia:                     # J, kg m^2, body frame (FLU), principal axes
  xx: 2.64e-3
  yy: 2.64e-3
  zz: 4.96e-3
cable_mount:                 # where the cable is fixed, body frame, m from the centre of mass
  x: 0.0
  y: 0.0
  z: 0.0
quad_radius: 0.18            # collision sphere of the quadrotor, m
payload_radius: 0.12         # collision sphere of the payload, m
thrust_min: 0.5              # collective thrust limits for planning, N
thrust_max: 40.0
tilt_max_deg: 60.0           # largest tilt of the thrust axis from +z, degrees
rotor:
  thrust_coefficient_rpm: 8.98132e-9   # k_f, N/rpm^2 (f = k_f n^2)
  drag_coefficient_rpm: 1.3e-10        # k_m, N m/rpm^2 (yaw torque = k_m n^2)
  arm_length: 0.26                     # a, m
  arm_angle_deg: 45.0                  # beta, degrees between body x and the front arms
  time_constant: 0.0333                # motor time constant, s
  min_rpm: 1200.0                      # lowest speed while armed
  max_rpm: 45000.0
  inertia: 2.0e-5                      # J_p, kg m^2, motor bell + propeller
