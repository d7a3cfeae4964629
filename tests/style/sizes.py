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
        "the module's bindings: one def per call, split by class would only scatter them",
}

def functions(lines):
    """(name, first line, length) of each top-level definition."""
    start = None
    for k, line in enumerate(lines):
        if start is None:
            if re.match(r"[A-Za-z_].*\)\s*(const\s*)?(noexcept\s*)?(override\s*)?\{\s*$", line) \
                    or re.match(r"[A-Za-z_].*\{\s*$", line) and "(" in line \
                    and not line.startswith(("namespace", "struct", "class", "enum", "union", "extern")):
                if line.rstrip().endswith("{") and not line.startswith(("namespace", "struct", "class", "enum")):
                    start = k
                    name = re.sub(r"\(.*", "", line).split()[-1] if "(" in line else line
            continue
        if line.startswith("}"):
            yield name, start + 1, k - start + 1
            start = None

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
