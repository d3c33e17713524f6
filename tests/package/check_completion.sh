#!/usr/bin/env bash
# The bash completions generated from --help (packaging/gen_completion.py) complete subcommands, options and choices.
#   check_completion.sh BUILD_DIR
set -u
. "$(dirname "$0")/../support/checks.sh"
dir=$1/bash-completion
complete_words() {  # complete_words PROGRAM WORD... : COMPREPLY for the last word
  bash -c '. "$1"; shift; COMP_WORDS=("$@"); COMP_CWORD=$(($# - 1)); fn=$(complete -p "$1" | sed "s/.*-F \([^ ]*\).*/\1/"); "$fn"; printf "%s\n" "${COMPREPLY[@]}"' \
    _ "$dir/$1" "$@"
}
for p in bikesimd bikesimctl bikesim bikesim-rig; do
  check "$p: a completion exists" test -s "$dir/$p"
done
out=$(complete_words bikesimctl bikesimctl st)
check "bikesimctl st<TAB> -> status, stats" test "$(sort <<<"$out" | tr '\n' ' ')" = "stats status "
check "bikesimctl record --<TAB> -> --duration" grep -qx -- "--duration" <<<"$(complete_words bikesimctl bikesimctl record --)"
check "bikesimctl --<TAB> -> --ring" grep -qx -- "--ring" <<<"$(complete_words bikesimctl bikesimctl --)"
check "bikesim sim<TAB> -> simulate" test "$(complete_words bikesim bikesim sim)" = simulate
check "bikesimd --con<TAB> -> --config" grep -qx -- "--config" <<<"$(complete_words bikesimd bikesimd --con)"
check "bikesim-rig --<TAB> -> --can" grep -qx -- "--can" <<<"$(complete_words bikesim-rig bikesim-rig --)"
((failures == 0))
