#!/usr/bin/env bash
# autotrans record and replay, checked by an independent reader: the simulator bridge
# runs while `record` writes every contract topic of uav0; @mcap/core (npm, installed by
# tests/with_mcap_core.sh) reads the file back record by record and through its index,
# its counts per channel must equal what `record` reported, every schema must be there,
# and VehicleState CDR decoded by hand in JavaScript must give the header and positions
# `topic echo` printed for the same samples. Then `replay` publishes the file and
# `topic echo` receives the recorded samples, headers unchanged. Ctrl-C ends a recording
# with a complete file; a truncated or corrupted file is refused naming the offset.
source "$(dirname "$0")/lib.sh"
HERE=$(cd "$(dirname "$0")" && pwd)
if [ -z "${MCAP_CORE_NODE_MODULES:-}" ] || [ ! -d "$MCAP_CORE_NODE_MODULES/@mcap/core" ]; then
  echo "SKIP: run through tests/with_mcap_core.sh (MCAP_CORE_NODE_MODULES names @mcap/core's node_modules)"
  exit 77
fi
export NODE_PATH="$MCAP_CORE_NODE_MODULES"
REC="$WORK/flight.mcap"

# The reader: every record with @mcap/core's stream reader (chunk CRCs checked), then
# every message again through its indexed reader (summary, chunk and message indexes).
# Prints per topic "COUNT TOPIC SCHEMA" and writes every uav0/state sample's fields as
# decoded by hand to STATES.json. Exits 1 on any inconsistency, saying which.
cat > "$WORK/read_mcap.cjs" <<'JS'
const fs = require("fs");
const { McapStreamReader, McapIndexedReader } = require("@mcap/core");
const [file, statesOut] = process.argv.slice(2);
const bytes = new Uint8Array(fs.readFileSync(file));
const problems = [];
const schemas = new Map(), channels = new Map(), counts = new Map();
let statistics = null, footer = false, dataEnd = false;
const states = {};
// VehicleState as XCDR1 little endian: encapsulation {0x00, 0x01, 0, 0}, then the header
// (int64 stamp_ns, string frame_id: uint32 length with the NUL, bytes; uint64 seq aligned
// to 8 from the end of the encapsulation), then 9 Vector3 and 1 Quaternion of float64.
function decodeState(data, message) {
  const view = new DataView(data.buffer, data.byteOffset, data.byteLength);
  if (data[0] !== 0x00 || data[1] !== 0x01) throw new Error(`encapsulation ${data[0]},${data[1]} is not CDR_LE`);
  const body = 4;
  const stamp = view.getBigInt64(body, true);
  const length = view.getUint32(body + 8, true);
  const frame = Buffer.from(data.subarray(body + 12, body + 12 + length - 1)).toString("utf8");
  if (data[body + 12 + length - 1] !== 0) throw new Error("frame_id is not NUL-terminated");
  let at = 12 + length;
  at = Math.ceil(at / 8) * 8;
  const seq = view.getBigUint64(body + at, true);
  at += 8;
  const doubles = [];
  for (let i = 0; i < 3 + 3 + 4; ++i) doubles.push(view.getFloat64(body + at + 8 * i, true));
  const size = body + at + 9 * 24 + 32;
  if (data.byteLength !== size) throw new Error(`${data.byteLength} bytes, the layout gives ${size}`);
  if (stamp !== message.publishTime) throw new Error(`stamp ${stamp} != publish time ${message.publishTime}`);
  if (Number(seq & 0xffffffffn) !== message.sequence) throw new Error(`seq ${seq} != sequence ${message.sequence}`);
  return { stamp: stamp.toString(), frame, seq: seq.toString(),
           position: doubles.slice(0, 3), velocity: doubles.slice(3, 6), attitude: doubles.slice(6, 10) };
}
const stream = new McapStreamReader({ validateCrcs: true });
stream.append(bytes);
for (let record; (record = stream.nextRecord()); ) {
  switch (record.type) {
    case "Schema": schemas.set(record.id, record); break;
    case "Channel": channels.set(record.id, record); break;
    case "Statistics": statistics = record; break;
    case "DataEnd": dataEnd = true; break;
    case "Footer": footer = true; break;
    case "Message": {
      counts.set(record.channelId, (counts.get(record.channelId) ?? 0) + 1);
      const channel = channels.get(record.channelId);
      if (channel && channel.topic === "uav0/state") {
        try { const s = decodeState(record.data, record); states[s.seq] = s; }
        catch (error) { problems.push(`uav0/state message ${record.sequence}: ${error.message}`); }
      }
      break;
    }
  }
}
if (!stream.done()) problems.push("the stream reader did not reach a valid end of the file");
if (!dataEnd || !footer) problems.push("no DataEnd or no Footer record");
if (!statistics) problems.push("no Statistics record");
for (const [id, channel] of channels) {
  const schema = schemas.get(channel.schemaId);
  const count = counts.get(id) ?? 0;
  if (channel.messageEncoding !== "cdr") problems.push(`${channel.topic}: message encoding ${channel.messageEncoding}`);
  if (!schema) { problems.push(`${channel.topic}: schema ${channel.schemaId} missing`); continue; }
  const text = Buffer.from(schema.data).toString("utf8");
  const short = schema.name.split("::").pop();
  if (schema.encoding !== "omgidl") problems.push(`${channel.topic}: schema encoding ${schema.encoding}`);
  if (!text.includes(`struct ${short} {`) || !text.includes("struct MessageHeader {") || text.includes("#include"))
    problems.push(`${channel.topic}: schema ${schema.name} does not define its type and header by itself`);
  if (statistics && statistics.channelMessageCounts.get(id) !== BigInt(count))
    problems.push(`${channel.topic}: Statistics say ${statistics.channelMessageCounts.get(id)}, the file has ${count}`);
  console.log(`${count} ${channel.topic} ${schema.name} ${schema.data.length}`);
}
(async () => {
  const readable = { size: async () => BigInt(bytes.length),
                     read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)) };
  const indexed = await McapIndexedReader.Initialize({ readable });
  const viaIndex = new Map();
  let previous = 0n;
  for await (const message of indexed.readMessages()) {
    viaIndex.set(message.channelId, (viaIndex.get(message.channelId) ?? 0) + 1);
    if (message.logTime < previous) problems.push("the index yields log times out of order");
    previous = message.logTime;
  }
  for (const [id, channel] of channels)
    if ((viaIndex.get(id) ?? 0) !== (counts.get(id) ?? 0))
      problems.push(`${channel.topic}: ${viaIndex.get(id) ?? 0} messages through the index, ${counts.get(id) ?? 0} in the file`);
  if (indexed.chunkIndexes.length !== Number(statistics ? statistics.chunkCount : -1))
    problems.push(`${indexed.chunkIndexes.length} chunk indexes for ${statistics && statistics.chunkCount} chunks`);
  fs.writeFileSync(statesOut, JSON.stringify(states));
  console.error(`${Object.keys(states).length} VehicleState samples decoded by hand; ${indexed.chunkIndexes.length} chunks`);
  for (const problem of problems) console.error(`PROBLEM: ${problem}`);
  process.exit(problems.length ? 1 : 0);
})().catch((error) => { console.error(`PROBLEM: ${error.stack}`); process.exit(1); });
JS

