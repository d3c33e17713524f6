#!/usr/bin/env bash
# bikesimd on the virtual rig + bikesim-bridge --source ring, in ONE network namespace with only lo (ctest runs this
# through tests/support/netns-run), and Node clients against it:
#   protocol: @foxglove/ws-protocol's client checks every channel's messages against its schema; then bad input
#             (web/test/bad_input.mjs); then the same conformance check again: the bridge stayed up.
#   browser:  Debian's chromium via puppeteer-core (web/test/browser.mjs): HUD, roll +-20 deg on pixels,
#             screenshots, replay of tests/reference/fig3a-rig-log.csv.
# Usage: bridge_e2e.sh protocol|browser BIKESIMD BIKESIMCTL BRIDGE SOURCE_DIR WORK_DIR WEB_ROOT
set -u
PART=$1 BIKESIMD=$(realpath "$2") CTL=$(realpath "$3") BRIDGE=$(realpath "$4") SRC=$(realpath "$5") WEB_ROOT=$7
WORK=$6/bridge_e2e_$PART.work
rm -rf "$WORK"
mkdir -p "$WORK"
. "$SRC/tests/support/checks.sh"
. "$SRC/tests/support/daemon_config.sh"
RING=/dev/shm/bikesim-bridge-test-$$
DOMAIN=$([ "$PART" = protocol ] && echo 140 || echo 141)
daemon_config "$RING" "$WORK/control.sock" true "$DOMAIN" "$SRC/config/dds-local.xml" \
  'autostart = false   # the browser part holds the bicycle at a roll: reset --x0-deg then stays in READY' \
  > "$WORK/daemon.toml"
cleanup() {
  kill "$bridge" "$daemon" 2>/dev/null
  wait 2>/dev/null
  rm -f "$RING"
}
trap cleanup EXIT

if [ "$PART" = protocol ]; then
  # Small TCP buffers (this namespace only), so that a client that stops reading fills them within a second.
  sysctl -qw net.ipv4.tcp_wmem="4096 16384 65536" net.ipv4.tcp_rmem="4096 16384 65536"
fi
"$BIKESIMD" --config "$WORK/daemon.toml" > "$WORK/daemon.log" 2>&1 &
daemon=$!
# The protocol part's stuck client is closed after 3 s; the browser part tolerates a page that a loaded machine
# renders at 1 frame per second.
stall=$([ "$PART" = protocol ] && echo 3 || echo 300)
"$BRIDGE" --source ring --ring "$RING" --rig-id test-rig --stall-timeout-s "$stall" --client-queue 256 \
  --web-root "$WEB_ROOT" > "$WORK/bridge.out" 2> "$WORK/bridge.err" &
bridge=$!
for _ in $(seq 100); do grep -q "viewer http" "$WORK/bridge.out" 2>/dev/null && break; sleep 0.1; done
check "the bridge listens on 127.0.0.1:8765" grep -q "viewer http://127.0.0.1:8765/" "$WORK/bridge.out"
for _ in $(seq 100); do [ -e "$RING" ] && break; sleep 0.1; done
sleep 1
"$CTL" --socket "$WORK/control.sock" resume > /dev/null
cd "$SRC/web"
if [ "$PART" = protocol ]; then
  node test/conformance.mjs ws://127.0.0.1:8765 3 > "$WORK/conformance1.txt" 2>&1
  check "conformance: @foxglove/ws-protocol client, every channel vs its schema" test $? -eq 0
  cat "$WORK/conformance1.txt"
  node test/bad_input.mjs 8765 > "$WORK/bad_input.txt" 2>&1
  check "bad input: status messages or closed, as each case asks" test $? -eq 0
  cat "$WORK/bad_input.txt"
  check "the bridge is still running" kill -0 "$bridge"
  node test/conformance.mjs ws://127.0.0.1:8765 2 > "$WORK/conformance2.txt" 2>&1
  check "conformance again after the bad input" test $? -eq 0
else
  node test/browser.mjs http://127.0.0.1:8765/ "$CTL" "$WORK/control.sock" "$WORK/shots" \
    "$SRC/tests/reference/fig3a-rig-log.csv" > "$WORK/browser.txt" 2>&1
  check "browser: HUD, roll +-20 on pixels, camera switch, replay to the last row, no console errors" test $? -eq 0
  cat "$WORK/browser.txt"
fi
check "the daemon is still running" kill -0 "$daemon"
echo "bridge stderr:"; tail -5 "$WORK/bridge.err"
[ "$failures" -eq 0 ] && echo "PASS: bridge_e2e $PART" || echo "FAIL: bridge_e2e $PART ($failures)"
[ "$failures" -eq 0 ]
