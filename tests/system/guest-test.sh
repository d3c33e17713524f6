#!/bin/bash
# Runs inside the systemd-nspawn container (tests/system/run-nspawn), as root, with systemd as PID 1 and no network.
# Does what README "Install on a rig" tells a technician, on the virtual rig, and checks each step:
# package install from a clean rootfs, unit start at READY, bikesimctl for group members only, real-time under the
# unit's limits, the watchdog, a clean stop, the journal, dpkg remove/purge/upgrade with an edited conffile.
set -u
cd "$(dirname "$0")"
. ./checks.sh
export DEBIAN_FRONTEND=noninteractive
deb=${BIKESIM_DEB:?}
t0=$(date +%s)
step() { echo "--- $* (t=$(($(date +%s) - t0)) s)"; }
contains() { grep -qE -- "$2" <<<"$1"; }
unit_prop() { systemctl show -p "$1" --value bikesimd; }
wait_for() {  # wait_for SECONDS CMD...: until CMD succeeds
  local end=$(($(date +%s) + $1)); shift
  until "$@"; do (($(date +%s) < end)) || return 1; sleep 0.2; done
}

step "install the package into a clean rootfs"
check "clean rootfs: libfastrtps2.9 not installed yet" bash -c '! dpkg -s libfastrtps2.9 >/dev/null 2>&1'
apt-get update -q >/dev/null 2>&1
apt_out=$(apt-get install -y --no-install-recommends "$deb" 2>&1)
check "apt-get install ./bikesim_*.deb succeeds" test $? -eq 0
echo "$apt_out" | sed -n '/NEW packages/,/upgraded/p'
check "apt-get check: every dependency of the installed packages is satisfied" apt-get check -q
for lib in libfastrtps2.9 libfastcdr1 libtomlplusplus3 libfmt9; do
  check "apt pulled $lib from the archive" contains "$apt_out" "Setting up $lib"
done
check "user bikesim exists (sysusers.d)" getent passwd bikesim
check "group bikesim exists (sysusers.d)" getent group bikesim
check "/run/bikesim is 0750 bikesim:bikesim (tmpfiles.d)" test "$(stat -c '%a %U %G' /run/bikesim)" = "750 bikesim bikesim"
check "conffiles registered" contains "$(dpkg-query -W -f='${Conffiles}' bikesim)" "/etc/bikesim/rig.toml"
for page in man8/bikesimd.8 man1/bikesimctl.1 man1/bikesim.1 man1/bikesim-rig.1 man5/bikesim.toml.5; do
  check "man page $page" test -s "/usr/share/man/$page.gz"
done
for c in bikesimctl bikesim bikesim-rig; do
  check "bash completion of $c" test -s "/usr/share/bash-completion/completions/$c"
done
version=$(bikesimd --version)
echo "$version"
check "bikesimd --version: version" contains "$version" "^bikesimd [0-9]+\.[0-9]+\.[0-9]+$"
check "bikesimd --version: git commit" contains "$version" "^git [0-9a-f]+"
check "bikesimd --version: build type" contains "$version" "^build type [A-Za-z]+"
check "bikesimd --version: Fast DDS and Eigen" contains "$version" "^Fast DDS [0-9.]+, Eigen [0-9.]+$"

step "a missing configuration: the unit fails and names the file"
mv /etc/bikesim/rig.toml /etc/bikesim/rig.toml.away
systemctl start bikesimd 2>/dev/null
check "systemctl start fails without /etc/bikesim/rig.toml" test $? -ne 0
status=$(systemctl status --no-pager -l bikesimd 2>&1)
echo "$status" | tail -n 4
check "systemctl status names the missing file" contains "$status" "/etc/bikesim/rig.toml"
sleep 6
check "no restart loop (RestartPreventExitStatus)" test "$(unit_prop NRestarts)" = 0
check "unit is failed" systemctl is-failed --quiet bikesimd
systemctl reset-failed bikesimd
mv /etc/bikesim/rig.toml.away /etc/bikesim/rig.toml

step "the virtual rig in /etc/bikesim/rig.toml (an edited conffile)"
sed -e 's/^require_rt = false.*/require_rt = true/' /etc/bikesim/virtual.toml >/etc/bikesim/rig.toml
echo "# edited by the system test" >>/etc/bikesim/rig.toml
priority=$(sed -n 's/^priority = \([0-9]*\).*/\1/p' /etc/bikesim/rig.toml)
check "bikesimd --check-config accepts it" bikesimd --config /etc/bikesim/rig.toml --check-config

