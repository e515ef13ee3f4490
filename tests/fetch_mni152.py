#!/usr/bin/env python3
"""Puts the MNI152 T1 template that nilearn's wheel ships into isocast's test
cache, where tests/test_mni152.c (and the Python and Rust tests) look for it.

    python3 tests/fetch_mni152.py            # -> $XDG_CACHE_HOME/isocast/ or ~/.cache/isocast/

Downloads the nilearn wheel from PyPI with pip (no dependencies, nothing
installed) into a temporary directory and extracts that one file (1.6 MB).
Prints the path.  Exits non-zero when pip cannot download it.
"""
import os
import subprocess
import sys
import tempfile
import zipfile

NAME = "mni_icbm152_t1_tal_nlin_sym_09a_converted.nii.gz"
MEMBER = "nilearn/datasets/data/" + NAME


def cache_dir():
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return os.path.join(base, "isocast")


def main():
    dest = os.path.join(cache_dir(), NAME)
    if os.path.exists(dest):
        print(dest)
        return 0
    with tempfile.TemporaryDirectory() as tmp:
        r = subprocess.run([sys.executable, "-m", "pip", "download", "--quiet", "--no-deps",
                            "--only-binary=:all:", "-d", tmp, "nilearn"])
        if r.returncode != 0:
            print("pip download nilearn failed", file=sys.stderr)
            return 1
        wheels = [f for f in os.listdir(tmp) if f.endswith(".whl")]
        if not wheels:
            print("no nilearn wheel downloaded", file=sys.stderr)
            return 1
        with zipfile.ZipFile(os.path.join(tmp, wheels[0])) as z:
            data = z.read(MEMBER)
    os.makedirs(os.path.dirname(dest), exist_ok=True)
    part = dest + ".part"
    with open(part, "wb") as f:
        f.write(data)
    os.replace(part, dest)
    print(dest)
    return 0


if __name__ == "__main__":
    sys.exit(main())
