#!/usr/bin/env python3
"""Regression script: Renderer.close() from a frame's own callback while the
main thread is inside render().

The Python object's reference goes with close(); the frame's own reference
keeps the C renderer alive until the frame ends -- and then frees it.  The
binding's wait loop must therefore hold a reference of its own for the whole
render()/wait(): it used to go on calling isocast_renderer_wait in slices on
the freed renderer (heap-use-after-free under AddressSanitizer).

    close_in_callback.py [ITERATIONS] [--spin]

--spin runs a CPU-bound Python thread, so that after each wait slice the main
thread needs a while to get the GIL back: the frame (and with the defect, the
renderer) ends in that gap.  Each iteration moves the end of the frame across
a slice boundary.  Exit status 0 when every render() returned or raised
IsocastError CANCELLED; under ASan (LD_PRELOAD=libasan.so, ISOCAST_LIBRARY an
ASan build) a use-after-free aborts the run instead.
"""
import sys
import threading
import time

import isocast
from isocast import Param


def main(argv):
    iterations = int(argv[1]) if len(argv) > 1 and argv[1].isdigit() else 40
    if "--spin" in argv:
        sys.setswitchinterval(0.02)

        def spin():
            while True:
                sum(range(1000))
        threading.Thread(target=spin, daemon=True).start()
    vol = isocast.Volume.generate(isocast.Generator.MARSCHNER_LOBB, 48)
    idx = isocast.Index(vol)
    outcomes = {}
    for i in range(iterations):
        delay = 0.080 + 0.001 * (i % 40)
        r = isocast.Renderer(idx)
        r.set(Param.IMAGE_WIDTH, 64)
        r.set(Param.IMAGE_HEIGHT, 64)
        state = {"closed": False}

        def cb(ev, r=r, state=state, delay=delay):
            if not state["closed"]:
                state["closed"] = True
                r.close()              # drops the Python object's reference, on the library thread
                time.sleep(delay)      # the frame (and so the renderer) ends after this
            return False

        try:
            r.render(cb)
            key = "ok"
        except isocast.IsocastError as e:
            key = e.status
        outcomes[key] = outcomes.get(key, 0) + 1
        assert r.closed
    print("outcomes", outcomes, flush=True)
    unexpected = set(outcomes) - {"ok", "ISOCAST_ERR_CANCELLED"}
    return 1 if unexpected else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
