#!/usr/bin/env python3
"""Writes the man page of bikesim-plot from its own argparse parser (python/bikesim/cli.py), so the page cannot
drift from the program; the Python counterpart of gen_manpage.py (which reads the --help of the CLI11 programs).

  gen_python_manpage.py PYTHON_DIR VERSION OUT [--date YYYY-MM-DD] [--see-also name(N) ...]
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from roff import esc, para, preformatted  # noqa: E402


def option_lines(action):
    if action.option_strings:
        names = ", ".join(f"\\fB{esc(n)}\\fR" for n in action.option_strings)
    else:
        names = f"\\fI{esc(action.metavar or action.dest)}\\fR"
    if action.option_strings and action.nargs != 0:
        metavar = action.metavar or action.dest.upper()
        metavar = " ".join(metavar) if isinstance(metavar, tuple) else metavar
        names += f" \\fI{esc(metavar)}\\fR"
    return [".TP", names, esc(action.help or "") or "\\&"]


def page(parser, version, date, see_also):
    name = parser.prog
    summary = parser.description.removeprefix(name + ": ").rstrip(".")
    usage = parser.format_usage().split(":", 1)[1].split(None, 1)[1].strip()
    out = [f'.TH "{esc(name.upper())}" "1" "{date}" "bikesim {version}" "User Commands"',
           ".SH NAME", f"{esc(name)} \\- {esc(summary)}",
           ".SH SYNOPSIS", f"\\fB{esc(name)}\\fR {esc(' '.join(usage.split()))}"]
    actions = [a for a in parser._actions if not isinstance(a, argparse._HelpAction)]
    positionals = [a for a in actions if not a.option_strings]
    if positionals:
        out.append(".SH ARGUMENTS")
        for a in positionals:
            out += option_lines(a)
    out.append(".SH OPTIONS")
    for a in [a for a in actions if a.option_strings]:
        out += option_lines(a)
    examples = [line for line in (parser.epilog or "").splitlines()[1:] if line.startswith("  ")]
    if examples:
        out += [".SH EXAMPLES"] + preformatted([line[2:] for line in examples])
    rest = [p for p in (parser.epilog or "").split("\n\n")[2:] if p.strip()]
    if rest:
        out += [".SH NOTES"]
        for p in rest:
            out += para(" ".join(p.split()))
    if see_also:
        out += [".SH SEE ALSO", ", ".join(f"\\fB{esc(s.split('(')[0])}\\fR({s.split('(')[1]}" for s in see_also)]
    return "\n".join(out) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("python_dir")
    ap.add_argument("version")
    ap.add_argument("out")
    ap.add_argument("--date", default="")
    ap.add_argument("--see-also", nargs="*", default=[])
    a = ap.parse_args()
    sys.path.insert(0, a.python_dir)
    os.environ.setdefault("MPLBACKEND", "Agg")
    from bikesim import cli  # noqa: E402
    with open(a.out, "w", encoding="utf-8") as f:
        f.write(page(cli._parser(), a.version, a.date, [s for s in a.see_also if not s.startswith("bikesim-plot(")]))


if __name__ == "__main__":
    main()
