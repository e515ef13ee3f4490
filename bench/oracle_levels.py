#!/usr/bin/env python3
"""oracle_levels.py - the cost of one cell solve per accuracy level and
precision (docs/accuracy.md, "What the levels cost").

    python3 bench/oracle_levels.py N IMAGE DATASET... [--build DIR]

For each dataset (sines, sphere, ml: N^3 float32 fields built here with
numpy) it renders one BALANCED frame of IMAGE^2 pixels with the CELL channel
through the Python binding, then hands those cells to isocast-bench-oracle,
which solves every one of them again at each level and precision and prints
the CPU ns per solve.  DIR (default: build) is a meson build of the project."""
import json, math, os, subprocess, sys
import numpy as np

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
args = sys.argv[1:]
build = os.path.join(root, "build")
if "--build" in args:
    i = args.index("--build")
    build = os.path.abspath(args[i + 1])
    del args[i:i + 2]
if len(args) < 3:
    sys.exit(__doc__)
sys.path.insert(0, os.path.join(root, "bindings", "python", "src"))
os.environ.setdefault("ISOCAST_LIBRARY", os.path.join(build, "libisocast.so"))
import isocast as ic  # noqa: E402
P, C = ic.Param, ic.Channel
def field(name, n):
    """The samples (z, y, x order: x fastest in memory) and the isovalue."""
    z, y, x = np.meshgrid(*(np.arange(n, dtype=np.float64),) * 3, indexing="ij")
    if name == "sines":
        w = 2 * math.pi * 3 / (n - 1)
        return (np.sin(w * x + 0.3) + np.sin(w * y + 0.7) + np.sin(w * z + 1.1)).astype(np.float32), 0.0
    if name == "sphere":
        c = (n - 1) / 2
        return (np.sqrt((x - c) ** 2 + (y - c) ** 2 + (z - c) ** 2) - 0.4 * n).astype(np.float32), 0.0
    if name == "ml":   # Marschner-Lobb, alpha 0.25, f_M 6, on [-1,1]^3
        X, Y, Z = (2 * x / (n - 1) - 1, 2 * y / (n - 1) - 1, 2 * z / (n - 1) - 1)
        r = np.sqrt(X * X + Y * Y)
        rho = np.cos(2 * math.pi * 6 * np.cos(math.pi * r / 2))
        return ((1 - np.sin(math.pi * Z / 2) + 0.25 * (1 + rho)) / (2 * 1.25)).astype(np.float32), 0.5
n, W = int(args[0]), int(args[1])
tmp = os.path.join(build, "oracle-levels")
os.makedirs(tmp, exist_ok=True)
vol_path, cells_path = os.path.join(tmp, "volume.raw"), os.path.join(tmp, "cells.u32")
for name in args[2:]:
    arr, iso = field(name, n)
    vol = ic.Volume.from_array(arr, spacing=(1.0, 1.0, 1.0))
    r = ic.Renderer(ic.Index(vol))
    r.set(P.IMAGE_WIDTH, W); r.set(P.IMAGE_HEIGHT, W)
    eye, tgt, up = (n * 1.9, n * 1.5, n * 2.1), (n / 2, n / 2, n / 2), (0, 0, 1)
    r.set(P.CAMERA_EYE, eye); r.set(P.CAMERA_TARGET, tgt); r.set(P.CAMERA_UP, up); r.set(P.CAMERA_FOVY, 30.0)
    r.set(P.ISOVALUE, iso); r.set(P.ACCURACY, 2); r.set(P.PRECISION, 1); r.set(P.NUM_THREADS, 1)
    r.set(P.CHANNELS, ic.channel_mask(C.COLOR, C.DEPTH, C.CELL))
    r.render()
    cells = r.read(C.CELL)
    arr.tofile(vol_path); np.ascontiguousarray(cells, np.uint32).tofile(cells_path)
    v3 = lambda v: ",".join("%.17g" % x for x in v)
    cmd = [os.path.join(build, "bench", "isocast-bench-oracle"), "--volume", vol_path, "--dims", "%d,%d,%d" % (n, n, n),
           "--type", "f32", "--spacing", "1,1,1", "--origin", "0,0,0", "--iso", repr(iso), "--width", str(W), "--height", str(W),
           "--threads", "1", "--eye", v3(eye), "--target", v3(tgt), "--up", v3(up), "--fovy", "30",
           "--cells", cells_path, "--frames", "5"]
    out = json.loads(subprocess.check_output(cmd))
    print(name, n, W, "hits", out["hits"], "ns/hit %.0f" % out["ns_per_hit_cpu"],
          " ".join("%s %.1f ns (%.2f ev)" % (k, v["ns"], v["evals"]) for k, v in out["solve_ns"].items()), flush=True)
