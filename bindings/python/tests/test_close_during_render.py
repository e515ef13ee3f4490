"""Closing a renderer while render()/wait() blocks on its frame: from the
frame's own callback or from another thread.  The blocked call must hold a
reference of its own, or its next isocast_renderer_wait slice runs on a
renderer that the frame freed when it ended."""
import ctypes
import os
import pathlib
import shutil
import subprocess
import sys
import threading
import time

import pytest

import isocast
from isocast import FrameEvent, IsocastError, Param, RenderMode, Status, _ffi
from conftest import configure

SCRIPT = pathlib.Path(__file__).resolve().parent / "scripts" / "close_in_callback.py"


class _RefCounter(object):
    """Counts the references the binding owns to each renderer (1 when first
    seen: the one create gave; retain +1, release -1) and what that count was
    at each wait call."""

    def __init__(self, monkeypatch):
        self.counts = {}
        self.waits = []                   # (count at the call, closed yet)
        self.closed = False
        lib = _ffi.lib
        orig_retain, orig_release = lib.isocast_renderer_retain, lib.isocast_renderer_release
        orig_wait = lib.isocast_renderer_wait

        def key(p):
            k = ctypes.addressof(p.contents)
            self.counts.setdefault(k, 1)
            return k

        def retain(p):
            self.counts[key(p)] += 1
            return orig_retain(p)

        def release(p):
            self.counts[key(p)] -= 1
            orig_release(p)

        def wait(p, frame_id, timeout_ms):
            self.waits.append((self.counts[key(p)], self.closed))
            return orig_wait(p, frame_id, timeout_ms)

        monkeypatch.setattr(isocast.Renderer, "_retain_fn", staticmethod(retain))
        monkeypatch.setattr(isocast.Renderer, "_release_fn", staticmethod(release))
        monkeypatch.setattr(lib, "isocast_renderer_release", release)
        monkeypatch.setattr(lib, "isocast_renderer_wait", wait)



def _slow_renderer(index):
    r = configure(isocast.Renderer(index), 64, 64, threads=1)
    r.set(Param.RENDER_MODE, RenderMode.STANDARD)
    r.set(Param.TILE_SIZE, 8)
    assert r.get(Param.RENDER_MODE) == RenderMode.STANDARD and r.get(Param.TILE_SIZE) == 8
    return r


def test_render_holds_a_reference_when_its_callback_closes_the_renderer(index, monkeypatch):
    refs = _RefCounter(monkeypatch)
    r = _slow_renderer(index)

    def cb(ev):
        if not refs.closed:
            r.close()                     # the Python object's reference goes here
            refs.closed = True
            time.sleep(0.1)               # render() waits several slices meanwhile

    try:
        r.render(cb)
    except IsocastError as e:
        assert e.code == Status.CANCELLED
    assert r.closed
    after_close = [n for n, closed in refs.waits if closed]
    assert len(after_close) >= 2          # render() did wait after the close
    assert min(after_close) >= 1          # ... and never without a reference of its own
    assert list(refs.counts.values()) == [0]   # every reference taken was given back


def test_closing_from_another_thread_during_render(index, monkeypatch):
    refs = _RefCounter(monkeypatch)
    r = _slow_renderer(index)
    started, events = threading.Event(), []

    def cb(ev):
        events.append(ev.event)
        started.set()
        if ev.event == FrameEvent.PROGRESS:
            time.sleep(0.01)              # uncancelled, the frame takes > 0.3 s

    def closer():
        started.wait(10)
        r.close()                         # cancels the frame and waits for it
        refs.closed = True

    t = threading.Thread(target=closer)
    t.start()
    with pytest.raises(IsocastError) as e:
        r.render(cb)
    t.join()
    assert e.value.code == Status.CANCELLED
    assert r.closed and events[-1] == FrameEvent.DONE and events.count(FrameEvent.DONE) == 1
    assert all(n >= 1 for n, _ in refs.waits)
    assert list(refs.counts.values()) == [0]
    with pytest.raises(ValueError):
        r.render()


def test_wait_holds_a_reference_when_the_callback_closes_the_renderer(index, monkeypatch):
    refs = _RefCounter(monkeypatch)
    r = _slow_renderer(index)

    def cb(ev):
        if not refs.closed:
            deadline = time.monotonic() + 10
            while not refs.waits and time.monotonic() < deadline:
                time.sleep(0.001)         # until wait() below is blocked on the frame
            r.close()
            refs.closed = True
            time.sleep(0.1)

    fid = r.render_async(cb)
    try:
        r.wait(fid)
    except IsocastError as e:
        assert e.code == Status.CANCELLED
    after_close = [n for n, closed in refs.waits if closed]
    assert len(after_close) >= 2 and min(after_close) >= 1
    assert list(refs.counts.values()) == [0]


def _is_asan(library):
    try:
        with open(library, "rb") as f:
            return b"libasan.so" in f.read()
    except OSError:
        return False


def test_close_in_callback_script():
    """The reproducer, in a fresh interpreter with a CPU-bound thread.  With
    ISOCAST_LIBRARY pointing at an AddressSanitizer build it runs under ASan
    (libasan preloaded), which turns the old use-after-free into a failure."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(
        [str(pathlib.Path(isocast.__file__).resolve().parent.parent)]
        + [p for p in [env.get("PYTHONPATH")] if p])
    lib = os.path.abspath(_ffi.LIBRARY_PATH) if os.path.exists(_ffi.LIBRARY_PATH) \
        else _ffi.LIBRARY_PATH
    env["ISOCAST_LIBRARY"] = lib
    iterations = "12"
    if _is_asan(lib):
        gcc = shutil.which("gcc")
        if gcc is None:
            pytest.skip("an ASan library needs gcc to find libasan.so to preload")
        asan = subprocess.run([gcc, "-print-file-name=libasan.so"], stdout=subprocess.PIPE,
                              universal_newlines=True, check=True).stdout.strip()
        env["LD_PRELOAD"] = asan
        env["ASAN_OPTIONS"] = "detect_leaks=0"
        iterations = "20"
    res = subprocess.run([sys.executable, str(SCRIPT), iterations, "--spin"], env=env,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         universal_newlines=True, timeout=120)
    assert res.returncode == 0, res.stdout + res.stderr
    assert "heap-use-after-free" not in res.stderr
    assert res.stdout.startswith("outcomes {")
