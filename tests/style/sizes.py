#!/usr/bin/env python3
"""The house's size limits: no file under src/ longer than 450 lines, no
function longer than 80 (a definition that opens at the start of a line, up
to its closing brace there; lambdas and class bodies count with their
function). Exceptions are named in EXCEPTIONS with why. Prints each breach;
exits 1 if any.
usage: sizes.py SOURCE_DIR [--list N]   (--list: the N longest functions)"""
import os, re, sys

MAX_FILE, MAX_FUNCTION = 450, 80
# path or path:function -> why it may be longer
EXCEPTIONS = {
    "src/python/module.cpp:PYBIND11_MODULE":
        "the module's bindings: one def per call with its docstring; split up they would "
        "only scatter the module's table of contents",
}

def functions(lines):
    """(name, first line, length) of each definition that opens at column 0."""
    k = 0
    while k < len(lines):
        line = lines[k]
        if re.match(r"[A-Za-z_~]", line) and "(" in line and not line.startswith(
                ("namespace", "struct", "class", "enum", "union", "extern", "typedef", "using",
                 "template", "static_assert", "#")):
            # the signature may run over indented lines; the body opens with "{"
            end = k
            while end < len(lines) and not lines[end].rstrip().endswith(("{", ";")) and \
                    (end == k or lines[end].startswith(" ")):
                end += 1
            if end < len(lines) and lines[end].rstrip().endswith("{") and \
                    (end == k or lines[end].startswith(" ")):
                name = re.sub(r"\(.*", "", line).split()[-1]
                close = end + 1
                while close < len(lines) and not lines[close].startswith("}"):
                    close += 1
                yield name, k + 1, close - k + 1
                k = close
        k += 1


def main():
    root = sys.argv[1]
    listing = int(sys.argv[sys.argv.index("--list") + 1]) if "--list" in sys.argv else 0
    breaches, found = [], []
    for folder, _, files in sorted(os.walk(os.path.join(root, "src"))):
        for f in sorted(files):
            if not f.endswith((".cpp", ".hpp", ".cu")):
                continue
            path = os.path.join(folder, f)
            rel = os.path.relpath(path, root)
            lines = open(path, encoding="utf-8").read().split("\n")
            if len(lines) - 1 > MAX_FILE and rel not in EXCEPTIONS:
                breaches.append(f"{rel}: {len(lines) - 1} lines (at most {MAX_FILE})")
            for name, first, length in functions(lines):
                found.append((length, f"{rel}:{first} {name}"))
                if length > MAX_FUNCTION and f"{rel}:{name}" not in EXCEPTIONS:
                    breaches.append(f"{rel}:{first}: {name} is {length} lines (at most {MAX_FUNCTION})")
    for length, where in sorted(found, reverse=True)[:listing]:
        print(length, where)
    for b in breaches:
        print(b)
    return 1 if breaches else 0

if __name__ == "__main__":
    sys.exit(main())
