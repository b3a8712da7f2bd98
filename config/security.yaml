# DDS-Security, least privilege (docs/security.md): what each identity may publish and
# subscribe. scripts/security-setup makes one certificate and one signed permissions
# document per identity from this file (schema: components/cli/security_policy.cpp);
# `autotrans security permissions NAME` prints one. Everything not allowed here is
# denied. Topic names are DDS topic names, matched as shell patterns: "*/state" is
# uav0/state, uav1/state, ...
domains: {min: 0, max: 232}
# What the governance protects on every topic, and how: NONE, SIGN (authenticated) or
# ENCRYPT (authenticated and hidden). Every RTPS message is signed for each receiver, so
# nobody forges a sample, a heartbeat or a gap; each sample's data is encrypted once.
# Signing each submessage again (metadata) cost the real-time stack on 2 cores its
# deadlines (1 crash in 3 missions; docs/security.md, "Cost").
protection:
  discovery: ENCRYPT
  liveliness: ENCRYPT
  rtps: SIGN
  metadata: NONE
  data: ENCRYPT
# What the runtime of every participant of the stack uses: its heartbeat and, in
# simulated time, the simulator's clock and the lockstep protocol (docs/lockstep.md).
stack_runtime:
  publish: [health, lockstep/ack, lockstep/announce]
  subscribe: [clock]
identities:
  sim:  # the simulator bridge, the lockstep master (a hardware bridge takes this identity)
    publish: ["*/mocap", "*/ground_truth", "*/imu", "*/cable_imu", "*/rotor_speeds", "*/depth_points", clock]
    subscribe: ["*/motor_command", health, lockstep/ack, lockstep/announce]
  state_estimator:
    publish: ["*/state"]
    subscribe: ["*/mocap", "*/imu", "*/cable_imu"]
  estimator:  # the external-force estimator
    publish: ["*/external_forces"]
    subscribe: ["*/state", "*/imu", "*/rotor_speeds"]
  mapper:
    publish: ["*/map"]
    subscribe: ["*/depth_points"]
  planner:
    publish: ["*/trajectory", "*/planner_status"]
    subscribe: ["*/state", "*/map", "*/goal", "*/tracking_status"]
  nmpc:
    publish: ["*/rate_thrust_command", "*/tracking_status"]
    subscribe: ["*/state", "*/trajectory", "*/external_forces"]
  indi:
    publish: ["*/motor_command"]
    subscribe: ["*/rate_thrust_command", "*/state", "*/imu", "*/rotor_speeds"]
  operator:  # a person or the mission runner: sets goals, watches the flight
    publish: ["*/goal"]
    subscribe: ["*"]
  observer:  # telemetry only: reads everything, writes nothing (not even a heartbeat)
    stack_runtime: false
    publish: []
    subscribe: ["*"]
