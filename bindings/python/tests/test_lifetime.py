"""Ownership: close in any order, close twice, context managers, retain,
garbage collection, interpreter exit with live objects, and the numpy-less
paths (in a subprocess that hides numpy)."""
import gc
import importlib.util
import itertools
import textwrap
import weakref

import pytest

import isocast
from isocast import Channel, FrameEvent, Param, Status
from conftest import configure, run_python


def _make():
    v = isocast.Volume.generate(isocast.Generator.TORUS, 20)
    x = isocast.Index(v)
    r = configure(isocast.Renderer(x), 32, 24)
    return v, x, r


@pytest.mark.parametrize("order", list(itertools.permutations(range(3))))
def test_close_in_any_order(order):
    objs = _make()
    objs[2].render()
    first = objs[2].read_bytes(Channel.COLOR)
    for i in order:
        objs[i].close()
        if not objs[2].closed:                        # the renderer keeps working
            objs[2].render()
            assert objs[2].read_bytes(Channel.COLOR) == first
        if not objs[1].closed:
            assert objs[1].info().num_blocks == 125
    assert all(o.closed for o in objs)


@pytest.mark.parametrize("order", list(itertools.permutations(range(3))))
def test_drop_in_any_order(order):
    objs = list(_make())
    alive = [weakref.ref(o) for o in objs]
    for i in order:
        objs[i] = None
        gc.collect()
        assert alive[i]() is None
        if objs[2] is not None:
            objs[2].render()


def test_close_twice_and_use_after_close():
    v, x, r = _make()
    for o in (r, x, v):
        o.close()
        o.close()
        assert o.closed and "closed" in repr(o)
    with pytest.raises(ValueError):
        v.info()
    with pytest.raises(ValueError):
        x.info()
    with pytest.raises(ValueError):
        r.render()
    with pytest.raises(ValueError):
        isocast.Index(v)
    with pytest.raises(ValueError):
        isocast.Renderer(x)
    with pytest.raises(ValueError):
        with v:
            pass


def test_context_managers():
    with isocast.Volume.generate(isocast.Generator.SPHERE, 16) as v:
        with isocast.Index(v) as x, isocast.Renderer(x) as r:
            configure(r, 16, 16).render()
            assert not r.closed
        assert x.closed and r.closed and not v.closed
    assert v.closed
    with pytest.raises(ZeroDivisionError):
        with isocast.Volume.generate(isocast.Generator.SPHERE, 8) as v2:
            1 / 0
    assert v2.closed


def test_retain_gives_an_independent_owner():
    v, x, r = _make()
    v2, x2, r2 = v.retain(), x.retain(), r.retain()
    v.close()
    x.close()
    r.close()
    assert v2.info().dims == (20, 20, 20) and x2.info().num_blocks == 125
    r2.render()
    assert r2.stats()["width"] == 32
    for o in (v2, x2, r2):
        o.close()
    with pytest.raises(ValueError):
        v.retain()


def test_closing_a_renderer_cancels_its_frame():
    v, x, r = _make()
    r.set(Param.NUM_THREADS, 1)
    r.set(Param.TILE_SIZE, 8)
    r.set(Param.IMAGE_WIDTH, 64)
    events = []

    def cb(ev):
        events.append(ev)
        if ev.event == FrameEvent.PROGRESS:
            import time
            time.sleep(0.01)

    r.render_async(cb)
    r.close()                                          # cancels and waits
    assert events[-1].event == FrameEvent.DONE and events[-1].status == Status.CANCELLED
    v.close()
    x.close()


def test_garbage_collected_renderer_with_a_frame_in_flight():
    v, x, r = _make()
    r.set(Param.NUM_THREADS, 1)
    r.render_async(lambda ev: None)
    alive = weakref.ref(r)
    del r
    gc.collect()
    assert alive() is None
    with isocast.Renderer(x) as r2:                    # the index is fine
        configure(r2, 16, 16).render()


