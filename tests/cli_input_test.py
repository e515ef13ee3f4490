#!/usr/bin/env python3
"""isocast-render's file input: --input tells NIfTI-1, MetaImage and NRRD apart
by content, and data files named by a header stay in the header's directory
unless --allow-any-data-file is given.  Usage: cli_input_test.py ISOCAST_RENDER WORKDIR"""
import gzip
import json
import math
import os
import struct
import subprocess
import sys

render, work = sys.argv[1], sys.argv[2]
os.makedirs(work, exist_ok=True)
failures = []
N = 24


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def run(*args):
    return subprocess.run([render, "--size", "48x48", "--threads", "2", *args],
                          capture_output=True, text=True)


def sphere():
    """A u8 ball: 200 inside radius 8, 0 outside."""
    c = (N - 1) / 2
    return bytes(200 if math.dist((x, y, z), (c, c, c)) < 8 else 0
                 for z in range(N) for y in range(N) for x in range(N))


data = sphere()

# NIfTI-1, gzip, under a name that says nothing
h = bytearray(352)
struct.pack_into("<i", h, 0, 348)
struct.pack_into("<8h", h, 40, 3, N, N, N, 1, 1, 1, 1)
struct.pack_into("<hh", h, 70, 2, 8)
struct.pack_into("<8f", h, 76, 1, 2, 2, 2, 1, 1, 1, 1)
struct.pack_into("<f", h, 108, 352.0)
h[344:348] = b"n+1\0"
nii = os.path.join(work, "cli_ball.dat")
with open(nii, "wb") as f:
    f.write(gzip.compress(bytes(h) + data))
png = os.path.join(work, "cli_ball.png")
r = run("--input", nii, "--iso", "100", "--json", "-o", png)
check(r.returncode == 0, "--input NIfTI exits 0 (%s)" % r.stderr.strip())
if r.returncode == 0:
    rep = json.loads(r.stdout)
    check(rep["input"]["kind"] == "nifti", "kind nifti, got %r" % rep["input"]["kind"])
    check(rep["volume"]["dims"] == [N, N, N] and rep["volume"]["spacing"] == [2, 2, 2], "dims/spacing")
    check(rep["stats"]["hits"] > 0, "the ball is hit")
    check(os.path.getsize(png) > 0, "PNG written")

# MetaImage
mha = os.path.join(work, "cli_ball.mha")
with open(mha, "wb") as f:
    f.write(("ObjectType = Image\nNDims = 3\nDimSize = %d %d %d\nElementType = MET_UCHAR\n"
             "ElementDataFile = LOCAL\n" % (N, N, N)).encode() + data)
r = run("--input", mha, "--iso", "100", "--json", "-o", png)
check(r.returncode == 0 and json.loads(r.stdout)["input"]["kind"] == "metaimage", "--input MetaImage")

# A detached NRRD whose data file lies outside its directory
raw = os.path.join(work, "cli_outside.raw")
with open(raw, "wb") as f:
    f.write(data)
sub = os.path.join(work, "cli_sub")
os.makedirs(sub, exist_ok=True)
nhdr = os.path.join(sub, "ball.nhdr")
with open(nhdr, "w") as f:
    f.write("NRRD0004\ntype: uchar\ndimension: 3\nsizes: %d %d %d\nencoding: raw\ndata file: %s\n"
            % (N, N, N, os.path.abspath(raw)))
for opt in ("--input", "--nrrd"):
    r = run(opt, nhdr, "--iso", "100", "-o", png)
    check(r.returncode == 1 and "CONFINE" in r.stderr, "%s refuses an outside data file (%s)" % (opt, r.stderr.strip()))
    r = run(opt, nhdr, "--iso", "100", "--allow-any-data-file", "--json", "-o", png)
    check(r.returncode == 0 and json.loads(r.stdout)["input"]["kind"] == "nrrd",
          "%s --allow-any-data-file loads it (%s)" % (opt, r.stderr.strip()))
r = run("--gen", "sphere", "--allow-any-data-file")
check(r.returncode == 2, "--allow-any-data-file with --gen is a usage error")
r = run("--input", os.path.join(work, "cli_missing.nii"))
check(r.returncode == 1 and "ISOCAST_ERR_IO" in r.stderr, "a missing file fails with IO")

print("%d passed, %d failed" % (12 - len(failures), len(failures)))
sys.exit(1 if failures else 0)
