#!/usr/bin/env bash
# DDS-Security (docs/security.md).
# 1. Secured participants as the simulator bridge (telemetry on ground_truth, reading
#    motor_command), the planner (reading goals), INDI and an operator (writing one
#    command and one goal) while strangers try the domain:
#    - a participant without security, and one whose certificate another CA signed,
#      discover no secured endpoint, read no telemetry, and their goals and motor
#      commands never reach the planner's and the bridge's readers;
#    - the observer identity reads telemetry and the operator's goal arrives (the
#      controls: the strangers' silence is not a dead domain); the observer is refused
#      writing motor_command and goal;
#    - an expired certificate, one signed by another CA and a tampered permissions
#      document are refused outright, each naming its reason.
# 2. A real-time mission flies with security off and then on, every participant its
#    own identity: both reach their goals, tracking within the message_loss bounds.
#    (Real time: skipped under AddressSanitizer. Lockstep is refused with security:
#    docs/security.md says why.)
source "$(dirname "$0")/lib.sh"
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
SECURITY=$WORK/security
ROGUE=$WORK/rogue
# The test's own policy: the project's, plus an operator whose certificate has expired.
cp "$ROOT/config/security.yaml" "$WORK/policy.yaml"
printf '  operator_expired:\n    publish: ["*/goal"]\n    subscribe: ["*"]\n' >> "$WORK/policy.yaml"
export AUTOTRANS_BIN="$AUTOTRANS"
check "security-setup makes the CA, the governance and every identity" \
  "$ROOT/scripts/security-setup" "$SECURITY" --days 2 --policy "$WORK/policy.yaml" --expired operator_expired
check "security-setup refuses an existing directory and changes nothing" \
  bash -c "! '$ROOT/scripts/security-setup' '$SECURITY' 2>/dev/null && test -s '$SECURITY/ca.cert.pem'"
# Another CA with the same identity names: what an intruder who read docs/security.md makes.
"$ROOT/scripts/security-setup" "$ROGUE" --days 2 > /dev/null
check "identity certificates are ECDSA prime256v1, signed by the CA" bash -c \
  "openssl x509 -in '$SECURITY/identities/indi/cert.pem' -noout -text | grep -q 'ASN1 OID: prime256v1' &&
   openssl verify -CAfile '$SECURITY/ca.cert.pem' '$SECURITY/identities/indi/cert.pem' > /dev/null"
check "the rogue certificate does not verify against our CA" \
  bash -c "! openssl verify -CAfile '$SECURITY/ca.cert.pem' '$ROGUE/identities/operator/cert.pem' > /dev/null 2>&1"
# A tampered permissions document: the observer's, granted motor_command by hand.
cp -r "$SECURITY" "$WORK/tampered"
sed -i 's|<subscribe>|<publish><topics><topic>*/motor_command</topic></topics></publish><subscribe>|' \
  "$WORK/tampered/identities/observer/permissions.p7s"

# ---- 1. strangers against secured participants ----
# Over UDP, as a stranger on the network would come. (With the default transport the
# fifteen participants of this part, ending within a second of each other, left their
# shared-memory port files behind: 25 files, 2026-12-21.)
export AUTOTRANS_SECURITY_DIR=$SECURITY AUTOTRANS_TRANSPORT=udp
quiet=(--log-level warn)
on=(env AUTOTRANS_SECURITY=true)
truth='{header: {frame_id: world}, quad_position: {z: 1.5}, quad_attitude: {w: 1}, payload_position: {z: 0.5}, cable_direction: {z: -1}}'
"${on[@]}" "$AUTOTRANS" topic pub uav0/ground_truth "$truth" --rate 50 --count 900 --identity sim "${quiet[@]}" \
  > "$WORK/truth.pub" 2>&1 &
truth_pid=$!
"${on[@]}" timeout -s INT 16 "$AUTOTRANS" topic echo uav0/goal --identity planner "${quiet[@]}" > "$WORK/planner.goals" 2>&1 &
planner_pid=$!
"${on[@]}" timeout -s INT 16 "$AUTOTRANS" topic echo uav0/motor_command --identity sim "${quiet[@]}" \
  > "$WORK/bridge.motors" 2>&1 &
