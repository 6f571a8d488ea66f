#!/usr/bin/env python3
"""scripts/check_sizes.py [ROOT] — the size rules of docs/architecture.md: no source file of core/,
sim/ or app/ over 600 lines, no function there over 100 lines. A function is a definition that opens
at column 0 (the layout clang-format gives namespace-level functions and out-of-class members) and
ends at the first '}' at column 0; classes, structs, enums, unions and namespaces are not functions.
Prints every breach and exits 1 when there is one."""
import pathlib, re, sys

MAX_FILE, MAX_FUNCTION = 600, 100
root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parent.parent)
not_function = re.compile(r"^(namespace|class|struct|enum|union|extern|template\s*<[^>]*>\s*(class|struct))\b")
breaches = []
files = sorted(p for d in ("core", "sim", "app") for p in (root / d).rglob("*") if p.suffix in (".cpp", ".hpp"))
for path in files:
    lines = path.read_text().splitlines()
    rel = path.relative_to(root)
    if len(lines) > MAX_FILE:
        breaches.append(f"{rel}: {len(lines)} lines (at most {MAX_FILE})")
    start = None
    for i, line in enumerate(lines):
        if start is None:
            # a definition's head: column 0, not a preprocessor line or comment, an opening brace on
            # this line or the head's last line
            if line and not line[0].isspace() and not line.startswith(("#", "//", "}")) and "(" in line:
                head, j = line, i
                while "{" not in lines[j] and ";" not in lines[j] and j + 1 < len(lines) and j - i < 8:
                    j += 1
                    head += " " + lines[j].strip()
                if lines[j].rstrip().endswith("{") and not not_function.match(line) and "=" not in head.split("(")[0]:
                    start, name = i, line.split("(")[0].split()[-1] if line.split("(")[0].split() else line
        elif line.startswith("}"):
            length = i - start + 1
            if length > MAX_FUNCTION:
                breaches.append(f"{rel}:{start + 1}: {name}() is {length} lines (at most {MAX_FUNCTION})")
            start = None
for b in breaches:
    print(b)
print(f"check_sizes: {len(files)} files, {len(breaches)} over the limits")
sys.exit(1 if breaches else 0)
