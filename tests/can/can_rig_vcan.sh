#!/usr/bin/env bash
# CanRig (bikesim-can-master) against the rig emulator (bikesim-rig) as separate processes on a real vcan0, inside
# the QEMU guest of tests/vm (ctest vcan.can_rig_vcan):
#   boot + enable + 2 s of commands, recorded with candump -L and replayed through bikesim-can-decode;
#   the PV fallback; an SDO abort at boot; every fault injection -> FAULT, zero command, disable voltage within
#   disable_timeout_ms, and the emulated motor at rest and unpowered; kill -9 of the master -> the drive's heartbeat
#   consumer stops the motor on its own.
# Usage: can_rig_vcan.sh BIKESIM_RIG BIKESIM_CAN_MASTER BIKESIM_CAN_DECODE [WORK_DIR]
# Timing asserts are bounds of the protocol (timeouts), with slack for the software-emulated guest; the bounds are
# stated next to each check.
set -u
RIG=$1
MASTER=$2
DECODE=$3
WORK=${4:-$PWD}/can_rig_vcan.work
. "$(dirname "$0")/../support/checks.sh"
fresh_dir "$WORK"
CFG=$WORK/vcan.toml
# The guest runs under TCG on a shared build machine, where stalls of tens of ms are normal (vcan-vm.md): the
# protocol runs at 100 Hz here (10 ms per SYNC for the emulator to answer) with timeouts to match. The same code runs
# at 1 kHz in the in-process tests (test_can_rig_inprocess) and on a real bus.
cp "$(dirname "$0")/../support/vcan-rig-can.toml" "$CFG"
CYCLES=200                # 2 s at 100 Hz
FAULT_AT_MS=1000          # emulated time (SYNCs x 10 ms)
DISABLE_BOUND_MS=1500     # disable_timeout_ms + 1 s: processes in the guest stall for hundreds of ms on a loaded
                          # host; the tight bound (disable_timeout_ms) is asserted in virtual time by test_can_rig_inprocess
HB_DETECT_BOUND_MS=2000   # drive_heartbeat_consumer_timeout_ms + 1 s of guest jitter
STOP_BOUND_MS=2000        # from the heartbeat loss to the motor at rest (quick stop from 2 rad/s; sim timeout 0.5 s)

. "$(dirname "$0")/../support/rig_emulator.sh"
# ms timestamp of the first rig log line matching a pattern
log_ms() { grep -m1 "$2" "$1" | sed -E 's/^\[bikesim-rig +([0-9.]+) ms\].*/\1/'; }
less_than() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a != "" && a + 0 < b + 0) }'; }

# 1. boot, enable, $CYCLES cycles of a sine command; candump of the run; replay through the decoder.
start_rig normal "$CFG"
# -T: candump ends by itself after 2 s without frames, i.e. after it has drained its backlog (a signal would drop
# what it has not read yet: under TCG it can lag by seconds).
candump -L -r 8388608 -T 2000 vcan0 > "$WORK/normal.candump" &
dump=$!
sleep 0.2
"$MASTER" --can vcan0 --config "$CFG" --cycles $CYCLES --sine-amplitude-radps 1 --sine-hz 1 > "$WORK/normal.out" 2>&1
status=$?
stop_rig
for _ in $(seq 600); do
  kill -0 "$dump" 2> /dev/null || break
  sleep 0.1
done
kill -INT "$dump" 2> /dev/null
wait "$dump" 2> /dev/null
check "normal run exits 0 (status $status)" test "$status" -eq 0
check "normal run enabled the drive" grep -q "ENABLE ok" "$WORK/normal.out"
check "normal run reports the bus load" grep -q "^BUSLOAD frames_per_cycle=5.3" "$WORK/normal.out"
check "emulator reached Operation enabled" grep -q -- "-> Operation enabled" "$WORK/normal.rig.log"
check "normal run had no fault" bash -c "! grep -q '^FAULT' '$WORK/normal.out'"
check "the master disabled the drive at the end (quick stop, then switch on disabled)" \
  grep -q "Quick stop active -> Switch on disabled" "$WORK/normal.rig.log"
"$DECODE" --config "$CFG" --summary "$WORK/normal.candump" > "$WORK/normal.decoded"
check "candump log replays through the decoder without a malformed line" test $? -eq 0
syncs=$(awk '$1 == "SYNC" { print $2 }' "$WORK/normal.decoded")
check "decoded log has >= $CYCLES SYNCs (got ${syncs:-none})" test "${syncs:-0}" -ge "$CYCLES"
check "decoded log has the drive's TPDO1" grep -q "^TPDO1 drive" "$WORK/normal.decoded"
check "decoded log has SDO traffic" grep -q "^SDO master" "$WORK/normal.decoded"
check "canplayer accepts the log (replayed onto vcan0)" canplayer -I "$WORK/normal.candump" vcan0=vcan0 -g 0 -l 1

