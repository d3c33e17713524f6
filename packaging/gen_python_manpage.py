#!/usr/bin/env python3
"""Writes the man page of bikesim-plot from its own argparse parser (python/bikesim/cli.py), so the page cannot
drift from the program; the Python counterpart of gen_manpage.py (which reads the --help of the CLI11 programs).

  gen_python_manpage.py PYTHON_DIR VERSION OUT [--date YYYY-MM-DD] [--see-also name(N) ...]
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from roff import esc, generator_args, page_head, para, preformatted, see_also, synopsis, write_page  # noqa: E402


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


def page(parser, version, date, see_also_pages):
    name = parser.prog
    summary = parser.description.removeprefix(name + ": ").rstrip(".")
    usage = parser.format_usage().split(":", 1)[1].split(None, 1)[1].strip()
    out = page_head(name, "1", version, date, summary) + synopsis(name, " ".join(usage.split()))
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
    return out + see_also(see_also_pages, name)


def main():
    a = generator_args(__doc__, ["python_dir", "version"])
    sys.path.insert(0, a.python_dir)
    os.environ.setdefault("MPLBACKEND", "Agg")
    from bikesim import cli  # noqa: E402
    write_page(a.out, page(cli._parser(), a.version, a.date, a.see_also))


if __name__ == "__main__":
    main()