bridge_pid=$!
sleep 2
# Readers for 8 s each: the observer must see telemetry, the strangers nothing.
timeout -s INT 8 "$AUTOTRANS" topic echo uav0/ground_truth -n 3 "${quiet[@]}" > "$WORK/plain.echo" 2>&1 &
p1=$!
timeout -s INT 8 env AUTOTRANS_SECURITY=true AUTOTRANS_SECURITY_DIR="$ROGUE" \
  "$AUTOTRANS" topic echo uav0/ground_truth -n 3 --identity operator "${quiet[@]}" > "$WORK/rogue.echo" 2>&1 &
p2=$!
"${on[@]}" timeout -s INT 8 "$AUTOTRANS" topic echo uav0/ground_truth -n 3 "${quiet[@]}" > "$WORK/observer.echo" 2>&1 &
p3=$!
timeout -s INT 8 "$AUTOTRANS" topic list --wait 5 "${quiet[@]}" > "$WORK/plain.list" 2>&1 &
p4=$!
stranger_goal='{payload_position: {x: 4.44, y: -4.0, z: 1.0}}'
timeout -s INT 10 "$AUTOTRANS" topic pub uav0/goal "$stranger_goal" --rate 5 --count 25 "${quiet[@]}" \
  > "$WORK/plain.pub" 2>&1 &
p5=$!
timeout -s INT 10 env AUTOTRANS_SECURITY=true AUTOTRANS_SECURITY_DIR="$ROGUE" \
  "$AUTOTRANS" topic pub uav0/goal "$stranger_goal" --rate 5 --count 25 --identity operator "${quiet[@]}" \
  > "$WORK/rogue.pub" 2>&1 &
p6=$!
timeout -s INT 10 "$AUTOTRANS" topic pub uav0/motor_command '{rotor_speeds: [111, 111, 111, 111]}' --rate 5 --count 25 \
  "${quiet[@]}" > "$WORK/plain_motor.pub" 2>&1 &
p7=$!
set +e
"${on[@]}" timeout -s INT 10 "$AUTOTRANS" topic pub uav0/motor_command '{rotor_speeds: [222, 222, 222, 222]}' \
  --identity indi "${quiet[@]}" > "$WORK/indi.pub" 2>&1
indi=$?
"${on[@]}" timeout -s INT 10 "$AUTOTRANS" topic pub uav0/goal '{payload_position: {x: 1.11, y: 0.0, z: 1.0}}' \
  --identity operator "${quiet[@]}" > "$WORK/operator.pub" 2>&1
operator=$?
"${on[@]}" "$AUTOTRANS" topic pub uav0/motor_command '{rotor_speeds: [0, 0, 0, 0]}' --identity observer \
  "${quiet[@]}" > "$WORK/observer_motor.pub" 2>&1
observer_motor=$?
"${on[@]}" "$AUTOTRANS" topic pub uav0/goal "$stranger_goal" --identity observer "${quiet[@]}" \
  > "$WORK/observer_goal.pub" 2>&1
observer_goal=$?
"${on[@]}" timeout -s INT 8 "$AUTOTRANS" topic echo uav0/ground_truth -n 1 --identity operator_expired \
  "${quiet[@]}" > "$WORK/expired.echo" 2>&1
expired=$?
AUTOTRANS_SECURITY=true AUTOTRANS_SECURITY_DIR="$WORK/tampered" timeout -s INT 8 \
  "$AUTOTRANS" topic echo uav0/ground_truth -n 1 --identity observer "${quiet[@]}" > "$WORK/tampered.echo" 2>&1
tampered=$?
# Our CA's directory with the rogue CA's certificate in place of the observer's own.
cp -r "$SECURITY" "$WORK/mixed"
cp "$ROGUE/identities/observer/cert.pem" "$WORK/mixed/identities/observer/cert.pem"
AUTOTRANS_SECURITY=true AUTOTRANS_SECURITY_DIR="$WORK/mixed" timeout -s INT 8 \
  "$AUTOTRANS" topic echo uav0/ground_truth -n 1 --identity observer "${quiet[@]}" > "$WORK/mixed.echo" 2>&1
mixed=$?
wait $p1 $p2 $p3 $p4 $p5 $p6 $p7
wait $planner_pid $bridge_pid
kill -INT $truth_pid 2>/dev/null; wait $truth_pid
set -e
count_samples() { grep -c '^---$' "$1" || true; }
check "the observer read telemetry ($(count_samples "$WORK/observer.echo") ground_truth samples)" \
  test "$(count_samples "$WORK/observer.echo")" -ge 3
