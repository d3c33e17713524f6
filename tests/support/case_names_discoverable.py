#!/usr/bin/env python3
"""Fails when a doctest TEST_CASE name would not survive ctest's discovery (doctest_discover_tests).

The discovery script reads `--list-test-cases` into a CMake list, so a ';' in a name splits the case into two ctest
entries, each of which runs no test case at all and passes; unbalanced '[' ']' would merge lines likewise.
Usage: case_names_discoverable.py SOURCE_DIR (scans tests/ and bench/ for *.cpp and *.hpp).
"""
import pathlib
import re
import sys

CASE = re.compile(r'\bTEST_CASE\s*\(\s*((?:"(?:[^"\\]|\\.)*"\s*)+)')
PIECE = re.compile(r'"((?:[^"\\]|\\.)*)"')


def bad_names(root):
    for folder in ("tests", "bench"):
        for path in sorted((root / folder).rglob("*.[ch]pp")):
            text = path.read_text(encoding="utf-8")
            for match in CASE.finditer(text):
                name = "".join(PIECE.findall(match.group(1)))
                if ";" in name or name.count("[") != name.count("]"):
                    line = text.count("\n", 0, match.start()) + 1
                    yield f"{path.relative_to(root)}:{line}: {name}"


def main():
    found = list(bad_names(pathlib.Path(sys.argv[1])))
    for entry in found:
        print(f"TEST_CASE name with ';' or unbalanced brackets (ctest would split it): {entry}")
    print(f"{len(found)} such names")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
