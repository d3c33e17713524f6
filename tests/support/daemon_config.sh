# Shared by the shell-script tests that start bikesimd. Source it: . "$SRC/tests/support/daemon_config.sh"
# `daemon_config RING SOCKET DDS_ENABLED DOMAIN PROFILE_FILE [RUN_LINE...]` prints the config of a daemon under test:
# best effort (require_rt = false, and no fault on the overruns of a loaded machine), its own ring and control
# socket, DDS enabled or not on DOMAIN with PROFILE_FILE (the tests' loopback profile config/dds-local.xml, or the
# lab test's own); RUN_LINEs, when given, are its [run] section. [dds] comes last, so that a caller may append more
# of its keys (rig_id).
daemon_config() {
  local ring=$1 socket=$2 dds_enabled=$3 domain=$4 profile=$5
  shift 5
  printf '%s\n' '[loop]' 'require_rt = false' 'max_consecutive_overruns = 100000'
  if [ $# -gt 0 ]; then printf '%s\n' '[run]' "$@"; fi
  cat <<TOML
[ipc]
ring_path = "$ring"
control_socket = "$socket"
[dds]
enabled = $dds_enabled
domain_id = $domain
profile_file = "$profile"
TOML
}