# 2. a drive without CSV: profile velocity.
start_rig pv "$CFG" --pv-only
"$MASTER" --can vcan0 --config "$CFG" --cycles 50 > "$WORK/pv.out" 2>&1
status=$?
stop_rig
check "PV-only drive runs in mode 3 (status $status)" grep -q "START ok mode=3" "$WORK/pv.out"
check "PV-only run exits 0" test "$status" -eq 0

# 3. an SDO abort at boot fails start() and names it.
start_rig sdoabort "$CFG" --fault "0 sdo-abort 0x6060 0x06090030"
"$MASTER" --can vcan0 --config "$CFG" --expect-start-failure > "$WORK/sdoabort.out" 2>&1
status=$?
stop_rig
check "SDO abort: start fails as expected (status $status)" test "$status" -eq 0
check "SDO abort: the error names index and abort" grep -q "0x6060:00.*0x06090030 Invalid value for parameter" "$WORK/sdoabort.out"
check "SDO abort: the motor was never powered" bash -c "! grep -q -- '-> Operation enabled' '$WORK/sdoabort.rig.log'"

# 4. every fault injection during a run.
i=0
T=$FAULT_AT_MS
for entry in "$T drop-tpdo 3000|no fresh PDO" "$T wrong-dlc 3000|no fresh PDO" "$T stop-sensor|sensor TPDO1" \
             "$T emcy 0x2310 0x03|EMCY from drive node 1: 0x2310 Continuous over-current" \
             "$T stall-heartbeat 5000|heartbeat of drive node 1 lost" "$T reboot|drive node 1 rebooted"; do
  fault=${entry%%|*}
  expected=${entry#*|}
  i=$((i + 1))
  name="fault$i"
  start_rig "$name" "$CFG" --fault "$fault"
  "$MASTER" --can vcan0 --config "$CFG" --cycles $CYCLES --rate-radps 1 --expect-fault > "$WORK/$name.out" 2>&1
  status=$?
  sleep 0.3
  stop_rig
  check "[$fault] master detects the fault and disables (status $status)" test "$status" -eq 0
  grep -m1 "^FAULT" "$WORK/$name.out" | sed "s/^/      /"
  check "[$fault] the fault names its cause ($expected)" grep -q "^FAULT.*$expected" "$WORK/$name.out"
  after=$(sed -nE 's/^DISABLED .*after_fault_ms=([0-9.]+).*/\1/p' "$WORK/$name.out")
  check "[$fault] disable voltage + zero target ${after:-?} ms after the fault (bound $DISABLE_BOUND_MS ms)" \
    less_than "${after:-}" "$DISABLE_BOUND_MS"
  check "[$fault] the emulated motor ends unpowered" grep -q "exit: .*motor unpowered" "$WORK/$name.rig.log"
done

# 5. kill -9 of the master: the drive's heartbeat consumer (0x1016) stops the motor by itself.
start_rig kill "$CFG"
"$MASTER" --can vcan0 --config "$CFG" --cycles 100000 --rate-radps 2 > "$WORK/kill.out" 2>&1 &
master=$!
wait_for_log "$WORK/kill.out" "ENABLE ok" 100
sleep 2
kill -9 "$master"
wait "$master" 2> /dev/null
sleep 4
stop_rig
check "kill -9: the master was running enabled" grep -q "ENABLE ok" "$WORK/kill.out"
check "kill -9: no fault before the kill" bash -c "! grep -q '^FAULT' '$WORK/kill.out'"
lost_after=$(sed -nE 's/.*heartbeat of node 127 lost: none for ([0-9.]+) ms.*/\1/p' "$WORK/kill.rig.log" | head -1)
check "kill -9: the drive detects the lost heartbeat after ${lost_after:-?} ms (bound $HB_DETECT_BOUND_MS ms)" \
  less_than "${lost_after:-}" "$HB_DETECT_BOUND_MS"
t_lost=$(log_ms "$WORK/kill.rig.log" "heartbeat of node 127 lost")
t_rest=$(awk '/heartbeat of node 127 lost/ { lost = 1 } lost && /motor at rest and unpowered/ { print; exit }' \
  "$WORK/kill.rig.log" | sed -E 's/^\[bikesim-rig +([0-9.]+) ms\].*/\1/')
stop_ms=$(awk -v a="$t_lost" -v b="$t_rest" 'BEGIN { if (a != "" && b != "") print b - a }')
check "kill -9: EMCY 0x8130 sent" grep -q "EMCY 0x8130" "$WORK/kill.rig.log"
check "kill -9: motor at rest and unpowered ${stop_ms:-?} ms after the loss (bound $STOP_BOUND_MS ms)" \
  less_than "${stop_ms:-}" "$STOP_BOUND_MS"
check "kill -9: the drive ends in Fault" grep -q "exit: .*drive Fault, motor unpowered" "$WORK/kill.rig.log"

if [ "$failures" -ne 0 ]; then
  echo "$failures check(s) failed; logs in $WORK"
  for f in "$WORK"/*.rig.log; do
    echo "--- $f (tail)"
    tail -n 15 "$f"
  done
  exit 1
fi
echo "all CAN rig checks passed"