def test_volume_from_array_outlives_everything_python_side():
    np = pytest.importorskip("numpy")
    a = np.random.default_rng(1).random((10, 11, 12), dtype=np.float32)
    alive = weakref.ref(a)
    v = isocast.Volume.from_array(a)
    del a
    x = isocast.Index(v)
    del v
    r = configure(isocast.Renderer(x), 16, 16)
    del x
    gc.collect()
    assert alive() is not None
    r.set(Param.ISOVALUE, 0.5)
    r.render()
    del r
    gc.collect()
    assert alive() is None


EXIT_SCRIPT = textwrap.dedent("""
    import isocast, gc
    from isocast import Param, FrameEvent
    HAVE_NUMPY = {numpy}
    if HAVE_NUMPY:
        import numpy as np
        vol = isocast.Volume.from_array(np.ones((16, 16, 16), dtype=np.float32))
        assert vol.info().borrowed == 1
    else:
        vol = isocast.Volume.generate(isocast.Generator.SPHERE, 16)
    index = isocast.Index(vol)
    idle = isocast.Renderer(index)                       # never rendered
    done = isocast.Renderer(index)
    done.set(Param.IMAGE_WIDTH, 16); done.set(Param.IMAGE_HEIGHT, 16)
    done.render()
    busy = isocast.Renderer(index)                       # a frame in flight at exit
    busy.set(Param.NUM_THREADS, 1); busy.set(Param.TILE_SIZE, 8)
    def slow(ev):
        import time
        if ev.event == FrameEvent.PROGRESS:
            time.sleep(0.005)
    busy.render_async(slow)
    class Cycle:                                         # a renderer in a reference cycle
        pass
    c = Cycle(); c.self = c; c.r = isocast.Renderer(index)
    c.r.render_async(lambda ev: None)
    del c
    {closes}
    print("exiting")
""")


@pytest.mark.parametrize("closes", ["", "vol.close(); index.close()",
                                    "vol.close(); index.close(); done.close(); idle.close()"])
def test_interpreter_exit_with_live_objects(closes):
    have_numpy = importlib.util.find_spec("numpy") is not None
    r = run_python(EXIT_SCRIPT.format(numpy=have_numpy, closes=closes))
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "exiting"
    assert r.stderr == ""


def test_exit_after_the_last_python_reference_went_in_a_callback():
    # The renderer's last reference is dropped by its own frame's DONE event,
    # on the library thread; then the interpreter exits at once.
    code = textwrap.dedent("""
        import isocast
        v = isocast.Volume.generate(isocast.Generator.SPHERE, 16)
        r = isocast.Renderer(isocast.Index(v))
        v.close()
        holder = [r]
        def cb(ev):
            if ev.event == isocast.FrameEvent.DONE:
                holder.clear()
        r.render_async(cb)
        del r
        print("ok")
    """)
    for _ in range(3):
        res = run_python(code)
        assert res.returncode == 0 and res.stdout.strip() == "ok" and res.stderr == "", res.stderr


def test_without_numpy():
    code = textwrap.dedent("""
        import struct, isocast
        from isocast import Channel, Param, FrameEvent, ScalarType
        assert isocast._np is None
        try:
            isocast.Volume.from_array([[[1.0]]])
        except ImportError as e:
            assert "numpy" in str(e)
        else:
            raise AssertionError("from_array without numpy")
        data = struct.pack("512f", *[float(i % 8) for i in range(512)])
        v = isocast.Volume.from_buffer(data, 8, ScalarType.F32)
        assert v.info().dims == (8, 8, 8) and v.value(7, 0, 0) == 7.0
        r = isocast.Renderer(isocast.Index(v))
        r.set(Param.IMAGE_WIDTH, 20); r.set(Param.IMAGE_HEIGHT, 10)
        r.set(Param.ISOVALUE, 3.5)
        got = {}
        def cb(ev):
            if ev.event == FrameEvent.DONE:
                got["color"], got["depth"] = ev.color(), ev.depth()
        r.render(cb)
        color, depth = r.read(Channel.COLOR), r.read(Channel.DEPTH)
        assert type(color) is bytes and len(color) == 20 * 10 * 4
        assert type(depth) is bytes and len(depth) == 20 * 10 * 4
        assert got["color"] == color and got["depth"] == depth
        assert color == r.read_bytes(Channel.COLOR)
        print("ok")
    """)
    r = run_python(code, block_numpy=True)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "ok"
