# Settings every participant shares (schema: components/runtime/src/node.cpp,
# runtime_schema). Environment variables AUTOTRANS_VEHICLE, AUTOTRANS_DOMAIN,
# AUTOTRANS_CLOCK, AUTOTRANS_LOCKSTEP, AUTOTRANS_TRANSPORT, AUTOTRANS_INJECTED_LOSS_PERCENT
# and the flags --vehicle, --domain, --clock, --lockstep, --log-level, --transport
# override them, in that order.
vehicle: uav0              # topic namespace: <vehicle>/state, <vehicle>/motor_command, ...
domain_id: 0               # DDS domain
clock: wall                # wall (real flight, real-time simulation) or sim (time from the clock topic)
lockstep: false            # with clock: sim, answer every simulator step (docs/lockstep.md)
lockstep_timeout_s: 10.0   # wall time to wait for a step's inputs before going on and counting a miss
heartbeat_period_s: 1.0    # health heartbeat period
watchdog_s: 5.0            # main loop without progress this long: the heartbeat says degraded ("main loop stalled")
log_level: info            # trace, debug, info, warn, error, off
transport: default         # default: shared memory + UDP; udp: UDP only
injected_loss_percent: 0   # fault injection for tests: share of outgoing data messages dropped (needs udp)
discovery_announcement_period_s: 0.5  # participant announcements after the first ten (50 ms apart); lease 20 s
# DDS-Security (docs/security.md; env AUTOTRANS_SECURITY, AUTOTRANS_SECURITY_DIR,
# AUTOTRANS_IDENTITY; flags --security, --security-dir, --identity): authentication,
# access control and encryption with the files scripts/security-setup made.
security: false
security_dir: ""           # that directory (relative: to the working directory)
identity: ""               # empty: the participant's own (planner, nmpc, ...; tools: observer, a mission: operator)
# A link to one of ours not authenticated this long after its discovery is broken (Fast
# DDS 2.9 leaves some handshakes of a busy start unfinished); before its first output
# one side of such a pair ends so that its launcher starts it again (docs/security.md).
security_link_timeout_s: 4.0
security_relink: true      # false: such a link is only reported (env AUTOTRANS_SECURITY_RELINK; for measurements)
