#!/usr/bin/env bash
# Runs bikesim-rig and the SYNC -> TPDO round-trip benchmark on vcan0 inside the QEMU guest (tests/vm/run-in-vm).
#   bench/can/run-sync-roundtrip.sh BUILD_DIR [CYCLES]
set -eu
BUILD=$(cd "$1" && pwd)
CYCLES=${2:-3000}
SRC=$(cd "$(dirname "$0")/../.." && pwd)
exec "$SRC/tests/vm/run-in-vm" --timeout 240 --rw "$BUILD" -- bash -c "
  '$BUILD/tools/bikesim-rig/bikesim-rig' --can vcan0 2> /tmp/rig.log & rig=\$!
  sleep 0.5
  '$BUILD/bench/can/bikesim-can-sync-roundtrip' --can vcan0 --cycles $CYCLES; s=\$?
  kill \$rig; exit \$s"
