#!/usr/bin/env python3
"""oracle_contract.py - checks the --oracle contract of peers_bench.py in the
smoke test.  It is not a renderer and its times mean nothing: it reads the
arguments an oracle receives, checks that the volume and cell files have the
sizes they claim, counts the pixels with a hit cell and prints the JSON an
oracle prints.  The driver checks that count against isocast's hits, so the
cells reach an oracle intact.  A real oracle (a white-box program that solves
and shades only the handed cells) takes this one's place with --oracle PATH."""
import argparse
import json
import sys
import time

import numpy as np

SIZES = {"u8": 1, "u16": 2, "f32": 4}


def main():
    p = argparse.ArgumentParser()
    for name in ("volume", "dims", "type", "spacing", "origin", "iso", "eye", "target", "up", "fovy",
                 "cells", "depth-out"):
        p.add_argument("--" + name, required=True)
    for name in ("width", "height", "threads", "frames"):
        p.add_argument("--" + name, type=int, required=True)
    a = p.parse_args()
    dims = [int(x) for x in a.dims.split(",")]
    vol = np.fromfile(a.volume, dtype=np.uint8)
    if a.type not in SIZES or vol.size != dims[0] * dims[1] * dims[2] * SIZES[a.type]:
        sys.exit("oracle_contract: %s holds %d bytes, not %s samples of %s" % (a.volume, vol.size, dims, a.type))
    cells = np.fromfile(a.cells, dtype=np.uint32)
    if cells.size != a.width * a.height:
        sys.exit("oracle_contract: %s holds %d cells for %dx%d pixels" % (a.cells, cells.size, a.width, a.height))
    ncells = (dims[0] - 1) * (dims[1] - 1) * (dims[2] - 1)
    hit = cells != 0xFFFFFFFF
    if np.any(cells[hit] >= ncells):
        sys.exit("oracle_contract: a cell index is out of range")
    wall, cpu = [], []
    for _ in range(a.frames):
        w0, c0 = time.perf_counter(), time.process_time()
        hits = int(np.count_nonzero(cells != 0xFFFFFFFF))
        cpu.append((time.process_time() - c0) * 1e3)
        wall.append((time.perf_counter() - w0) * 1e3)
    print(json.dumps({"label": "contract check (counts the hit cells, renders nothing)",
                      "wall_ms": wall, "cpu_ms": cpu, "hits": hits}))


if __name__ == "__main__":
    main()
