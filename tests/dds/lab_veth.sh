#!/usr/bin/env bash
# config/dds-lab.xml for real, between two hosts of the test's own making (issue 13): ctest starts this in a fresh
# network namespace with only lo (tests/support/netns-run), the "rig" host. It makes a second one, the
# "visualization PC" host, and joins the two by ONE veth pair with addresses on that pair only
# (10.77.0.1/30 rig, 10.77.0.2/30 visualization, nothing else reachable: no route, no other interface). bikesimd
# runs on the rig with the lab profile (bikesim_lab naming 10.77.0.1), bikesimctl pose on the visualization side
# with bikesim_lab_vis naming 10.77.0.2. Checks: poses arrive at the daemon's 120 Hz with none lost (cycle gaps),
# they really crossed the veth pair (its packet counters), and nothing was sent on lo in either namespace.
# Usage: lab_veth.sh BIKESIMD BIKESIMCTL SOURCE_DIR WORK_DIR
set -u
BIKESIMD=$(realpath "$1") CTL=$(realpath "$2") SRC=$(realpath "$3")
WORK=$4/lab_veth.work
rm -rf "$WORK"
mkdir -p "$WORK"
. "$SRC/tests/support/checks.sh"
. "$SRC/tests/support/daemon_config.sh"
DOMAIN=128
RIG_ADDR=10.77.0.1 VIS_ADDR=10.77.0.2
RING=/dev/shm/bikesim-lab-veth-test-$$

# Never on the host's own network: this must be a namespace of its own (netns-run made it).
if [ "$(readlink /proc/self/ns/net)" = "$(readlink /proc/1/ns/net)" ]; then
  echo "lab_veth.sh: refusing to run in the host's network namespace (run it through tests/support/netns-run)" >&2
  exit 2
fi
if [ "$(ip -o link show | grep -vc ': lo:')" -ne 0 ]; then
  echo "lab_veth.sh: this namespace has interfaces other than lo: $(ip -o link show | cut -d: -f2 | tr '\n' ' ')" >&2
  exit 2
fi
# The lab profile names interfaces: the loopback-only guard of netns-run would (rightly) refuse it.
unset BIKESIM_DDS_REQUIRE_LOOPBACK FASTRTPS_DEFAULT_PROFILES_FILE

pids=()
cleanup() {
  kill "${pids[@]}" 2>/dev/null
  wait 2>/dev/null
  rm -f "$RING"
}
trap cleanup EXIT

# The visualization host: a child network namespace held open by a sleeping process.
unshare -n sleep 3600 &
vis_holder=$!
pids+=($vis_holder)
for _ in $(seq 50); do [ "$(readlink /proc/$vis_holder/ns/net)" != "$(readlink /proc/self/ns/net)" ] && break; sleep 0.1; done
vis() { nsenter -t "$vis_holder" -n "$@"; }
check "the visualization namespace is another one" \
  test "$(readlink /proc/$vis_holder/ns/net)" != "$(readlink /proc/self/ns/net)"
ip link add veth-rig type veth peer name veth-vis netns "$vis_holder"
ip addr add "$RIG_ADDR/30" dev veth-rig
ip link set veth-rig up
vis ip link set lo up
vis ip addr add "$VIS_ADDR/30" dev veth-vis
vis ip link set veth-vis up
for _ in $(seq 50); do vis ping -c1 -W1 "$RIG_ADDR" > /dev/null 2>&1 && break; sleep 0.1; done
check "rig: only lo and veth-rig" test "$(ip -o link show | awk -F': ' '{print $2}' | sed 's/@.*//' | sort | tr '\n' ' ')" = "lo veth-rig "
check "visualization: only lo and veth-vis" \
  test "$(vis ip -o link show | awk -F': ' '{print $2}' | sed 's/@.*//' | sort | tr '\n' ' ')" = "lo veth-vis "
check "rig: addresses only 127.0.0.1 and $RIG_ADDR" \
  test "$(ip -o -4 addr show | awk '{print $4}' | sort | tr '\n' ' ')" = "$RIG_ADDR/30 127.0.0.1/8 "
check "rig: the only routes are the veth pair's /30 (nothing else reachable)" \
  test "$(ip -4 route show | awk '{print $1}' | tr '\n' ' ')" = "10.77.0.0/30 "
check "visualization: the only routes are the veth pair's /30" \
  test "$(vis ip -4 route show | awk '{print $1}' | tr '\n' ' ')" = "10.77.0.0/30 "

# The lab profile with the two addresses substituted on their marked lines (as config/dds-lab.xml documents).
sed -e "/RIG_ADDRESS -->/s/192\.168\.50\.10/$RIG_ADDR/" -e "/VIS_ADDRESS -->/s/192\.168\.50\.20/$VIS_ADDR/" \
  "$SRC/config/dds-lab.xml" > "$WORK/dds-lab.xml"
check "the profile names only the veth addresses" \
  test "$(grep -o '<address>[^<]*</address>' "$WORK/dds-lab.xml" | sort -u | tr '\n' ' ')" = \
  "<address>$RIG_ADDR</address> <address>$VIS_ADDR</address> "

