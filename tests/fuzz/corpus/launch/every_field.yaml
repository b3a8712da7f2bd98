format: autotrans-launch/1
vehicle: uav1
domain: 7
security: true
security_dir: keys
participants:
  - name: nmpc
    exec: autotrans-nmpc
    args: [--clock, sim]
    params: [p.yaml]
    env: {AUTOTRANS_TRANSPORT: udp, SPDLOG_LEVEL: info}
    respawn: on-failure
    respawn_delay_s: 0.5
    max_respawns: 4
    required: false
  - name: local
    exec: ./bin/autotrans-indi
    respawn: always