# Record while the bridge flies (hovering rotors are not needed: any motion will do),
# the state estimator makes `state` from its sensors, and an operator sends a goal (latched); `topic echo` prints 20 VehicleStates meanwhile,
# once both it and the recorder have matched the bridge (the first samples of a new
# best-effort writer may reach one reader and not the other).
"$AUTOTRANS" record --out "$REC" --duration 6 > "$WORK/record.out" 2> "$WORK/record.err" &
record_pid=$!
sleep 1.5
"$BIN/autotrans-sim-bridge" --scenario "$HERE/scenarios/open_room.yaml" --duration 3 --log-level warn \
  > "$WORK/bridge.out" 2>&1 &
bridge_pid=$!
"$BIN/autotrans-state-estimator" --clock sim --log-level warn > "$WORK/state_estimator.out" 2>&1 &
state_estimator_pid=$!
"$AUTOTRANS" topic pub goal '{payload_position: {x: 1.5, y: -2.25, z: 1.0}, yaw: 0.125}' 2> /dev/null
# 20 samples, of which at least 3 must be in the recording too: `state` is best effort, and
# under AddressSanitizer the recorder lost more than half of them once (CI, 2026-12-20),
# leaving fewer than 3 of 5 echoed samples to compare.
timeout 5 "$AUTOTRANS" topic echo uav0/state -n 20 > "$WORK/live.yaml" 2> /dev/null || true
status=0; wait $record_pid || status=$?
wait $bridge_pid || true
stop_within 10 $state_estimator_pid
cat "$WORK/record.out" "$WORK/record.err"
check "record exits 0 (got $status)" test $status -eq 0
check "the recording is in place and no .part is left" test -s "$REC" -a ! -e "$REC.part"
samples_of() { awk -v t="$2" '$1 == t {print $3}' "$1"; }
check "record saw more than 300 VehicleStates on uav0/state ($(samples_of "$WORK/record.out" uav0/state))" \
  test "$(samples_of "$WORK/record.out" uav0/state)" -gt 300
