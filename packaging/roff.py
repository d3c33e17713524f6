"""Small roff helpers shared by the man page generators: escaping, paragraphs, the page head, SEE ALSO, and the
command line and output file that every generator has."""
import argparse
import textwrap

MANUALS = {"1": "User Commands", "5": "File Formats", "8": "System Administration"}


def esc(text):
    """Escapes text for roff: backslashes, minus signs (as \\-), and a leading dot or quote."""
    text = text.replace("\\", "\\e").replace("-", "\\-")
    if text.startswith((".", "'")):
        text = "\\&" + text
    return text


def para(text):
    lines = textwrap.wrap(text, 100, break_long_words=False, break_on_hyphens=False) or [""]
    return [".PP"] + [esc(line) for line in lines]


def preformatted(lines):
    return [".PP", ".nf", ".RS 4"] + [esc(line) if line else "" for line in lines] + [".RE", ".fi"]


def page_head(name, section, version, date, summary):
    """The .TH line and the NAME section: `name \\- summary`."""
    manual = MANUALS.get(section, "")
    return [f'.TH "{esc(name.upper())}" "{section}" "{date}" "bikesim {version}" "{manual}"',
            ".SH NAME", f"{esc(name)} \\- {esc(summary)}"]


def synopsis(name, args):
    return [".SH SYNOPSIS", f"\\fB{esc(name)}\\fR {esc(args)}"]


def see_also(pages, own_name):
    """The SEE ALSO section naming pages ("name(N)"), without the page's own; none when nothing is left."""
    others = [p for p in pages if not p.startswith(own_name + "(")]
    if not others:
        return []
    return [".SH SEE ALSO", ", ".join(f"\\fB{esc(p.split('(')[0])}\\fR({p.split('(')[1]}" for p in others)]


def generator_args(doc, positionals):
    """Parses a generator's command line: the positionals named, then OUT [--date YYYY-MM-DD] [--see-also ...]."""
    ap = argparse.ArgumentParser(description=doc)
    for name in positionals:
        ap.add_argument(name)
    ap.add_argument("out")
    ap.add_argument("--date", default="")
    ap.add_argument("--see-also", nargs="*", default=[])
    return ap.parse_args()


def write_page(path, lines):
    with open(path, "w", encoding="utf-8") as f:
        f.write("\n".join(lines) + "\n")
