#!/usr/bin/env bash
# Several rigs, one world (issue 13): three bikesimd on the virtual rig (rig_id rig-a, rig-b, rig-c; rings and
# control sockets of their own) publish on ONE DDS domain with the loopback profile, in ONE network namespace with
# only lo (ctest runs this through tests/support/netns-run). Checks:
#   - bikesimctl pose --rig ID gets only that rig's samples, without loss, and dds-status --rig that rig's status;
#   - bikesimctl pose without --rig sees all three rigs, each with its own statistics;
#   - bikesim-bridge --source dds carries each sample's rig_id; the viewer in Debian's chromium (web/test/rigs.mjs)
#     draws three bicycles.
# Usage: bridge_rigs.sh BIKESIMD BIKESIMCTL BRIDGE SOURCE_DIR WORK_DIR WEB_ROOT
set -u
BIKESIMD=$(realpath "$1") CTL=$(realpath "$2") BRIDGE=$(realpath "$3") SRC=$(realpath "$4") WEB_ROOT=$6
WORK=$5/bridge_rigs.work
rm -rf "$WORK"
mkdir -p "$WORK"
. "$SRC/tests/support/checks.sh"
. "$SRC/tests/support/daemon_config.sh"
DOMAIN=142
RIGS=(rig-a rig-b rig-c)
pids=()
cleanup() {
  kill "${pids[@]}" 2>/dev/null
  wait 2>/dev/null
  rm -f /dev/shm/bikesim-rigs-test-$$-*
}
trap cleanup EXIT

for rig in "${RIGS[@]}"; do
  {
    daemon_config "/dev/shm/bikesim-rigs-test-$$-$rig" "$WORK/$rig.sock" true "$DOMAIN" "$SRC/config/dds-local.xml" \
      'autostart = false   # started one after the other below, so that the bicycles ride apart on the road'
    echo "rig_id = \"$rig\""
  } > "$WORK/$rig.toml"
  "$BIKESIMD" --config "$WORK/$rig.toml" > "$WORK/$rig.log" 2>&1 &
  pids+=($!)
done
for rig in "${RIGS[@]}"; do
  for _ in $(seq 100); do "$CTL" --socket "$WORK/$rig.sock" status > /dev/null 2>&1 && break; sleep 0.1; done
done
# rig-c first, rig-a last: 0.5 s apart at 5 m/s, each bicycle about 2.5 m ahead of the next (the camera follows
# rig-a, so that all three are in its view).
for rig in rig-c rig-b rig-a; do
  check "$rig: resume applied" "$CTL" --socket "$WORK/$rig.sock" resume
  sleep 0.5
done
for rig in "${RIGS[@]}"; do
  check "$rig: the daemon logs its rig_id" grep -q "as rig_id \"$rig\"" "$WORK/$rig.log"
done

# jcount FILE EXPR: how many JSON lines o of FILE satisfy the Python expression EXPR.
jcount() {
  python3 -c 'import json,sys; print(sum(1 for l in open(sys.argv[1]) if l.strip() and eval(sys.argv[2], {"o": json.loads(l)})))' "$@"
}
pose() { "$CTL" pose --domain "$DOMAIN" --json --timeout-s 20 "$@"; }
pose --rig rig-b --count 240 > "$WORK/pose-b.json" 2> "$WORK/pose-b.err"
check "pose --rig rig-b: exit 0" test $? -eq 0
check "pose --rig rig-b: 240 samples" test "$(jcount "$WORK/pose-b.json" 'o["type"] == "pose"')" -eq 240
check "pose --rig rig-b: every sample is rig-b's" \
  test "$(jcount "$WORK/pose-b.json" 'o["type"] == "pose" and o["rig_id"] != "rig-b"')" -eq 0
# Lost = gaps in the writer's RTPS sequence numbers (cycle gaps also count deadlines a loaded publisher skipped).
check "pose --rig rig-b: one summary, rig-b's, no sample lost in transport" test "$(jcount "$WORK/pose-b.json" \
  'o["type"] == "summary" and o["rig_id"] == "rig-b" and o["lost_in_transport"] == 0 and o["live"] == 240')" -eq 1 -a \
  "$(jcount "$WORK/pose-b.json" 'o["type"] == "summary"')" -eq 1

"$CTL" pose --domain "$DOMAIN" --json --rig rig-x --timeout-s 2 --count 1 > "$WORK/pose-x.json" 2> "$WORK/pose-x.err"
check "pose --rig rig-x (no such rig): exit 3 (nothing published)" test $? -eq 3
check "pose --rig rig-x: the error names the rig" grep -q 'rig_id "rig-x"' "$WORK/pose-x.err"
"$CTL" pose --domain "$DOMAIN" --rig "bad id" --count 1 > /dev/null 2> "$WORK/pose-bad.err"
check "pose --rig 'bad id': refused (exit 2)" test $? -eq 2
check "pose --rig 'bad id': the message says what is allowed" grep -q "printable ASCII" "$WORK/pose-bad.err"

pose --count 720 > "$WORK/pose-all.json" 2> "$WORK/pose-all.err"
check "pose (every rig): exit 0" test $? -eq 0
for rig in "${RIGS[@]}"; do
  check "pose (every rig): samples of $rig" \
    test "$(jcount "$WORK/pose-all.json" "o['type'] == 'pose' and o['rig_id'] == '$rig'")" -gt 100
  check "pose (every rig): a summary of $rig with no loss" \
    test "$(jcount "$WORK/pose-all.json" "o['type'] == 'summary' and o['rig_id'] == '$rig' and o['lost_in_transport'] == 0")" -eq 1
done
check "pose (every rig): no other rig" \
  test "$(jcount "$WORK/pose-all.json" "o['rig_id'] not in ('rig-a', 'rig-b', 'rig-c')")" -eq 0

"$CTL" dds-status --domain "$DOMAIN" --rig rig-c --json > "$WORK/status-c.json" 2> "$WORK/status-c.err"
check "dds-status --rig rig-c: exit 0" test $? -eq 0
check "dds-status --rig rig-c: rig-c, RUNNING" \
  test "$(jcount "$WORK/status-c.json" 'o["rig_id"] == "rig-c" and o["state_name"] == "RUNNING"')" -eq 1

"$BRIDGE" --source dds --domain "$DOMAIN" --rig-id bridge-fallback --stall-timeout-s 300 --web-root "$WEB_ROOT" \
  > "$WORK/bridge.out" 2> "$WORK/bridge.err" &
pids+=($!)
bridge=$!
for _ in $(seq 100); do grep -q "viewer http" "$WORK/bridge.out" 2>/dev/null && break; sleep 0.1; done
check "the bridge listens on 127.0.0.1:8765" grep -q "viewer http://127.0.0.1:8765/" "$WORK/bridge.out"
cd "$SRC/web"
node test/rigs.mjs http://127.0.0.1:8765/ "$WORK/three-rigs.png" "${RIGS[@]}" > "$WORK/rigs.txt" 2>&1
check "viewer: three rigs, three bicycles (web/test/rigs.mjs)" test $? -eq 0
cat "$WORK/rigs.txt"
check "the bridge is still running" kill -0 "$bridge"
for i in 0 1 2; do check "${RIGS[$i]}: the daemon is still running" kill -0 "${pids[$i]}"; done
echo "bridge stderr:"; tail -5 "$WORK/bridge.err"
[ "$failures" -eq 0 ] && echo "PASS: bridge_rigs" || echo "FAIL: bridge_rigs ($failures)"
[ "$failures" -eq 0 ]
