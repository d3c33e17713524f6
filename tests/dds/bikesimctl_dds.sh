#!/usr/bin/env bash
# bikesimctl's DDS subcommands as a user runs them, against bikesim-dds-testpub in the same network namespace
# (run through tests/support/netns-run by ctest). Usage: bikesimctl_dds.sh BIKESIMCTL TESTPUB DOMAIN
set -euo pipefail
ctl="$1"; pub="$2"; domain="$3"
out="$(mktemp)"; trap 'kill "$pid" 2>/dev/null || true; wait "$pid" 2>/dev/null || true; rm -f "$out"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$pub" --domain "$domain" --fault-code 9 >/dev/null &
pid=$!

# pose --count N --json: N live pose lines with strictly increasing cycles, then a summary; exit 0.
"$ctl" --json pose --domain "$domain" --count 120 --timeout-s 10 >"$out" || fail "pose exited $?"
[ "$(grep -c '"type":"pose"' "$out")" = 120 ] || fail "expected 120 pose lines, got $(grep -c '"type":"pose"' "$out")"
grep -q '"type":"summary"' "$out" || fail "no summary line"
grep -q '"stale":true' "$out" && fail "a live stream was reported stale"
grep -o '"cycle":[0-9]*' "$out" | cut -d: -f2 | awk 'NR > 1 && $1 <= prev { exit 1 } { prev = $1 }' \
  || fail "cycles not strictly increasing"

# dds-status: the last status, with the publisher's fault code.
"$ctl" --json dds-status --domain "$domain" >"$out" || fail "dds-status exited $?"
grep -q '"fault_code":9' "$out" || fail "dds-status: $(cat "$out")"
grep -q '"state_name":"RUNNING"' "$out" || fail "dds-status: $(cat "$out")"

# status --dds, as on a host without the daemon's ring: the status from bikesim/status, never the ring.
"$ctl" --json --ring /nonexistent/state status --dds --domain "$domain" >"$out" || fail "status --dds exited $?"
grep -q '"fault_code":9' "$out" || fail "status --dds: $(cat "$out")"
grep -q '"state_name":"RUNNING"' "$out" || fail "status --dds: $(cat "$out")"

# Nobody on another domain: exit 3 (not running) after the timeout, with a message naming the topic.
set +e
"$ctl" pose --domain $((domain + 1)) --count 1 --timeout-s 0.5 >/dev/null 2>"$out"; rc=$?
set -e
[ "$rc" = 3 ] || fail "pose without publisher exited $rc, expected 3"
grep -q "bikesim/pose" "$out" || fail "no message naming the topic: $(cat "$out")"

# A profile that can leave the host is refused (the lab profile is parsed, never used).
set +e
"$ctl" pose --domain "$domain" --count 1 --dds-profile-file "$(dirname "$0")/../../config/dds-lab.xml" \
  --dds-profile bikesim_lab >/dev/null 2>"$out"; rc=$?
set -e
[ "$rc" = 1 ] || fail "lab profile: exit $rc, expected 1"
grep -q "192.168.50.10" "$out" || fail "lab profile refusal does not name the address: $(cat "$out")"
echo "bikesimctl DDS commands: ok"
