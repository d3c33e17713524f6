#!/usr/bin/env bash
# lintian on the package reports no errors; the warnings it leaves are listed and explained in README
# ("Install on a rig", lintian). Every tag lintian prints must be one the README explains.
#   lintian.sh DEB
set -u
here=$(cd "$(dirname "$0")" && pwd)
. "$here/../support/checks.sh"
command -v lintian >/dev/null || { echo "lintian missing: install it (tools/bootstrap does)"; exit 1; }
out=$(lintian --no-tag-display-limit --info "$1" 2>&1)
echo "$out"
check "no lintian errors" bash -c '! grep -q "^E: " <<<"$1"' _ "$out"
readme=$here/../../README.md
for tag in $(grep -E '^[WI]: ' <<<"$out" | awk '{print $3}' | sort -u); do
  check "lintian tag $tag is explained in README" grep -q -- "\`$tag\`" "$readme"
done
((failures == 0))
