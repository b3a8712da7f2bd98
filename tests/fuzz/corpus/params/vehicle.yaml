# The vehicle (schema: components/vehicle/src/vehicle.cpp, vehicle_schema). Nominal
# values of the AutoTrans platform, and the default vehicle of the scenario spec. Every
# part reads its vehicle from here at run time: the planner, its independent check and
# plots, the controllers and the estimator (their model), and the simulator, whose
# "true" vehicle is this one plus the mismatches of config/sim.yaml. A scenario or a
# mission may name another vehicle file (docs/formats.md).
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
v_max: 3.0                   # payload speed limit, m/s (a scenario's limits.v_max overrides it)
a_max: 4.0                   # payload acceleration limit, m/s^2 (limits.a_max overrides it)
taut_margin: 0.5             # the cable counts as taut while the payload's a_z >= -g + taut_margin, m/s^2
rotor:
  thrust_coefficient_rpm: 8.98132e-9   # k_f, N/rpm^2 (f = k_f n^2)
  drag_coefficient_rpm: 1.3e-10        # k_m, N m/rpm^2 (yaw torque = k_m n^2)
  arm_length: 0.26                     # a, m
  arm_angle_deg: 45.0                  # beta, degrees between body x and the front arms
  time_constant: 0.0333                # motor time constant, s
  min_rpm: 1200.0                      # lowest speed while armed
  max_rpm: 45000.0
  inertia: 2.0e-5                      # J_p, kg m^2, motor bell + propeller
