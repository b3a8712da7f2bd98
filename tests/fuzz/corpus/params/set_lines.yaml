quad_mass=1.2
cable_length: 0.7
rotor:
  max_speed: 2500
