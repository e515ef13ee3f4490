#!/usr/bin/env python3
"""Checks the exported symbols of libisocast.

usage: check_symbols.py SOURCE_ROOT [LIBRARY [NM]]

(a) src/isocast.map lists exactly the ISOCAST_API functions declared in
    include/isocast/*.h, each once.
(b) `nm -D --defined-only LIBRARY` shows only isocast_* symbols (besides the
    linker's _init/_fini/_edata/_end/__bss_start and the version nodes such as
    ISOCAST_0.1), and exactly the declared ones.

Exit status: 0 pass, 1 fail, 77 (meson: skipped) when (a) passes but no nm
or library was given for (b).
"""
import pathlib
import re
import subprocess
import sys

LINKER_SYMBOLS = {"_init", "_fini", "_edata", "_end", "__bss_start"}
VERSION_NODE = re.compile(r"^ISOCAST_\d+(\.\d+)*$")


def strip_comments(text):
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    return re.sub(r"//[^\n]*", " ", text)


def declared_functions(root):
    declared = set()
    headers = sorted((root / "include" / "isocast").glob("*.h"))
    if not headers:
        raise SystemExit(f"no headers under {root / 'include' / 'isocast'}")
    for h in headers:
        text = strip_comments(h.read_text())
        declared |= set(re.findall(r"\bISOCAST_API\b[^;(]*?\b(isocast_\w+)\s*\(", text))
    return declared


def mapped_functions(root):
    text = strip_comments((root / "src" / "isocast.map").read_text())
    names = re.findall(r"^\s+(isocast_\w+)\s*;", text, re.M)
    return names


def exported_symbols(nm, library):
    out = subprocess.run([nm, "-D", "--defined-only", library], check=True,
                         capture_output=True, text=True).stdout
    symbols = set()
    for line in out.splitlines():
        parts = line.split()
        if not parts:
            continue
        name = parts[-1].split("@")[0]          # drop @@ISOCAST_0.1 / @VER
        symbols.add(name)
    return symbols


def main(argv):
    if len(argv) < 2:
        print(__doc__)
        return 2
    root = pathlib.Path(argv[1])
    library = argv[2] if len(argv) > 2 and argv[2] else None
    nm = argv[3] if len(argv) > 3 and argv[3] else None
    ok = True

    declared = declared_functions(root)
    mapped_list = mapped_functions(root)
    mapped = set(mapped_list)
    print(f"(a) {len(declared)} ISOCAST_API functions declared, {len(mapped_list)} names in isocast.map")
    if not declared:
        print("no ISOCAST_API declarations found: the regex no longer matches the header")
        ok = False
    for name in sorted(n for n in mapped if mapped_list.count(n) > 1):
        print("listed more than once in isocast.map:", name)
        ok = False
    for name in sorted(declared - mapped):
        print("missing from isocast.map:", name)
        ok = False
    for name in sorted(mapped - declared):
        print("in isocast.map but not declared with ISOCAST_API:", name)
        ok = False

    if not library or not nm:
        print("(b) skipped: no library or nm given")
        return 77 if ok else 1
    exported = exported_symbols(nm, library)
    relevant = {s for s in exported if s not in LINKER_SYMBOLS and not VERSION_NODE.match(s)}
    print(f"(b) {len(relevant)} symbols exported by {library}")
    for name in sorted(s for s in relevant if not s.startswith("isocast_")):
        print("exported but not isocast_*:", name)
        ok = False
    for name in sorted(s for s in relevant if s.startswith("isocast_") and s not in declared):
        print("exported but not declared with ISOCAST_API:", name)
        ok = False
    for name in sorted(declared - relevant):
        print("declared with ISOCAST_API but not exported:", name)
        ok = False
    print("PASS" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
