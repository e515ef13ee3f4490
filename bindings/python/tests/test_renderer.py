"""Renderer: typed parameters, frames (blocking, async, cancel, timeouts),
callbacks, outputs and their errors."""
import struct
import threading
import time
import zlib

import pytest

import isocast
from isocast import Channel, FrameEvent, IsocastError, Param, RenderMode, Status
from conftest import H, W, configure


def _err(excinfo, code):
    e = excinfo.value
    assert e.code == code, e
    assert e.status == isocast.status_name(code) and e.message
    return e


def _png_size(path):
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    w, h, depth, color = struct.unpack(">IIBB", data[16:26])
    return w, h, depth, color


# ---- parameters ------------------------------------------------------------------------
def test_every_param_round_trips(renderer):
    """get() of each parameter goes through the getter of its type (a wrong
    type would be UNSUPPORTED), and set(get()) is accepted."""
    for p in Param:
        value = renderer.get(p)
        renderer.set(p, value)
        assert renderer.get(p) == value, p


def test_typed_set_get(renderer):
    r = renderer
    r.set(Param.ISOVALUE, 0.123456789012)
    assert r.get(Param.ISOVALUE) == 0.123456789012          # double: no float rounding
    r.set(Param.CAMERA_FOVY, 45)
    assert r.get(Param.CAMERA_FOVY) == 45.0
    r.set(Param.AMBIENT, 0.25)
    assert r.get(Param.AMBIENT) == 0.25
    r.set(Param.CAMERA_EYE, (1, 2, 3))
    assert r.get(Param.CAMERA_EYE) == (1.0, 2.0, 3.0)
    r.set(Param.BACKGROUND_COLOR, [0.5, 0.25, 0])
    assert r.get(Param.BACKGROUND_COLOR) == (0.5, 0.25, 0.0)
    r.set(Param.RENDER_MODE, RenderMode.HYBRID)
    mode = r.get(Param.RENDER_MODE)
    assert mode is RenderMode.HYBRID
    r.set(Param.CHANNELS, isocast.channel_mask(Channel.COLOR, Channel.NORMAL))
    assert r.get(Param.CHANNELS) == (1 << 1) | (1 << 3)
    r.set(Param.ISOVALUE, 3, type="float")                   # explicit type
    assert r.get(Param.ISOVALUE, type="float") == 3.0
    assert r.get(Param.ISOVALUE, type="double") == 3.0


def test_param_errors(renderer):
    r = renderer
    with pytest.raises(IsocastError) as e:
        r.set(Param.IMAGE_WIDTH, 0)
    assert "image size" in _err(e, Status.INVALID_ARGUMENT).message
    with pytest.raises(IsocastError) as e:
        r.set(Param.CAMERA_FOVY, 180)
    _err(e, Status.INVALID_ARGUMENT)
    with pytest.raises(IsocastError) as e:
        r.set(Param.ISOVALUE, float("nan"))
    _err(e, Status.INVALID_ARGUMENT)
    with pytest.raises(IsocastError) as e:
        r.set(Param.SURFACE_COLOR, (2, 0, 0))
    _err(e, Status.INVALID_ARGUMENT)
    with pytest.raises(IsocastError) as e:
        r.set(999, 1)                                        # unknown parameter
    _err(e, Status.UNSUPPORTED)
    with pytest.raises(IsocastError) as e:
        r.set(Param.ISOVALUE, 1, type="int")                 # wrong type
    _err(e, Status.UNSUPPORTED)
    with pytest.raises(IsocastError) as e:
        r.get(Param.CAMERA_EYE, type="float")
    _err(e, Status.UNSUPPORTED)
    with pytest.raises(IsocastError) as e:
        r.get(999, type="vec3")
    _err(e, Status.UNSUPPORTED)
    with pytest.raises(IsocastError) as e:
        r.set(999, 1.5)
    _err(e, Status.UNSUPPORTED)
    with pytest.raises(IsocastError) as e:
        r.set(999, (1, 2, 3))
    _err(e, Status.UNSUPPORTED)
    with pytest.raises(ValueError):
        r.get(999)                                           # type unknown to the binding
    with pytest.raises(ValueError):
        r.set(Param.ISOVALUE, 1, type="quaternion")
    with pytest.raises(TypeError):
        r.set(Param.IMAGE_WIDTH, 12.5)                       # int parameter, float value
    with pytest.raises(OverflowError):
        r.set(Param.IMAGE_WIDTH, 2 ** 40)
    with pytest.raises(ValueError):
        r.set(Param.CAMERA_EYE, (1, 2))


