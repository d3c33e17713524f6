#!/usr/bin/env bash
# bikesimd publishing pose/status over DDS, with bikesimctl subscribers, all inside ONE network namespace that has
# only lo (ctest runs this through tests/support/netns-run) and with the loopback profile config/dds-local.xml:
#   1. bikesimctl pose --count 1000: 1000 samples, cycles strictly increasing, 120 Hz +- 2 %, values equal to the
#      state ring's samples of the same cycles (recorded in parallel with bikesimctl record);
#   2. a late joiner (bikesimctl dds-status) gets the Status at once (TRANSIENT_LOCAL);
#   3. a subscriber SIGSTOPped for 3 s does not disturb the RT loop: every cycle reaches the ring, no publisher write
#      fails (checked by counts; the overrun comparison is the benchmark bench/dds/stalled-subscriber).
# Usage: daemon_dds.sh BIKESIMD BIKESIMCTL SOURCE_DIR WORK_DIR DOMAIN
set -u
BIKESIMD=$1 CTL=$2 SRC=$3 DOMAIN=$5
WORK=$4/daemon_dds.work
. "$(dirname "$0")/../support/checks.sh"
fresh_dir "$WORK"
. "$(dirname "$0")/../support/daemon_config.sh"
write_config() {  # file dds_enabled
  daemon_config "/dev/shm/bikesim-dds-test-$$" "$WORK/control.sock" "$2" "$DOMAIN" "$SRC/config/dds-local.xml" \
    'initial_state_deg = [10.0, 5.0, 0.0, 0.0]   # a moving bicycle, so that the compared values are not all zero' \
    > "$1"
}
RING=/dev/shm/bikesim-dds-test-$$

# 1 + 2: a 14 s run.
write_config "$WORK/dds.toml" true
"$BIKESIMD" --config "$WORK/dds.toml" --duration 14 > "$WORK/run.daemon.log" 2>&1 &
daemon=$!
for _ in $(seq 300); do [ -e "$RING" ] && break; sleep 0.1; done
"$CTL" --ring "$RING" record "$WORK/ring.csv" --duration 11 --wait 10 > "$WORK/record.log" 2>&1 &
record=$!
"$CTL" --json pose --domain "$DOMAIN" --count 1000 --timeout-s 20 > "$WORK/pose.jsonl" 2> "$WORK/pose.err"
check "pose --count 1000 exits 0" test $? -eq 0
# (The timeout only bounds a hang: discovery on a loaded machine can take seconds.)
"$CTL" --json dds-status --domain "$DOMAIN" --timeout-s 10 > "$WORK/status.json" 2>&1
check "late joiner: dds-status gets the Status at once" grep -q '"state_name":"RUNNING"' "$WORK/status.json"
wait "$record"
check "record of the ring lost nothing" test $? -eq 0
wait "$daemon"
check "the daemon exits 0" test $? -eq 0
missed=$(sed -nE 's/.*dds: .* ([0-9]+) missed deadlines.*/\1/p' "$WORK/run.daemon.log" | tail -1)
python3 - "$WORK/pose.jsonl" "$WORK/ring.csv" "${missed:-0}" > "$WORK/compare.txt" 2>&1 <<'PY'
import csv, json, sys
poses = [json.loads(l) for l in open(sys.argv[1]) if '"type":"pose"' in l]
ring = {int(r["cycle"]): r for r in csv.DictReader(open(sys.argv[2]))}
missed = int(sys.argv[3])
problems = []
if len(poses) != 1000: problems.append(f"{len(poses)} pose samples, expected 1000")
cycles = [p["cycle"] for p in poses]
if any(b <= a for a, b in zip(cycles, cycles[1:])): problems.append("cycles not strictly increasing")
# Rate in the daemon's own time base (1 kHz cycles): 120 Hz +- 2 % when the publisher kept all its deadlines.
rate = (len(cycles) - 1) / ((cycles[-1] - cycles[0]) / 1000.0)
print(f"pose rate {rate:.2f} Hz over {len(cycles)} samples; publisher missed {missed} deadlines")
if rate > 120 * 1.02: problems.append(f"rate {rate:.2f} Hz above 120 Hz + 2 %")
if missed == 0 and rate < 120 * 0.98: problems.append(f"rate {rate:.2f} Hz below 120 Hz - 2 % with no missed deadline")
fields = {"x_m": "x_m", "y_m": "y_m", "yaw_rad": "psi_rad", "roll_rad": "phi_rad", "steer_rad": "delta_rad",
          "speed_mps": "v_mps", "pitch_rad": "pitch_rad", "rear_wheel_angle_rad": "rear_wheel_angle_rad",
          "stamp_ns": "stamp_ns"}
