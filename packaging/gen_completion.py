#!/usr/bin/env python3
"""Writes the bash completion of a bikesim executable from its own --help (and its subcommands' --help).

  gen_completion.py EXECUTABLE NAME OUT

Completes subcommands, the options of the program and of the chosen subcommand, the values of options that list
their choices ({a,b}), and file names for options and arguments that take a path (TEXT). Needs nothing from the
bash-completion package beyond bash's own `complete`/`compgen`. Run at build time by packaging/CMakeLists.txt.
"""
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cli_help  # noqa: E402


def words(options):
    return " ".join(n for o in options for n in o.names if n.startswith("-"))


def value_cases(programs):
    """case arms for the word before the cursor: choices, file names, or nothing for numbers."""
    seen, arms = set(), []
    for prog in programs:
        for o in prog.options:
            if not o.value:
                continue
            for n in o.names:
                if not n.startswith("-") or n in seen:
                    continue
                seen.add(n)
                if o.choices:
                    arms.append(f'    {n}) COMPREPLY=($(compgen -W "{" ".join(o.choices)}" -- "$cur")); return ;;')
                elif o.takes_file:
                    arms.append(f'    {n}) COMPREPLY=($(compgen -f -- "$cur")); return ;;')
                else:
                    arms.append(f"    {n}) return ;;")
    return arms


def script(prog):
    fn = "_" + re.sub(r"[^A-Za-z0-9_]", "_", prog.name)
    subs = [s[0] for s in prog.subcommands]
    sub_cases = [f'    {name}) opts="{words(sub.options)}"; files={int(bool(sub.positionals))} ;;'
                 for name, _, sub in prog.subcommands]
    all_programs = [prog] + [s[2] for s in prog.subcommands]
    lines = [
        f"# bash completion for {prog.name}, generated from `{prog.name} --help` by packaging/gen_completion.py.",
        f"{fn}() {{",
        '  local cur=${COMP_WORDS[COMP_CWORD]} prev=${COMP_WORDS[COMP_CWORD-1]}',
        '  local sub="" opts="" files=0 i',
        "  case $prev in",
        *value_cases(all_programs),
        "  esac",
    ]
    if subs:
        lines += [
            "  for ((i = 1; i < COMP_CWORD; i++)); do",
            "    case ${COMP_WORDS[i]} in",
            f'      {"|".join(subs)}) sub=${{COMP_WORDS[i]}}; break ;;',
            "    esac",
            "  done",
            "  case $sub in",
            f'    "") opts="{words(prog.options)} {" ".join(subs)}" ;;',
            *sub_cases,
            "  esac",
        ]
    else:
        lines.append(f'  opts="{words(prog.options)}"; files={int(bool(prog.positionals))}')
    lines += [
        '  if [[ $cur == -* || $files -eq 0 ]]; then',
        '    COMPREPLY=($(compgen -W "$opts" -- "$cur"))',
        "  else",
        '    COMPREPLY=($(compgen -f -- "$cur"))',
        "  fi",
        "}",
        f"complete -o filenames -F {fn} {prog.name}",
    ]
    return "\n".join(lines) + "\n"


def main():
    if len(sys.argv) != 4:
        raise SystemExit(__doc__)
    executable, name, out = sys.argv[1:]
    with open(out, "w", encoding="utf-8") as f:
        f.write(script(cli_help.read_program(executable, name)))


if __name__ == "__main__":
    main()