check "record has the latched goal" test "$(samples_of "$WORK/record.out" uav0/goal)" -eq 1
check "record lists every contract topic of uav0 and the domain (19)" \
  test "$(awk 'NR > 2 && NF == 4' "$WORK/record.out" | wc -l)" -eq 19

status=0
node "$WORK/read_mcap.cjs" "$REC" "$WORK/states.json" > "$WORK/read.out" 2> "$WORK/read.err" || status=$?
cat "$WORK/read.err"
check "@mcap/core reads every record, index and CRC without a problem (exit $status)" test $status -eq 0
check "@mcap/core's count per channel equals what record reported, for all 19 channels" python3 - "$WORK/record.out" "$WORK/read.out" <<'PY'
import sys
reported = {f[0]: int(f[2]) for f in (l.split() for l in open(sys.argv[1]).readlines()[2:]) if len(f) == 4}
read = {f[1]: (int(f[0]), f[2], int(f[3])) for f in (l.split() for l in open(sys.argv[2])) if len(f) == 4}
bad = [t for t in reported if t not in read or read[t][0] != reported[t]]
for t in sorted(reported):
    print(f"  {t}: record {reported[t]}, @mcap/core {read.get(t, ('missing',))[0]}, schema {read.get(t, ('', '-', 0))[1]} ({read.get(t, ('', '', 0))[2]} bytes)")
sys.exit(0 if len(reported) == 19 and not bad and all(v[2] > 0 for v in read.values()) else 1)
PY
# The live echo and the recording saw the same samples: match them by header.seq.
check "VehicleStates decoded by hand from the file equal what topic echo printed live" python3 - "$WORK/live.yaml" "$WORK/states.json" <<'PY'
import json, re, sys
states = json.load(open(sys.argv[2]))
docs = [d for d in open(sys.argv[1]).read().split("---") if "seq:" in d]
matched = 0
for doc in docs:
    seq = re.search(r"seq: (\d+)", doc).group(1)
    stamp = re.search(r"stamp_ns: (-?\d+)", doc).group(1)
    pos = [float(v) for v in re.search(r"quad_position:\s+x: (\S+)\s+y: (\S+)\s+z: (\S+)", doc).groups()]
    if seq not in states:
        print(f"  seq {seq}: not in the recording (best effort: may be lost)")
        continue
    s = states[seq]
    ok = s["stamp"] == stamp and s["frame"] == "world" and all(abs(a - b) <= 1e-12 * max(1.0, abs(b)) for a, b in zip(s["position"], pos))
    print(f"  seq {seq}: stamp {stamp} vs {s['stamp']}, quad_position {pos} vs {s['position']}: {'equal' if ok else 'DIFFERENT'}")
    if not ok:
        sys.exit(1)
    matched += 1
print(f"  {matched} of {len(docs)} echoed samples matched")
sys.exit(0 if matched >= 3 else 1)
PY

# Replay: topic echo receives the recorded samples, their headers as recorded.
timeout 30 "$AUTOTRANS" topic echo uav0/state -n 3 > "$WORK/replayed.yaml" 2> /dev/null &
echo_state=$!
timeout 30 "$AUTOTRANS" topic echo uav0/goal -n 1 > "$WORK/replayed_goal.yaml" 2> /dev/null &
echo_goal=$!
sleep 1.5
status=0
"$AUTOTRANS" replay "$REC" --rate 4 > "$WORK/replay.out" 2> "$WORK/replay.err" || status=$?
wait $echo_state $echo_goal || true
cat "$WORK/replay.out" "$WORK/replay.err"
check "replay exits 0 (got $status)" test $status -eq 0
total=$(awk '/^recorded/ {print $2}' "$WORK/record.out")
check "replay published every recorded sample ($(awk '/^replayed/ {print $2}' "$WORK/replay.out") of $total)" \
  test "$(awk '/^replayed/ {print $2}' "$WORK/replay.out")" = "$total"