def test_set_orbit(renderer):
    r = renderer
    r.set_orbit(90, 0, 4)
    eye, target = r.get(Param.CAMERA_EYE), r.get(Param.CAMERA_TARGET)
    assert target == (11.5, 11.5, 11.5)
    assert abs(eye[1] - target[1]) < 1e-3 and abs(eye[2] - target[2]) < 1e-3 and eye[0] > 20
    assert r.get(Param.CAMERA_FOVY) < 30 and r.get(Param.CAMERA_PROJECTION) == 1
    with pytest.raises(IsocastError) as e:
        r.set_orbit(0, 0, 0)
    _err(e, Status.INVALID_ARGUMENT)
    with pytest.raises(IsocastError) as e:
        r.set_orbit(float("inf"), 0, 1)
    _err(e, Status.INVALID_ARGUMENT)


# ---- frames and outputs ----------------------------------------------------------------
def test_outputs_before_any_frame(renderer):
    for call in (lambda: renderer.read(Channel.COLOR), lambda: renderer.read_bytes(Channel.DEPTH),
                 renderer.stats, lambda: renderer.thread_stats(0),
                 lambda: renderer.write_png("never.png")):
        with pytest.raises(IsocastError) as e:
            call()
        assert "no finished frame" in _err(e, Status.INVALID_OPERATION).message
    with pytest.raises(IsocastError) as e:
        renderer.wait()                                      # frame 0 was never started
    _err(e, Status.INVALID_ARGUMENT)


def _same(a, b):
    """Equality of two channel reads: numpy arrays (bit for bit) or bytes."""
    if isinstance(a, bytes):
        return a == b
    return a.shape == b.shape and a.dtype == b.dtype and a.tobytes() == b.tobytes()


def test_render_write_and_output_errors(renderer, tmp_path):
    r = renderer
    r.set(Param.CHANNELS, isocast.channel_mask(*Channel))
    fid = r.render()
    assert fid == r.frame_id == 1
    for ch in Channel:
        data = r.read_bytes(ch)
        assert type(data) is bytes and len(data) == W * H * isocast.channel_pixel_size(ch)
    color = r.read(Channel.COLOR)
    assert _same(color, r.read(Channel.COLOR))
    assert (color if isinstance(color, bytes) else color.tobytes()) == r.read_bytes(Channel.COLOR)
    r.write_png(tmp_path / "c.png")
    r.write_depth_png(str(tmp_path / "d.png"))
    assert _png_size(tmp_path / "c.png") == (W, H, 8, 6)     # RGBA8
    assert _png_size(tmp_path / "d.png") == (W, H, 16, 0)    # 16-bit grey
    with pytest.raises(IsocastError) as e:
        r.write_png(tmp_path / "no-such-dir" / "c.png")
    _err(e, Status.IO)
    with pytest.raises(IsocastError) as e:
        r.write_depth_png(tmp_path / "no-such-dir" / "d.png")
    _err(e, Status.IO)
    with pytest.raises(IsocastError) as e:
        r.read(99)
    _err(e, Status.UNSUPPORTED)
    with pytest.raises(IsocastError) as e:
        r.read_bytes(0)
    _err(e, Status.UNSUPPORTED)


