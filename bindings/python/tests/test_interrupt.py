"""Ctrl-C during render(): the frame is cancelled promptly, a second Ctrl-C
does not wait for the frame to wind down, and the renderer stays usable.

The signal tests run in a fresh interpreter (a stray KeyboardInterrupt would
stop pytest itself).  They use the standard mode, whose tiles check for
cancellation one at a time, and count tiles, not seconds."""
import json
import textwrap

import isocast
from isocast import Param, RenderMode, Schedule
from conftest import configure, run_python

SETUP = textwrap.dedent("""
    import json, os, signal, time
    import isocast
    from isocast import FrameEvent, Param, RenderMode, Status
    vol = isocast.Volume.generate(isocast.Generator.MARSCHNER_LOBB, 48)
    r = isocast.Renderer(isocast.Index(vol))
    settings = {Param.IMAGE_WIDTH: 512, Param.IMAGE_HEIGHT: 512, Param.NUM_THREADS: 2,
                Param.RENDER_MODE: RenderMode.STANDARD, Param.TILE_SIZE: 8,
                Param.AO_SAMPLES: 16, Param.AO_RADIUS: 4.0}
    for p, v in settings.items():
        r.set(p, v)
    assert all(r.get(p) == v for p, v in settings.items()), "settings did not stick"
    r.set_orbit(60, 30, 4)                    # close up: every pixel hits, every tile costs alike
    def interrupt():
        os.kill(os.getpid(), signal.SIGINT)   # what Ctrl-C sends
""")


def _run(body):
    res = run_python(SETUP + textwrap.dedent(body), timeout=120)
    assert res.returncode == 0, res.stdout + res.stderr
    return json.loads(res.stdout.strip().splitlines()[-1])


def test_ctrl_c_cancels_the_frame_within_a_few_percent_of_its_tiles():
    out = _run("""
        st = {}
        def cb(ev):
            if ev.event == FrameEvent.PROGRESS and "signal" not in st:
                st["signal"] = ev.tiles_done
                interrupt()
            if ev.event == FrameEvent.DONE:
                st["done"], st["total"], st["status"] = ev.tiles_done, ev.tiles_total, int(ev.status)
        try:
            r.render(cb)
            st["raised"] = None
        except KeyboardInterrupt:
            st["raised"] = "KeyboardInterrupt"
        st["done_before_return"] = "done" in st
        r.set(Param.AO_SAMPLES, 0)
        r.set(Param.IMAGE_WIDTH, 64); r.set(Param.IMAGE_HEIGHT, 64)
        r.render()                                  # no frame left in flight
        st["next_frame"] = r.stats()["width"]
        print(json.dumps(st))
    """)
    assert out["raised"] == "KeyboardInterrupt"
    assert out["done_before_return"]                # render() waited for the cancelled frame
    assert out["status"] == isocast.Status.CANCELLED
    assert out["total"] == 64 * 64                  # 512 / 8 tiles per side
    # The first progress event comes after about 1/32 of the tiles.  Uncancelled
    # the frame would run to 4096 (about 7 s on 2 cores); the interrupt lands
    # within a wait slice (20 ms), in which this slow frame (ambient occlusion
    # at every pixel) does about 10-20 tiles: 5% leaves room for a loaded machine.
    assert out["done"] - out["signal"] < 0.05 * out["total"], out
    assert out["next_frame"] == 64


def test_a_second_ctrl_c_does_not_wait_for_the_frame():
    out = _run("""
        st = {"done_finished": False}
        def cb(ev):
            if ev.event == FrameEvent.PROGRESS and "first" not in st:
                st["first"] = True
                interrupt()
            if ev.event == FrameEvent.DONE:
                interrupt()                        # Ctrl-C again while the frame winds down
                time.sleep(1.0)
                st["done_finished"] = True
        try:
            r.render(cb)
        except KeyboardInterrupt as e:
            st["chained"] = isinstance(e.__context__, KeyboardInterrupt)
        st["returned_before_done"] = not st["done_finished"]
        try:
            r.wait()                               # the frame still ends, cancelled
        except isocast.IsocastError as e:
            st["wait"] = e.status
        st["after_wait"] = st["done_finished"]
        print(json.dumps(st))
    """)
    assert out["chained"]                           # the second interrupt, raised during the first
    assert out["returned_before_done"]              # render() did not sit out the 1 s callback
    assert out["wait"] == "ISOCAST_ERR_CANCELLED" and out["after_wait"]


def test_render_waits_in_short_slices(renderer, monkeypatch):
    """Signal handlers run only between the library's wait calls: each one
    must be short, never an unbounded wait."""
    lib = isocast._ffi.lib
    orig = lib.isocast_renderer_wait
    timeouts = []

    def wait(p, frame_id, timeout_ms):
        timeouts.append(timeout_ms)
        return orig(p, frame_id, timeout_ms)

    monkeypatch.setattr(lib, "isocast_renderer_wait", wait)
    r = configure(renderer, 256, 256, threads=1)
    r.set(Param.RENDER_MODE, RenderMode.HYBRID)
    r.set(Param.SCHEDULE, Schedule.DYNAMIC)
    assert r.get(Param.SCHEDULE) == Schedule.DYNAMIC
    r.render(lambda ev: None)
    fid = r.render_async()
    r.wait(fid)
    assert timeouts and all(0 <= t <= 50 for t in timeouts), timeouts