# The unit asks for LimitMEMLOCK=infinity and LimitRTPRIO=95 and no capabilities, which is all a real machine's init
# needs. An init whose own hard limits are lower can only grant them with CAP_SYS_RESOURCE; on a host whose root lacks
# that capability (the CI machine's sandbox: hard memlock 8 MiB, RT priority 0) neither nspawn's --rlimit nor the
# container's systemd can raise them. There, and only there, a test drop-in grants CAP_IPC_LOCK and CAP_SYS_NICE
# instead, and the checks below say which path ran.
limits_from_unit=1
if [[ $(awk '/^Max locked memory/ {print $5}' /proc/1/limits) != unlimited ]]; then
  limits_from_unit=0
  echo "NOTE: this init's hard RLIMIT_MEMLOCK is $(awk '/^Max locked memory/ {print $5}' /proc/1/limits) bytes and it" \
    "lacks CAP_SYS_RESOURCE: LimitMEMLOCK=/LimitRTPRIO= cannot take effect here; granting CAP_IPC_LOCK CAP_SYS_NICE"
  mkdir -p /etc/systemd/system/bikesimd.service.d
  printf '[Service]\nCapabilityBoundingSet=CAP_IPC_LOCK CAP_SYS_NICE\nAmbientCapabilities=CAP_IPC_LOCK CAP_SYS_NICE\n' \
    >/etc/systemd/system/bikesimd.service.d/50-systemtest-no-sys-resource.conf
  systemctl daemon-reload
fi

step "systemctl start returns at READY"
systemctl start bikesimd
start_rc=$?
check "systemctl start bikesimd" test $start_rc -eq 0
((start_rc == 0)) || journalctl -u bikesimd -n 25 -o cat --no-pager
check "active (running) as soon as start returned" test "$(unit_prop SubState)" = running
check "STATUS= set with READY=1 before start returned" contains "$(unit_prop StatusText)" "^(running|RUNNING)"
status=$(systemctl status --no-pager bikesimd 2>&1)
echo "$status" | sed -n '1,6p'
check "systemctl status shows the STATUS text" contains "$status" 'Status: "'

step "bikesimctl: members of group bikesim only"
useradd -m -G bikesim alice
useradd -m bob
out=$(runuser -u alice -- bikesimctl status 2>&1)
check "group member: bikesimctl status exits 0" test $? -eq 0
echo "$out" | head -n 3
check "group member: state RUNNING with no flags" contains "$out" "RUNNING"
out=$(runuser -u bob -- bikesimctl status 2>&1)
rc=$?
echo "$out"
check "non-member: status refused (exit $rc)" test $rc -ne 0
check "non-member: the message names group bikesim" contains "$out" "group bikesim"
out=$(runuser -u bob -- bikesimctl pause 2>&1)
rc=$?
echo "$out"
check "non-member: pause refused (exit $rc)" test $rc -ne 0
check "non-member: the socket refusal names group bikesim" contains "$out" "group bikesim"
check "the daemon is still RUNNING (nothing was applied)" contains "$(runuser -u alice -- bikesimctl status)" "RUNNING"