def test_read_numpy_arrays(renderer):
    np = pytest.importorskip("numpy")
    r = renderer
    r.set(Param.CHANNELS, isocast.channel_mask(*Channel))
    r.render()
    color, depth = r.read(Channel.COLOR), r.read(Channel.DEPTH)
    normal, cell = r.read(Channel.NORMAL), r.read(Channel.CELL)
    assert color.shape == (H, W, 4) and color.dtype == np.uint8
    assert depth.shape == (H, W) and depth.dtype == np.float32
    assert normal.shape == (H, W, 3) and normal.dtype == np.float32
    assert cell.shape == (H, W) and cell.dtype == np.uint32
    hit = np.isfinite(depth)
    assert hit.any() and (~hit).any()
    assert (color[..., 3][hit] == 255).all() and (color[..., 3][~hit] == 0).all()
    assert (cell[~hit] == 0xFFFFFFFF).all() and (cell[hit] < 23 ** 3).all()
    assert np.allclose(np.linalg.norm(normal[hit], axis=1), 1, atol=1e-3)
    assert (normal[~hit] == 0).all()
    for ch, arr in ((Channel.COLOR, color), (Channel.DEPTH, depth), (Channel.NORMAL, normal),
                    (Channel.CELL, cell)):
        assert r.read_bytes(ch) == arr.tobytes()


def test_channel_not_rendered(renderer, tmp_path):
    renderer.set(Param.CHANNELS, isocast.channel_mask(Channel.DEPTH))
    renderer.render()
    for call in (lambda: renderer.read(Channel.COLOR), lambda: renderer.read(Channel.NORMAL),
                 lambda: renderer.write_png(tmp_path / "x.png")):
        with pytest.raises(IsocastError) as e:
            call()
        assert "CHANNELS" in _err(e, Status.INVALID_OPERATION).message
    renderer.write_depth_png(tmp_path / "d.png")
    assert len(renderer.read_bytes(Channel.DEPTH)) == W * H * 4


def test_stats_and_thread_stats(renderer):
    renderer.render()
    s = renderer.stats()
    assert s["frame_id"] == 1 and (s["width"], s["height"]) == (W, H)
    assert s["num_threads"] == 2 and s["render_mode"] is RenderMode.HYBRID
    assert s["hits"] + s["misses"] == s["rays_cast"] > 0
    assert s["time_total_ms"] >= s["time_phase2_ms"] >= 0
    assert "size" not in s and set(s) >= {"evaluations", "lists_full", "resumed"}
    per = [renderer.thread_stats(i) for i in range(s["num_threads"])]
    assert sum(t["rays_cast"] for t in per) == s["rays_cast"]
    assert sum(t["hits"] for t in per) == s["hits"]
    with pytest.raises(IsocastError) as e:
        renderer.thread_stats(2)
    _err(e, Status.INVALID_ARGUMENT)


def test_standard_and_hybrid_images_are_equal(renderer):
    r = renderer
    r.set(Param.CHANNELS, isocast.channel_mask(Channel.COLOR, Channel.DEPTH, Channel.CELL))
    images = {}
    for mode in RenderMode:
        r.set(Param.RENDER_MODE, mode)
        r.render()
        assert r.stats()["render_mode"] == mode
        images[mode] = [r.read_bytes(c) for c in (Channel.COLOR, Channel.DEPTH, Channel.CELL)]
    assert images[RenderMode.STANDARD] == images[RenderMode.HYBRID]
    assert r.stats()["blocks_projected"] > 0                 # hybrid Phase I ran


def test_render_async_wait_cancel(renderer):
    r = renderer
    fid = r.render_async()
    with pytest.raises(IsocastError) as e:
        r.render_async()                                     # one frame at a time...
    assert "in flight" in _err(e, Status.INVALID_OPERATION).message
    r.wait(fid)                                              # (unless it already finished)
    r.wait(fid)                                              # waiting twice is fine
    r.cancel(fid)                                            # not in flight: OK
    r.cancel()
    fid2 = r.render_async()
    assert fid2 == fid + 1
    r.wait(timeout=10)
    with pytest.raises(IsocastError) as e:
        r.wait(fid2 + 5)
    _err(e, Status.INVALID_ARGUMENT)


