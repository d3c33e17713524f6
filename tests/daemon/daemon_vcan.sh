#!/usr/bin/env bash
# bikesimd (the real daemon, rig.backend = "can") against the rig emulator bikesim-rig on vcan0, inside the QEMU guest
# booting Debian's PREEMPT_RT kernel (ctest vcan.daemon_vcan):
#   1. start-up with loop.require_rt = true: mlockall + SCHED_FIFO really succeed in the guest, READY, RUNNING;
#   2. the Fig. 3a check through CAN for 10 s: hands-off at 5 m/s from the paper's x0 (bars at rest), recorded with bikesimctl, against the Whipple model
#      alone (bikesim simulate --rig none), same RMS bound as the virtual rig (1.5 deg);
#   3. SIGTERM: exit 0, the drive quick-stopped and disabled (the emulator's log says so);
#   4. kill -9 of the daemon: the emulated drive's heartbeat consumer stops the motor on its own;
#   5. haptic_law = kinematic-torque: the drive runs cyclic synchronous torque (mode 10), T_delta follows the static
#      equations from the measured steer, and the drive's torque actual is the commanded -T_delta.
# The guest runs under software emulation: the loop runs at 100 Hz (10 ms per SYNC, as in tests/can/can_rig_vcan.sh);
# the same code runs at 1 kHz on a real bus.
# Usage: daemon_vcan.sh BIKESIMD BIKESIMCTL BIKESIM BIKESIM_RIG WORK_DIR
set -u
BIKESIMD=$1 CTL=$2 BIKESIM=$3 RIG=$4
WORK=$5/daemon_vcan.work
. "$(dirname "$0")/../support/checks.sh"
. "$(dirname "$0")/../support/rig_emulator.sh"
fresh_dir "$WORK"

CFG=$WORK/daemon.toml
cat > "$CFG" <<TOML
[loop]
rate_hz = 100.0
require_rt = true
priority = 80
max_consecutive_overruns = 1000   # the emulated guest is not real time (tests/vm/README.md): never fault on its stalls
[run]
speed_mps = 5.0
# The paper's x0 but with the handlebars at rest: the emulated bars wait through the seconds of CAN boot, so they
# cannot start moving at the paper's 42.86 deg/s the way the in-process rig does (they start at 13.15 deg).
initial_state_deg = [22.72, 13.15, 29.94, 0.0]
[safety]
stale_cycles_max = 50     # as rig.can.stale_cycles_to_fault: the emulated guest stalls for ~100 ms at times
[simulator]
kalman_q = 1.0
kalman_r = 0.001
[ipc]
ring_path = "/dev/shm/bikesim-vcan"
control_socket = "/tmp/bikesim-vcan.sock"   # the guest's tmpfs: 9p cannot hold sockets
[dds]
enabled = false
[rig]
backend = "can"
TOML
cat "$(dirname "$0")/../support/vcan-rig-can.toml" >> "$CFG"

# 1 + 2 + 3: a 10 s run (1000 cycles at 100 Hz), recorded from the first cycle.
start_rig run "$CFG" --rider hands-off  # its bars start at the config's x0 steer
"$BIKESIMD" --config "$CFG" > "$WORK/run.daemon.log" 2>&1 &
daemon=$!
check "the daemon comes up READY on the emulated drive" wait_for_log "$WORK/run.daemon.log" "ready: loop running" 600
check "mlockall + SCHED_FIFO worked (no best-effort warning)" bash -c "! grep -q 'best effort' '$WORK/run.daemon.log'"
timeout 120 "$CTL" --ring /dev/shm/bikesim-vcan record "$WORK/run.csv" --duration 10 --from-oldest --wait 30 \
  > "$WORK/record.log" 2>&1
check "bikesimctl record lost no sample" test $? -eq 0
kill -TERM "$daemon"
for _ in $(seq 300); do kill -0 "$daemon" 2> /dev/null || break; sleep 0.1; done
kill -9 "$daemon" 2> /dev/null
wait "$daemon"
status=$?
check "SIGTERM: the daemon exits 0" test "$status" -eq 0
check "SIGTERM: the daemon disabled the drive" grep -q "motor stopped, drive disabled" "$WORK/run.daemon.log"
sleep 0.5
check "the emulated drive saw quick stop + disable voltage" grep -Eqi "quick stop|switch on disabled|disable" "$WORK/run.rig.log"
stop_rig

"$BIKESIM" simulate --rig none --config "$CFG" --duration 10 --dt 0.01 --out "$WORK/whipple.csv" --quiet
rms=$(python3 - "$WORK/run.csv" "$WORK/whipple.csv" <<'PY'
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
ref = list(csv.DictReader(open(sys.argv[2])))
# The drive is enabled by the loop's first cycles (CONFIGURING, docs/design.md §11): the model starts from x0 at the
# first RUNNING cycle, which is t = 0 of the Whipple reference.
start = next((i for i, r in enumerate(rows) if float(r["state"]) == 3), len(rows))
run = rows[start:]
n = min(len(run), len(ref))
def rms(k):
    return math.degrees(math.sqrt(sum((float(run[i][k]) - float(ref[i][k])) ** 2 for i in range(n)) / n)) if n else 99.0
print(f"{rms('phi_rad'):.3f} {rms('delta_rad'):.3f} {len(rows)} {rows[0]['cycle']}")
PY
)
read -r rms_phi rms_delta rows first_cycle <<< "$rms"
echo "Fig. 3a through CAN: RMS phi $rms_phi deg, delta $rms_delta deg over $rows rows (first cycle $first_cycle)"
check "the recording starts at cycle 0 and has 1000 rows (10 s)" test "$first_cycle" = 0 -a "$rows" -ge 999
check "Fig. 3a through CAN: RMS phi $rms_phi deg < 1.5" awk -v v="$rms_phi" 'BEGIN { exit !(v < 1.5) }'
check "Fig. 3a through CAN: RMS delta $rms_delta deg < 1.5" awk -v v="$rms_delta" 'BEGIN { exit !(v < 1.5) }'