step "real time under the unit's limits, no capabilities"
pid=$(unit_prop MainPID)
fifo=""
for task in /proc/"$pid"/task/*; do
  line=$(chrt -p "${task##*/}" 2>/dev/null | tr '\n' ' ')
  contains "$line" "SCHED_FIFO" && fifo+="${task##*/}:$(chrt -p "${task##*/}" | sed -n 's/.*priority: //p') "
done
echo "SCHED_FIFO threads: $fifo"
check "exactly one SCHED_FIFO thread" test "$(wc -w <<<"$fifo")" -eq 1
check "it runs at loop.priority = $priority" test "${fifo#*:}" = "$priority "
check "the unit asks for LimitRTPRIO=95" test "$(unit_prop LimitRTPRIO)" = 95
check "the unit asks for LimitMEMLOCK=infinity" test "$(unit_prop LimitMEMLOCK)" = infinity
cap_eff=$(awk '/^CapEff/ {print $2}' /proc/"$pid"/status)
if ((limits_from_unit)); then
  check "no effective capabilities" test "$cap_eff" = 0000000000000000
  check "LimitRTPRIO=95 in effect" contains "$(grep 'Max realtime priority' /proc/"$pid"/limits)" " 95 +95 "
  check "LimitMEMLOCK=infinity in effect" contains "$(grep 'Max locked memory' /proc/"$pid"/limits)" "unlimited +unlimited"
else
  # CAP_IPC_LOCK (bit 14) and CAP_SYS_NICE (bit 23) from the test drop-in, nothing else.
  check "only CAP_IPC_LOCK and CAP_SYS_NICE (init without CAP_SYS_RESOURCE)" test "$cap_eff" = 0000000000804000
fi
check "memory locked (VmLck > 0)" test "$(awk '/^VmLck/ {print $2}' /proc/"$pid"/status)" -gt 0
check "runs as user bikesim" test "$(stat -c %U /proc/"$pid")" = bikesim

step "a second daemon on the same ring refuses"
# Outside the unit user bikesim has no memlock/RT limits: best effort (require_rt = false), same ring and socket.
sed 's/^require_rt = true/require_rt = false/' /etc/bikesim/rig.toml >/etc/bikesim/second.toml
out=$(runuser -u bikesim -- bikesimd --config /etc/bikesim/second.toml --duration 1 2>&1)
rc=$?
rm -f /etc/bikesim/second.toml
echo "$out" | tail -n 2
check "second daemon exits non-zero (exit $rc)" test $rc -ne 0
check "its message names the ring and the running daemon" contains "$out" "/run/bikesim/state.*$pid|$pid.*/run/bikesim/state"
check "the first daemon is still RUNNING" contains "$(runuser -u alice -- bikesimctl status)" "RUNNING"

step "SIGSTOP: the watchdog stops and restarts it"
if ((pid > 0)); then
  cursor=$(journalctl --show-cursor -n 0 -q | sed -n 's/^-- cursor: //p')
  kill -STOP "$pid"
  new_pid_running() { local p; p=$(unit_prop MainPID); [[ $p != 0 && $p != "$pid" && $(unit_prop SubState) == running ]]; }
  check "restarted within 30 s" wait_for 30 new_pid_running
  journal=$(journalctl -u bikesimd --after-cursor="$cursor" -o cat --no-pager)
  echo "$journal" | grep -E "atchdog|drive disabled|Scheduled restart|ready" | head -n 8
  check "journal: systemd says the watchdog fired" contains "$journal" "Watchdog timeout|Failed with result 'watchdog'"
  check "journal: the stopped daemon ran its drive-disable path" contains "$journal" "motor stopped, drive disabled"
  check "journal: systemd scheduled a restart" contains "$journal" "Scheduled restart job"
  check "restart counter >= 1" test "$(unit_prop NRestarts)" -ge 1
  check "the restarted daemon is RUNNING" wait_for 10 bash -c 'runuser -u alice -- bikesimctl status | grep -q RUNNING'
else
  bad "SIGSTOP: no running daemon to stop (MainPID 0)"
fi

step "journal priorities"
json=$(journalctl -u bikesimd _COMM=bikesimd -o json --no-pager)
check "info lines carry PRIORITY 6" contains "$json" '"PRIORITY":"6".*"MESSAGE":"ready: loop running|"MESSAGE":"ready: loop running[^}]*"PRIORITY":"6"'
check "no own time stamp in journal messages" bash -c '! journalctl -u bikesimd _COMM=bikesimd -o cat | grep -qE "^[0-9]{4}-[0-9]{2}-[0-9]{2} "'
check "no '<info>'-style prefixes left" bash -c '! journalctl -u bikesimd -o cat | grep -qE "^<[a-z]+>"'
errors=$(journalctl -u bikesimd -p err -o cat --no-pager)
echo "journalctl -u bikesimd -p err:"; echo "$errors" | sed 's/^/  /'
check "-p err has the watchdog error" contains "$errors" "atchdog"
check "-p err has no info lines" bash -c '! grep -qE "ready: loop running|motor stopped, drive disabled|state ring /run" <<<"$1"' _ "$errors"

step "systemctl stop"
cursor=$(journalctl --show-cursor -n 0 -q | sed -n 's/^-- cursor: //p')
check "systemctl stop bikesimd" systemctl stop bikesimd
check "main process exited 0" test "$(unit_prop ExecMainStatus)" = 0
check "journal: drive disabled" contains "$(journalctl -u bikesimd --after-cursor="$cursor" -o cat)" "drive disabled"
out=$(runuser -u alice -- bikesimctl status 2>&1)
check "bikesimctl says not running (exit 3)" test $? -eq 3

step "dpkg: upgrade over itself, remove, purge"
dpkg -i "$deb" </dev/null >/dev/null 2>&1
check "upgrade over itself succeeds" test $? -eq 0
check "upgrade kept the edited /etc/bikesim/rig.toml" grep -q "edited by the system test" /etc/bikesim/rig.toml
dpkg -r bikesim >/dev/null 2>&1
check "dpkg -r succeeds" test $? -eq 0
check "dpkg -r removed the daemon" test ! -e /usr/sbin/bikesimd
check "dpkg -r kept the edited conffile" grep -q "edited by the system test" /etc/bikesim/rig.toml
check "dpkg -r kept the other conffiles" test -f /etc/bikesim/dds-local.xml
dpkg -P bikesim >/dev/null 2>&1
check "dpkg -P succeeds" test $? -eq 0
check "dpkg -P removed the conffiles" test ! -e /etc/bikesim/rig.toml -a ! -e /etc/bikesim/dds-local.xml

step "done: $failures failed check(s)"
((failures == 0))