def _slow(event, delay=0.02):
    if event.event == FrameEvent.PROGRESS:
        time.sleep(delay)


def test_wait_timeout_then_cancel(renderer):
    r = configure(renderer, 64, 64, threads=1)
    r.set(Param.TILE_SIZE, 8)                                # 64 tiles, PROGRESS every 2
    fid = r.render_async(_slow)
    with pytest.raises(IsocastError) as e:
        r.wait(fid, timeout=0.05)
    _err(e, Status.TIMEOUT)
    r.cancel(fid)
    with pytest.raises(IsocastError) as e:
        r.wait(fid)
    assert "cancelled" in _err(e, Status.CANCELLED).message
    with pytest.raises(IsocastError):
        r.read(Channel.COLOR)                                # a cancelled frame is no frame
    r.render()
    assert len(r.read_bytes(Channel.COLOR)) == 64 * 64 * 4


# ---- callbacks -------------------------------------------------------------------------
def test_callback_progress_and_done(renderer):
    r = configure(renderer, 64, 64, threads=1)
    r.set(Param.RENDER_MODE, RenderMode.STANDARD)   # progress per tile (hybrid: per group)
    r.set(Param.TILE_SIZE, 8)
    events, threads, frames = [], set(), {}

    def cb(ev):
        threads.add(threading.get_ident())
        events.append((ev.event, ev.progress, ev.tiles_done, ev.tiles_total, ev.status))
        if ev.event == FrameEvent.DONE:
            frames["color"], frames["depth"] = ev.color(), ev.depth()
            frames["stats"] = ev.stats
            frames["event"] = ev
        else:
            assert ev.color() is None and ev.depth() is None and ev.stats is None
        assert (ev.width, ev.height) == (64, 64) and ev.frame_id >= 1

    fid = r.render(cb)
    assert threading.get_ident() not in threads               # a library thread
    kinds = [e[0] for e in events]
    assert kinds[-1] == FrameEvent.DONE and kinds.count(FrameEvent.DONE) == 1
    assert kinds.count(FrameEvent.PROGRESS) >= 8
    progress = [e[1] for e in events]
    assert progress == sorted(progress) and progress[-1] == 1.0
    assert events[-1][2] == events[-1][3] == 64 and events[-1][4] == Status.OK
    assert _same(frames["color"], r.read(Channel.COLOR))
    assert _same(frames["depth"], r.read(Channel.DEPTH))
    assert frames["stats"]["frame_id"] == fid and frames["stats"] == r.stats()
    with pytest.raises(RuntimeError):
        frames["event"].color()                                 # only valid during the call
    assert "DONE" in repr(frames["event"])


def test_callback_returning_true_cancels(renderer):
    r = configure(renderer, 64, 64, threads=1)
    r.set(Param.TILE_SIZE, 8)
    events = []

    def cb(ev):
        events.append(ev.event)
        return ev.event == FrameEvent.PROGRESS

    with pytest.raises(IsocastError) as e:
        r.render(cb)
    _err(e, Status.CANCELLED)
    assert events.count(FrameEvent.PROGRESS) == 1 and events[-1] == FrameEvent.DONE
    r.render(lambda ev: False)                                  # the next frame is fine
    assert r.stats()["frame_id"] == 2