{
  daemon_config "$RING" "$WORK/control.sock" true "$DOMAIN" "$WORK/dds-lab.xml"
  echo 'rig_id = "lab-rig"'
} > "$WORK/rig.toml"

# Packet counters over netlink (ip -s): /sys/class/net shows the namespace that mounted sysfs, not this one.
# counter DEV tx|rx
counter() {
  ip -j -s link show dev "$1" | python3 -c 'import json,sys; print(json.load(sys.stdin)[0]["stats64"][sys.argv[1]]["packets"])' "$2"
}
vis_counter() { vis bash -c "$(declare -f counter); counter $1 $2"; }
lo_tx0=$(counter lo tx) vis_lo_tx0=$(vis_counter lo tx)
veth_tx0=$(counter veth-rig tx) vis_rx0=$(vis_counter veth-vis rx)

"$BIKESIMD" --config "$WORK/rig.toml" > "$WORK/daemon.log" 2>&1 &
pids+=($!)
daemon=$!
for _ in $(seq 100); do "$CTL" --socket "$WORK/control.sock" status > /dev/null 2>&1 && break; sleep 0.1; done
check "the daemon publishes with the lab profile" grep -q "profile bikesim_lab (" "$WORK/daemon.log"

# 10 s of poses on the visualization host (the first samples wait for discovery over the link).
vis "$CTL" pose --domain "$DOMAIN" --dds-profile-file "$WORK/dds-lab.xml" --dds-profile bikesim_lab_vis \
  --allow-remote --rig lab-rig --count 1200 --json --timeout-s 30 > "$WORK/pose.json" 2> "$WORK/pose.err"
check "visualization: bikesimctl pose over the link, exit 0 ($(tail -1 "$WORK/pose.err"))" test $? -eq 0
summary=$(grep '"summary"' "$WORK/pose.json" | tail -1)
echo "summary: $summary"
field() { python3 -c 'import json,sys; print(json.loads(sys.argv[1])[sys.argv[2]])' "$summary" "$1"; }
check "visualization: 1200 live samples of lab-rig" test "$(field live)" -eq 1200
# None lost: every write() of the daemon's pose writer arrived (RTPS sequence numbers without a gap).
check "visualization: none lost in transport (writer sequence numbers without a gap)" \
  test "$(field lost_in_transport)" -eq 0
check "visualization: none out of order" test "$(field out_of_order)" -eq 0
# 120 Hz in the daemon's own time base: consecutive samples are 1000/120 = 8.3 loop cycles apart (median; a
# deadline the publisher itself skips on a loaded machine shows as one longer gap, not as a loss above).
python3 - "$WORK/pose.json" > "$WORK/gaps.txt" <<'PY'
import json, statistics, sys
poses = [json.loads(l) for l in open(sys.argv[1]) if '"type":"pose"' in l]
cycles = [p["cycle"] for p in poses]
seqs = [p["sequence_number"] for p in poses]
gaps = [b - a for a, b in zip(cycles, cycles[1:])]
seq_gaps = sum(b - a - 1 for a, b in zip(seqs, seqs[1:]))
print(statistics.median(gaps), seq_gaps, sum(1 for g in gaps if g > 9))
PY
read -r median_gap seq_gaps long_gaps < "$WORK/gaps.txt"
echo "cycle gap median $median_gap, sequence gaps $seq_gaps, cycle gaps above 9: $long_gaps (publisher's skipped deadlines)"
check "visualization: 120 Hz, median cycle gap $median_gap in [8, 9]" \
  python3 -c "import sys; sys.exit(0 if 8 <= $median_gap <= 9 else 1)"
check "visualization: sequence numbers of the 1200 samples without a gap ($seq_gaps)" test "$seq_gaps" -eq 0
"$CTL" --socket "$WORK/control.sock" status > "$WORK/status.txt" 2>&1
check "the daemon is still running" kill -0 "$daemon"
kill -TERM "$daemon"
wait "$daemon"
grep "poses and" "$WORK/daemon.log"

veth_tx=$(( $(counter veth-rig tx) - veth_tx0 )) vis_rx=$(( $(vis_counter veth-vis rx) - vis_rx0 ))
lo_tx=$(( $(counter lo tx) - lo_tx0 )) vis_lo_tx=$(( $(vis_counter lo tx) - vis_lo_tx0 ))
echo "packets: veth-rig tx $veth_tx, veth-vis rx $vis_rx, rig lo tx $lo_tx, visualization lo tx $vis_lo_tx"
check "the poses crossed the veth pair (veth-rig sent $veth_tx >= 1200 packets)" test "$veth_tx" -ge 1200
check "the visualization side received them on veth-vis ($vis_rx >= 1200)" test "$vis_rx" -ge 1200
check "rig: nothing sent on lo ($lo_tx packets)" test "$lo_tx" -eq 0
check "visualization: nothing sent on lo ($vis_lo_tx packets)" test "$vis_lo_tx" -eq 0
[ "$failures" -eq 0 ] && echo "PASS: lab_veth" || echo "FAIL: lab_veth ($failures)"
[ "$failures" -eq 0 ]
