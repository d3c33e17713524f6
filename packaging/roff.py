"""Small roff helpers shared by the man page generators."""
import textwrap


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