def test_exception_in_callback_is_reraised(renderer):
    r = configure(renderer, 64, 64, threads=1)
    r.set(Param.TILE_SIZE, 8)
    calls = []

    class Boom(Exception):
        pass

    def cb(ev):
        calls.append(ev.event)
        raise Boom("from the callback")

    with pytest.raises(Boom, match="from the callback"):
        r.render(cb)
    assert calls == [FrameEvent.PROGRESS]                       # not called again after it
    with pytest.raises(IsocastError):
        r.stats()                                               # the frame was cancelled
    r.render()                                                  # the next render works
    assert r.stats()["frame_id"] == 2
    # raised on DONE: the frame itself succeeded, the exception still surfaces
    def on_done(ev):
        if ev.event == FrameEvent.DONE:
            raise KeyError("done")
    with pytest.raises(KeyError):
        r.render(on_done)
    assert r.stats()["frame_id"] == 3
    # async: raised by wait()
    fid = r.render_async(cb)
    with pytest.raises(Boom):
        r.wait(fid)
    with pytest.raises(IsocastError) as e:
        r.wait(fid)                                             # the error is reported once
    _err(e, Status.CANCELLED)


def test_callback_may_cancel_and_query_but_not_wait(renderer):
    r = configure(renderer, 64, 64, threads=1)
    r.set(Param.TILE_SIZE, 8)
    seen = {}

    def cb(ev):
        if ev.event == FrameEvent.PROGRESS and "wait" not in seen:
            try:
                r.wait(ev.frame_id)
            except IsocastError as e:
                seen["wait"] = e
            seen["width"] = r.get(Param.IMAGE_WIDTH)
            r.cancel(ev.frame_id)

    with pytest.raises(IsocastError) as e:
        r.render(cb)
    _err(e, Status.CANCELLED)
    assert seen["wait"].code == Status.INVALID_OPERATION and "deadlock" in seen["wait"].message
    assert seen["width"] == 64


def test_keyboard_interrupt_cancels_the_frame(renderer):
    import _thread
    r = configure(renderer, 64, 64, threads=1)
    r.set(Param.RENDER_MODE, RenderMode.STANDARD)   # progress per tile
    r.set(Param.TILE_SIZE, 8)
    state = {"n": 0}

    def cb(ev):
        state["n"] += 1
        if state["n"] == 1:
            _thread.interrupt_main()
        time.sleep(0.05)          # every event is slow: an uncancelled frame takes > 1.5 s

    with pytest.raises(KeyboardInterrupt):
        r.render(cb)
    # 64 tiles give up to 32 progress events and one DONE: the cancel cut it short
    assert state["n"] < 33
    r.render()                                                  # no frame left in flight
    assert r.stats()["frame_id"] == r.frame_id


def test_renderers_share_an_index_across_threads(index):
    results = {}

    def work(i):
        with configure(isocast.Renderer(index), 32, 24, threads=1) as r:
            r.set_orbit(30 * i, 45, 1)
            r.render(lambda ev: None)
            results[i] = zlib.crc32(r.read_bytes(Channel.COLOR))

    threads = [threading.Thread(target=work, args=(i,)) for i in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(results) == 3 and len(set(results.values())) == 3


def test_reads_never_mix_two_frames(renderer):
    """read() while another thread renders frames of another size returns one
    whole frame or fails (a frame in flight), never a mixture."""
    r = renderer
    refs = {}
    for size in ((32, 24), (48, 40)):
        configure(r, *size, threads=1)
        r.render()
        refs[size] = r.read_bytes(Channel.COLOR)
    stop = threading.Event()

    def render_loop():
        sizes = list(refs)
        i = 0
        while not stop.is_set():
            configure(r, *sizes[i % 2], threads=1)
            r.render()
            i += 1

    t = threading.Thread(target=render_loop)
    t.start()
    reads = busy = 0
    deadline = time.monotonic() + 0.3
    try:
        while time.monotonic() < deadline:
            try:
                data = r.read_bytes(Channel.COLOR)
            except IsocastError as e:
                assert e.code == Status.INVALID_OPERATION
                busy += 1
                continue
            assert data in refs.values()
            reads += 1
    finally:
        stop.set()
        t.join()
    assert reads > 0
