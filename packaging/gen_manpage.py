#!/usr/bin/env python3
"""Writes the man page of a bikesim executable from its own --help and --version (help2man-like).

  gen_manpage.py EXECUTABLE NAME SECTION OUT [--date YYYY-MM-DD] [--see-also name(N) ...]

Every option, subcommand and paragraph of the page comes from the program's --help text (and that of each
subcommand), so the page cannot drift from the program. Run at build time by packaging/CMakeLists.txt.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cli_help  # noqa: E402
from roff import esc, generator_args, page_head, para, preformatted, see_also, synopsis, write_page  # noqa: E402


def options_block(options):
    out = []
    for o in options:
        names = ", ".join(f"\\fB{esc(n)}\\fR" for n in o.names)
        value = f" \\fI{esc(o.value)}\\fR" if o.value else ""
        out.append(".TP")
        out.append(names + value)
        out.append(esc(o.help) if o.help else "\\&")
    return out


def description_block(paragraphs):
    out = []
    for p in paragraphs:
        if all(line.startswith("  ") for line in p[1:]) and len(p) > 1 and p[0].rstrip().endswith(":"):
            out.append(".PP")
            out.append(esc(p[0].strip()))
            out += preformatted([line[2:] for line in p[1:]])
        elif all(line.startswith("  ") for line in p):
            out += preformatted([line[2:] for line in p])
        else:
            out += para(" ".join(line.strip() for line in p))
    return out


def usage_args(prog):
    """The usage line without the program (and subcommand) name: '[OPTIONS] SUBCOMMAND'."""
    words = prog.usage.split()
    for w in prog.name.split():
        if words and words[0] == w:
            words.pop(0)
    return " ".join(words)


def page(prog, section, version, date, see_also_pages):
    out = page_head(prog.name, section, version, date, prog.summary) + synopsis(prog.name, usage_args(prog))
    if prog.description:
        out += [".SH DESCRIPTION"] + description_block(prog.description)
    if prog.positionals:
        out += [".SH ARGUMENTS"] + options_block(prog.positionals)
    out += [".SH OPTIONS"] + options_block(prog.options)
    if prog.subcommands:
        out.append(".SH COMMANDS")
        for name, help_text, sub in prog.subcommands:
            out += [".SS", f"\\fB{esc(prog.name)} {esc(name)}\\fR {esc(usage_args(sub))}"]
            out += para(help_text)
            if sub.description:
                out += description_block(sub.description)
            args = sub.positionals + [o for o in sub.options if o.names != ["-h", "--help"]]
            if args:
                out += [".RS"] + options_block(args) + [".RE"]
    if prog.footer:
        out += [".SH NOTES"] + description_block(prog.footer)
    return out + see_also(see_also_pages, prog.name)


def main():
    a = generator_args(__doc__, ["executable", "name", "section"])
    prog = cli_help.read_program(a.executable, a.name)
    version = cli_help.read_version(a.executable)
    write_page(a.out, page(prog, a.section, version, a.date, a.see_also))


if __name__ == "__main__":
    main()
