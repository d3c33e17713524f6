#!/usr/bin/env bash
# --version's git part (cmake/write_build_info.cmake, run on every build): a clean checkout gives its commit, a
# tracked file changed gives "dirty", a tree without git gives "unknown".
#   check_version_dirty.sh SOURCE_DIR CMAKE
set -u
. "$(dirname "$0")/../support/checks.sh"
src=$1 cmake=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
info() { "$cmake" -DSOURCE_DIR="$1" -DOUTPUT="$tmp/out.cpp" -DVERSION=9.9.9 -DBUILD_TYPE=Release \
           -DFASTDDS_VERSION=x -DEIGEN_VERSION=y -P "$src/cmake/write_build_info.cmake" && cat "$tmp/out.cpp"; }
git -c safe.directory='*' clone -q --shared "$src" "$tmp/clone"
commit=$(git -C "$tmp/clone" rev-parse --short=12 HEAD)
out=$(info "$tmp/clone")
check "clean checkout: commit $commit, not dirty" grep -q "\"$commit\", false" <<<"$out"
echo "changed" >>"$tmp/clone/README.md"
out=$(info "$tmp/clone")
check "a changed tracked file: dirty" grep -q "\"$commit\", true" <<<"$out"
mkdir "$tmp/nogit" && cp "$src/README.md" "$tmp/nogit/"
out=$(GIT_CEILING_DIRECTORIES=$tmp info "$tmp/nogit")
check "no git checkout: commit unknown" grep -q '"unknown", false' <<<"$out"
((failures == 0))
