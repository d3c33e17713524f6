#!/usr/bin/env python3
"""Writes bikesim.toml(5) from docs/configuration.md, the one description of every configuration key.

  gen_config_manpage.py CONFIGURATION_MD VERSION OUT [--date YYYY-MM-DD] [--see-also name(N) ...]

Understands the Markdown that page uses: headings, paragraphs, bullet lists (two levels), fenced code blocks and
tables (each row becomes a tagged paragraph: the first cell is the tag). Run at build time by packaging/CMakeLists.txt.
"""
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from roff import esc, generator_args, page_head, preformatted, see_also, write_page  # noqa: E402


def inline(text):
    text = esc(text.replace("\\|", "|"))
    text = re.sub(r"\[`([^`]+)`\]\([^)]*\)", r"`\1`", text)
    text = re.sub(r"\[([^\]]+)\]\([^)]*\)", r"\1", text)
    text = re.sub(r"`([^`]+)`", r"\\fB\1\\fR", text)
    text = re.sub(r"\*\*([^*]+)\*\*", r"\\fB\1\\fR", text)
    text = re.sub(r"(?<![\w*])\*([^*\s][^*]*)\*(?![\w*])", r"\\fI\1\\fR", text)
    return text


def cells(row):
    row = row.strip().strip("|")
    return [c.strip() for c in re.split(r"(?<!\\)\|", row)]


def table(rows):
    header = cells(rows[0])
    out = []
    for row in rows[2:]:
        c = cells(row)
        out += [".TP", inline(c[0])]
        middle = [f"{h}: {v}" for h, v in zip(header[1:-1], c[1:-1]) if v and v != "–"]
        if middle:
            out += [inline("; ".join(middle) + "."), ".br"]
        out.append(inline(c[-1]))
    return out


def blocks(lines):
    """Yields (kind, lines) blocks: heading, code, table, list, para, rule."""
    i = 0
    while i < len(lines):
        line = lines[i]
        if not line.strip():
            i += 1
        elif line.startswith("```"):
            j = i + 1
            while j < len(lines) and not lines[j].startswith("```"):
                j += 1
            yield "code", lines[i + 1:j]
            i = j + 1
        elif line.startswith("#"):
            yield "heading", [line]
            i += 1
        elif line.strip() == "---":
            i += 1
        else:
            j = i
            while j < len(lines) and lines[j].strip() and not lines[j].startswith(("#", "```")):
                j += 1
            is_list = line.startswith(" ") or any(re.match(r"^\s*- ", l) for l in lines[i:j])
            kind = "table" if line.startswith("|") else "list" if is_list else "para"
            yield kind, lines[i:j]
            i = j


def list_items(lines):
    items = []  # (level, text, bullet); indented text before the first bullet continues the previous item
    for line in lines:
        m = re.match(r"^(\s*)- (.*)$", line)
        if m:
            items.append([1 if len(m.group(1)) >= 2 else 0, m.group(2), True])
        elif items:
            items[-1][1] += " " + line.strip()
        else:
            items.append([0, line.strip(), False])
    out, level = [], 0
    for lvl, text, bullet in items:
        if lvl > level:
            out.append(".RS 2")
        elif lvl < level:
            out.append(".RE")
        level = lvl
        out += [".IP \\(bu 2" if bullet else '.IP "" 2', inline(text)]
    if level:
        out.append(".RE")
    return out


def convert(markdown):
    out = []
    for kind, lines in blocks(markdown.splitlines()):
        if kind == "heading":
            m = re.match(r"^(#+)\s*(.*)$", lines[0])
            level, title = len(m.group(1)), m.group(2).replace("`", "")
            if level == 1:
                continue
            title = re.sub(r"^\d+\.\s*", "", title)
            out.append((".SH " if level == 2 else ".SS ") + '"' + esc(title.upper() if level == 2 else title) + '"')
        elif kind == "code":
            out += preformatted(lines)
        elif kind == "table":
            out += table(lines)
        elif kind == "list":
            out += list_items(lines)
        else:
            out += [".PP", inline(" ".join(l.strip() for l in lines))]
    return out


def main():
    a = generator_args(__doc__, ["markdown", "version"])
    with open(a.markdown, encoding="utf-8") as f:
        body = convert(f.read())
    name = "bikesim.toml"
    head = page_head(name, "5", a.version, a.date, "configuration file of bikesimd, bikesim and bikesim-rig")
    head += [".SH SYNOPSIS", "\\fI/etc/bikesim/rig.toml\\fR, \\fI/etc/bikesim/virtual.toml\\fR", ".SH DESCRIPTION"]
    write_page(a.out, head + body + see_also(a.see_also, name))


if __name__ == "__main__":
    main()