check "replay kept the pace: 3+ s of recording took at least 0.6 s at rate 4" python3 -c "
import re, sys; t = float(re.search(r'in ([0-9.]+) s', open('$WORK/replay.out').read()).group(1)); print(f'  {t} s'); sys.exit(0 if t >= 0.6 else 1)"
check "topic echo received the replayed goal" grep -q "yaw: 0.125" "$WORK/replayed_goal.yaml"
check "topic echo received replayed VehicleStates with their recorded headers and positions" python3 - "$WORK/replayed.yaml" "$WORK/states.json" <<'PY'
import json, re, sys
states = json.load(open(sys.argv[2]))
docs = [d for d in open(sys.argv[1]).read().split("---") if "seq:" in d]
for doc in docs:
    seq = re.search(r"seq: (\d+)", doc).group(1)
    x = float(re.search(r"quad_position:\s+x: (\S+)", doc).group(1))
    stamp = re.search(r"stamp_ns: (-?\d+)", doc).group(1)
    s = states.get(seq)
    print(f"  seq {seq}: stamp {stamp}, x {x}: {'as recorded' if s and s['stamp'] == stamp and abs(s['position'][0] - x) <= 1e-12 else 'NOT in the recording'}")
    if not s or s["stamp"] != stamp or abs(s["position"][0] - x) > 1e-12:
        sys.exit(1)
sys.exit(0 if len(docs) == 3 else 1)
PY

# --all: every vehicle seen in discovery (uav0 and uav1 here); Ctrl-C ends the recording
# with a complete file.
"$AUTOTRANS" topic pub motor_command '{rotor_speeds: [100, 100, 100, 100]}' --rate 50 2> /dev/null &
pub_pid=$!
"$AUTOTRANS" topic pub motor_command '{rotor_speeds: [200, 200, 200, 200]}' --rate 50 --vehicle uav1 2> /dev/null &
pub1_pid=$!
"$AUTOTRANS" record --all --out "$WORK/interrupted.mcap" > "$WORK/int.out" 2> "$WORK/int.err" &
record_pid=$!
sleep 4
kill -INT $record_pid
status=0; wait $record_pid || status=$?
kill -INT $pub_pid $pub1_pid; wait $pub_pid $pub1_pid || true
cat "$WORK/int.err"
check "record --all ends with 0 on SIGINT (got $status)" test $status -eq 0
check "the interrupted recording is complete and has no .part" test -s "$WORK/interrupted.mcap" -a ! -e "$WORK/interrupted.mcap.part"
check "record --all found vehicle uav1 in discovery" grep -q "recording vehicle uav1" "$WORK/int.err"
node "$WORK/read_mcap.cjs" "$WORK/interrupted.mcap" "$WORK/int.json" > "$WORK/int_read.out" 2> "$WORK/int_read.err" || true
for vehicle in uav0 uav1; do
  motors=$(awk -v t=$vehicle/motor_command '$2 == t {print $1}' "$WORK/int_read.out")
  check "@mcap/core reads ${motors:-no} $vehicle motor commands in the interrupted recording, as record reported" \
    test -n "$motors" -a "${motors:-0}" -gt 50 -a "${motors:-0}" = "$(samples_of "$WORK/int.out" $vehicle/motor_command)"
done

# Bad files: the file and the offset are named, exit 2, nothing published.
size=$(stat -c %s "$REC")
head -c $((size - 1000)) "$REC" > "$WORK/truncated.mcap"
status=0; "$AUTOTRANS" replay "$WORK/truncated.mcap" 2> "$WORK/trunc.err" || status=$?
cat "$WORK/trunc.err"
check "replay of a truncated file exits 2 (got $status)" test $status -eq 2
check "the error names the file and the offset where the magic is missing" \
  grep -q "truncated.mcap: offset $((size - 1008)): the file does not end with the MCAP magic" "$WORK/trunc.err"
python3 -c "
import sys; b = bytearray(open('$REC', 'rb').read()); b[len(b) // 2] ^= 0xFF; open('$WORK/corrupt.mcap', 'wb').write(b)"
status=0; "$AUTOTRANS" replay "$WORK/corrupt.mcap" 2> "$WORK/corrupt.err" || status=$?
cat "$WORK/corrupt.err"
check "replay of a corrupted file exits 2 (got $status)" test $status -eq 2
check "the error names the file, an offset and a CRC mismatch" grep -qE "corrupt.mcap: offset [0-9]+: .*CRC mismatch" "$WORK/corrupt.err"
status=0; "$AUTOTRANS" record --out "$WORK/no/such/dir/x.mcap" --duration 1 2> "$WORK/noDir.err" || status=$?
check "record into a missing folder exits 2 (got $status)" test $status -eq 2
check "no shared memory left behind" test -z "$(dds_shm_files)"
finish
