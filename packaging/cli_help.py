"""Reads the --help text of a CLI11 program (and of its subcommands) into a small model.

The man pages (gen_manpage.py) and the bash completions (gen_completion.py) are both made from this model, at build
time, from the built executables: neither can drift from what `--help` prints.
"""
import re
import subprocess
from dataclasses import dataclass, field


@dataclass
class Option:
    names: list          # ["-c", "--config"] or ["log"] for a positional
    value: str           # "TEXT:FILE", "FLOAT", "" for a flag
    help: str
    choices: list = field(default_factory=list)

    @property
    def takes_file(self):
        return self.value.startswith("TEXT") and not self.choices


@dataclass
class Program:
    name: str
    summary: str                      # text after "name: " on the first line
    description: list                 # paragraphs of the text before "Usage:" (after the first line)
    usage: str
    options: list
    positionals: list
    subcommands: list = field(default_factory=list)   # (name, help, Program)
    footer: list = field(default_factory=list)


_OPTION = re.compile(r"^  (\S.*?)(?:\s{2,}(\S.*))?$")


def _split_option(spec, text):
    """'-c,--config TEXT:FILE REQUIRED' -> names, value text as --help shows it, choices; (Env:X) goes to the help."""
    spec = spec.strip()
    m = re.match(r"^([^\s{]+)(\{[^}]*\})?\s*(.*)$", spec)
    names = m.group(1).split(",")
    rest = m.group(3)
    env = re.search(r"\(Env:([^)]*)\)", rest)
    rest = re.sub(r"\(Env:[^)]*\)", "", rest).replace("REQUIRED", "").strip()
    if env:
        text = f"{text} (environment variable {env.group(1)})".strip()
    choices = []
    brace = re.search(r"\{([^}]*)\}", rest)
    if brace:
        choices = [c.strip() for c in brace.group(1).split(",") if c.strip()]
    return Option(names, rest, text, choices)


def _sections(text):
    """Splits CLI11 help into (head lines, {section: lines}, footer lines)."""
    head, sections, footer = [], {}, []
    current = None
    seen_usage = False
    for line in text.splitlines():
        if line.startswith("Usage:"):
            seen_usage = True
            head.append(line)
            continue
        if not seen_usage:
            head.append(line)
            continue
        m = re.match(r"^([A-Z][A-Za-z ]*):$", line)
        if m and m.group(1) in ("Options", "Positionals", "Subcommands"):
            current = m.group(1)
            sections[current] = []
            continue
        if current and (line.startswith("  ") or not line.strip()):
            if line.strip():
                sections[current].append(line)
            continue
        if line.strip():
            current = None
            footer.append(line)
        elif footer:
            footer.append("")
    return head, sections, footer


def _entries(lines):
    entries = []
    for line in lines:
        indent = len(line) - len(line.lstrip())
        if indent == 2:
            m = _OPTION.match(line)
            entries.append([m.group(1), m.group(2) or ""])
        elif entries:
            entries[-1][1] = (entries[-1][1] + " " + line.strip()).strip()
    return entries


def _paragraphs(lines):
    paras, cur = [], []
    for line in lines:
        if line.strip():
            cur.append(line.rstrip())
        elif cur:
            paras.append(cur)
            cur = []
    if cur:
        paras.append(cur)
    return paras


def parse_help(name, text):
    head, sections, footer = _sections(text)
    usage = next((l[len("Usage:"):].strip() for l in head if l.startswith("Usage:")), name)
    prelude = [l for l in head if not l.startswith("Usage:")]
    first = prelude[0] if prelude else name
    summary = first.split(":", 1)[1].strip() if ":" in first else first
    summary = summary.rstrip(".")
    options = [_split_option(s, t) for s, t in _entries(sections.get("Options", []))]
    positionals = [_split_option(s, t) for s, t in _entries(sections.get("Positionals", []))]
    prog = Program(name, summary, _paragraphs(prelude[1:]), usage, options, positionals, footer=_paragraphs(footer))
    prog._subcommand_entries = _entries(sections.get("Subcommands", []))
    return prog


def run_help(argv):
    out = subprocess.run(argv + ["--help"], capture_output=True, text=True, check=False)
    if out.returncode != 0:
        raise SystemExit(f"{' '.join(argv)} --help exited with {out.returncode}: {out.stderr.strip()}")
    return out.stdout


def read_program(executable, name):
    prog = parse_help(name, run_help([executable]))
    for sub_name, sub_help in prog._subcommand_entries:
        sub = parse_help(f"{name} {sub_name}", run_help([executable, sub_name]))
        prog.subcommands.append((sub_name, sub_help, sub))
    return prog


def read_version(executable):
    out = subprocess.run([executable, "--version"], capture_output=True, text=True, check=False)
    if out.returncode != 0 or not out.stdout.strip():
        raise SystemExit(f"{executable} --version failed ({out.returncode})")
    return out.stdout.splitlines()[0].split()[-1]
