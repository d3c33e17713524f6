#!/usr/bin/env bash
# The man pages generated at build time (packaging/gen_manpage.py) hold every option and subcommand that the
# programs' --help prints, and groff renders them without a warning.
#   check_manpages.sh BUILD_DIR
set -u
. "$(dirname "$0")/../support/checks.sh"
build=$1
export LC_ALL=C.UTF-8 MANWIDTH=200
render() { man --warnings -l "$1" 2>"$tmp/warnings" | col -b; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
options_of() { "$@" --help | grep -oE '^  (-[A-Za-z],)?--[a-z][a-z0-9-]*' | grep -oE -- '--[a-z][a-z0-9-]*'; }
subcommands_of() { "$@" --help | sed -n '/^Subcommands:/,/^$/p' | grep -oE '^  [a-z][a-z-]*' | tr -d ' '; }
for page in "$build"/man/man[18]/*.[18]; do
  name=$(basename "$page"); name=${name%.*}
  prog=$build/programs/$name
  text=$(render "$page")
  check "$name: groff renders it without warnings" test ! -s "$tmp/warnings"
  check "$name: the page carries the program's version" grep -qF "$("$prog" --version | head -n1 | awk '{print $2}')" <<<"$text"
  for opt in $(options_of "$prog"); do
    check "$name: $opt in the page" grep -qF -- "$opt" <<<"$text"
  done
  for sub in $(subcommands_of "$prog"); do
    check "$name: subcommand $sub in the page" grep -qE -- "^ +$name $sub\b" <<<"$text"
    for opt in $(options_of "$prog" "$sub"); do
      check "$name $sub: $opt in the page" grep -qF -- "$opt" <<<"$text"
    done
  done
done
config=$build/man/man5/bikesim.toml.5
text=$(render "$config")
check "bikesim.toml(5): groff renders it without warnings" test ! -s "$tmp/warnings"
for key in rate_hz require_rt ring_path control_socket profile_file drive_node_id; do
  check "bikesim.toml(5): key $key documented" grep -qF "$key" <<<"$text"
done
((failures == 0))