# 4: kill -9 of the daemon while it drives the motor.
start_rig kill "$CFG" --rider hands-off
"$BIKESIMD" --config "$CFG" > "$WORK/kill.daemon.log" 2>&1 &
daemon=$!
wait_for_log "$WORK/kill.daemon.log" "ready: loop running" 600
sleep 1
kill -9 "$daemon"
wait "$daemon" 2> /dev/null
check "kill -9: the drive detects the lost heartbeat of bikesimd (node 127)" \
  wait_for_log "$WORK/kill.rig.log" "heartbeat of node 127 lost" 60
check "kill -9: the motor comes to rest unpowered" wait_for_log "$WORK/kill.rig.log" "motor at rest and unpowered" 60
stop_rig

# 5: the torque mode through CAN (9 m/s, where the static steer stiffness is positive: the bars oscillate hands-off).
TCFG=$WORK/torque.toml
sed -e 's/^speed_mps = 5.0/speed_mps = 9.0/' -e 's/^initial_state_deg = .*/initial_state_deg = [0.0, 1.5, 0.0, 0.0]/' \
  -e 's/^kalman_q = 1.0/haptic_law = "kinematic-torque"\nkalman_q = 1.0/' "$CFG" > "$TCFG"
# Hands-off, the static steer torque is an undamped spring on the bars, and the torque answers one to three SYNCs late,
# which feeds energy in: the emulated bars get the damping a rider's hands would give (read by bikesim-rig only).
cat >> "$TCFG" <<'TOML'
[rig.virtual.steering]
bearing_friction_Nms_per_rad = 1.0
TOML
start_rig torque "$TCFG" --rider hands-off
"$BIKESIMD" --config "$TCFG" > "$WORK/torque.daemon.log" 2>&1 &
daemon=$!
wait_for_log "$WORK/torque.daemon.log" "ready: loop running" 600
timeout 120 "$CTL" --ring /dev/shm/bikesim-vcan record "$WORK/torque.csv" --duration 3 --from-oldest --wait 30 > "$WORK/trecord.log" 2>&1
kill -TERM "$daemon"
wait "$daemon" 2> /dev/null
check "torque mode: the emulated drive runs mode 10" grep -q "mode of operation 10 (cyclic synchronous torque)" \
  "$WORK/torque.rig.log"
stop_rig
"$BIKESIM" model --json --config "$TCFG" --speeds 9:9:1 > "$WORK/model.json"
check "torque mode: T_delta = (K11 - K01 K10 / K00) delta_meas and the drive applies -T_delta" python3 - \
  "$WORK/torque.csv" "$WORK/model.json" <<'PY'
import csv, json, sys
rows = [r for r in csv.DictReader(open(sys.argv[1])) if float(r["state"]) == 3]  # RUNNING
if len(rows) < 200:
    sys.exit(f"only {len(rows)} RUNNING rows in {sys.argv[1]} (need 200)")
m = json.load(open(sys.argv[2])); g = m["g"]; v = 9.0
K = [[g * m["matrices"]["K0"][i][j] + v * v * m["matrices"]["K2"][i][j] for j in range(2)] for i in range(2)]
k = K[1][1] - K[0][1] * K[1][0] / K[0][0]
law = max(abs(float(r["T_delta_Nm"]) - k * float(r["delta_meas_rad"])) for r in rows)
# The torque actual answers a later SYNC than its command: one to three SYNCs at 100 Hz, more when the emulated guest
# stalls (its SYNCs come late and the emulated drive runs on the wall clock; on a loaded host without KVM it was six
# to ten, and a window of five failed the test). Each row's torque actual must be -T_delta of one of the 20 commands
# (0.2 s) before it, within 0.03 N m (three per-mille steps of the rated torque): short against the bars' period
# (about 0.7 s in this test), so a wrong sign or scale cannot match at the peaks.
LAGS = range(1, 21)
best = max(min(abs(float(rows[i]["motor_torque_Nm"]) + float(rows[i - lag]["T_delta_Nm"])) for lag in LAGS)
           for i in range(LAGS[-1], len(rows)))
moving = max(abs(float(r["T_delta_Nm"])) for r in rows)
motor = max(abs(float(r["motor_torque_Nm"])) for r in rows)
print(f"{len(rows)} RUNNING rows, law error {law:.2e} N m, motor vs -T_delta {best:.4f} N m, max |T_delta| {moving:.3f}, max |motor| {motor:.3f}")
sys.exit(0 if len(rows) > 200 and law < 1e-6 and best < 0.03 and moving > 0.05 and motor > 0.05 else 1)
PY

if [ "$failures" -ne 0 ]; then
  for f in "$WORK"/*.log; do echo "--- $f"; tail -n 30 "$f"; done
  echo "$failures check(s) failed"
  exit 1
fi
echo "all checks passed"