check "a participant without security read no telemetry" test "$(count_samples "$WORK/plain.echo")" -eq 0
check "a participant of another CA read no telemetry" test "$(count_samples "$WORK/rogue.echo")" -eq 0
check "a participant without security discovered no secured writer (uav0/ground_truth: 0 writers)" \
  bash -c "grep -qE '^uav0/ground_truth +[^ ]+ +0 ' '$WORK/plain.list'"
check "the strangers published their goals (nothing stopped them locally)" \
  bash -c "grep -q 'published 25 sample' '$WORK/plain.pub' && grep -q 'published 25 sample' '$WORK/rogue.pub'"
check "the operator's goal reached the planner's reader (exit $operator)" \
  bash -c "[ $operator -eq 0 ] && grep -q 'x: 1.11' '$WORK/planner.goals'"
check "no stranger's goal reached the planner's reader ($(count_samples "$WORK/planner.goals") goal samples)" \
  bash -c "! grep -q '4.44' '$WORK/planner.goals'"
check "INDI's motor command reached the bridge's reader (exit $indi)" \
  bash -c "[ $indi -eq 0 ] && grep -q '222' '$WORK/bridge.motors'"
check "no stranger's motor command reached the bridge's reader, 25 sent" \
  bash -c "grep -q 'published 25 sample' '$WORK/plain_motor.pub' && ! grep -q '111' '$WORK/bridge.motors'"
check "the observer may not write motor_command (exit $observer_motor)" \
  bash -c "[ $observer_motor -ne 0 ] && grep -q \"identity 'observer' may not publish\" '$WORK/observer_motor.pub'"
check "the observer may not write goal (exit $observer_goal)" \
  bash -c "[ $observer_goal -ne 0 ] && grep -q \"identity 'observer' may not publish\" '$WORK/observer_goal.pub'"
check "an expired certificate is refused, saying so (exit $expired)" \
  bash -c "[ $expired -ne 0 ] && grep -q 'cert.pem expired on 2021-01-01' '$WORK/expired.echo'"
check "a tampered permissions document is refused, saying so (exit $tampered)" \
  bash -c "[ $tampered -ne 0 ] && grep -q 'permissions.p7s does not verify' '$WORK/tampered.echo'"
check "a certificate signed by another CA is refused, saying so (exit $mixed)" \
  bash -c "[ $mixed -ne 0 ] && grep -q 'cert.pem is not signed by' '$WORK/mixed.echo'"
check "a lockstep participant with security is refused, naming why" \
  bash -c "! AUTOTRANS_SECURITY=true '$BIN/autotrans-nmpc' --clock sim --lockstep > '$WORK/lockstep.out' 2>&1 &&
           grep -q 'lockstep' '$WORK/lockstep.out' && grep -q 'security' '$WORK/lockstep.out'"

# ---- 2. a real-time mission, security off and on ----
unset AUTOTRANS_TRANSPORT
if [ -n "${ASAN_OPTIONS:-}" ]; then
  echo "note: the real-time missions are not flown under AddressSanitizer"
else
  realtime_mission "$WORK/plain.yaml" secured-off "time_limit_s: 30"
  realtime_mission "$WORK/secured.yaml" secured-on "time_limit_s: 30" "security: true"
  echo "security  exit  goals  payload RMSE / max (cm)  quadrotor RMSE (cm)  INDI failsafe cycles  states withheld"
  for name in plain secured; do
    fly_mission "$name" "$WORK/$name.yaml" "$WORK/$name" || continue
    status=$MISSION_STATUS
    R="$WORK/$name/report.json"
    check "$name: the mission exits 0 with both goals reached (exit $status)" \
      test "$status" -eq 0 -a "$(json "$R" "r['goals']['reached']")" = 2
    check "$name: payload RMSE under 3 cm, its maximum under 10 cm" \
      test "$(json "$R" "r['tracking_cm']['payload']['rmse'] < 3 and r['tracking_cm']['payload']['max'] < 10")" = True
  done
  check "secured: the launch ran secured, and no participant was refused anything" bash -c \
    "grep -q '^security: true' '$WORK/secured/launch.yaml' && ! grep -qiE 'refused|may not (publish|subscribe)' '$WORK/secured/launch.log'"
fi
left=$(dds_shm_files | tr '\n' ' ')
check "nothing left in /dev/shm (${left:-none})" test -z "$left"
finish