compared = 0
for p in poses:
    r = ring.get(p["cycle"])
    if r is None: continue
    compared += 1
    for k, col in fields.items():
        if abs(float(p[k]) - float(r[col])) > 1e-9 * max(1.0, abs(float(r[col]))):
            problems.append(f"cycle {p['cycle']}: pose {k} = {p[k]} but ring {col} = {r[col]}")
            break
print(f"{compared} pose samples compared with the ring's samples of the same cycle")
if compared < 900: problems.append(f"only {compared} samples found in the ring recording")
print("\n".join(problems[:10]) or "all equal")
sys.exit(1 if problems else 0)
PY
compare_status=$?
check "pose samples: count, order, rate, equal to the ring ($(head -2 "$WORK/compare.txt" | tr '\n' ' '))" \
  test "$compare_status" -eq 0

# 3: a subscriber SIGSTOPped for 3 s. Isolation is checked by structure and counts, never by timing (the overrun
#    comparison with a run without DDS is a benchmark: bench/dds/stalled-subscriber): while the subscriber is stopped
#    the ring gets every cycle (a parallel record loses nothing and has no gap), the loop stays RUNNING, the
#    publisher's BEST_EFFORT writes never fail (its own count), and after SIGCONT the subscriber gets new samples.
"$BIKESIMD" --config "$WORK/dds.toml" --duration 15 > "$WORK/stall.daemon.log" 2>&1 &
daemon=$!
for _ in $(seq 300); do [ -e "$RING" ] && break; sleep 0.1; done
"$CTL" --ring "$RING" record "$WORK/stall.csv" --wait 10 > "$WORK/stall.record.log" 2>&1 &
record=$!
"$CTL" --json pose --domain "$DOMAIN" --timeout-s 0 > "$WORK/stall.pose.jsonl" 2> "$WORK/stall.pose.err" &
sub=$!
wait_for_log "$WORK/stall.pose.jsonl" '"type":"pose"' 200
kill -STOP "$sub"
sleep 3
# The loop's cycle at the resume: pose samples of later cycles were certainly received after SIGCONT.
resume_cycle=$("$CTL" --ring "$RING" --json status | python3 -c 'import json,sys; print(json.load(sys.stdin)["cycle"])')
kill -CONT "$sub"
sleep 1
wait "$daemon"
check "the daemon with a stalled subscriber exits 0" test $? -eq 0
wait "$record"
check "record during the stall lost nothing (exit 0)" test $? -eq 0
kill "$sub" 2> /dev/null
wait "$sub" 2> /dev/null
python3 - "$WORK/stall.csv" > "$WORK/stall.check" 2>&1 <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
cycles = [int(r["cycle"]) for r in rows]
gaps = sum(1 for a, b in zip(cycles, cycles[1:]) if b != a + 1)
states = {r["state"] for r in rows}
print(f"{len(rows)} cycles recorded, {gaps} gaps, states {sorted(states)}")
sys.exit(0 if rows and gaps == 0 and states == {"3"} else 1)
PY
check "every cycle reached the ring during the stall, all RUNNING ($(cat "$WORK/stall.check"))" test $? -eq 0
failures_logged=$(sed -nE 's/.*dds: .* ([0-9]+) write failures.*/\1/p' "$WORK/stall.daemon.log" | tail -1)
check "the publisher's own count: ${failures_logged:-no} write failures" test "${failures_logged:-x}" = 0
after=$(python3 -c 'import json,sys
print(sum(1 for l in open(sys.argv[1]) if l.startswith("{") and json.loads(l).get("type") == "pose"
          and json.loads(l)["cycle"] > int(sys.argv[2])))' "$WORK/stall.pose.jsonl" "${resume_cycle:-999999999}")
check "the subscriber got $after samples of cycles after the resume (cycle ${resume_cycle:-?})" test "$after" -gt 0

if [ "$failures" -ne 0 ]; then
  for f in "$WORK"/*.log "$WORK"/*.err "$WORK"/compare.txt; do echo "--- $f"; tail -n 20 "$f"; done
  echo "$failures check(s) failed"
  exit 1
fi
echo "all checks passed"
