"""isocast.render(): a numpy array in, an RGBA image out, in one call; and
Renderer._repr_png_ for Jupyter."""
import gc
import os
import sys
import weakref

import pytest

import isocast
from isocast import Channel, IsocastError, Param, Status
from conftest import configure

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "tools", "tests"))
import pngread  # noqa: E402  (the tests' one PNG reader, independent of libpng)

np = pytest.importorskip("numpy")

N = 24
RADIUS = 7.0


def _sphere(n=N, radius=RADIUS, centre=None):
    """f = radius - distance to the centre: the isosurface f = 0 is a sphere."""
    z, y, x = np.mgrid[0:n, 0:n, 0:n].astype("float64")
    cx, cy, cz = centre or ((n - 1) / 2.0,) * 3
    return (radius - np.sqrt((x - cx) ** 2 + (y - cy) ** 2 + (z - cz) ** 2)).astype("float32")


def test_render_returns_an_rgba_image_of_the_sphere():
    a = _sphere()
    before = a.copy()
    img = isocast.render(a, 0.0, size=(40, 30), view=(90, 0, 1),
                         params={Param.NUM_THREADS: 2})
    assert isinstance(img, np.ndarray) and img.shape == (30, 40, 4) and img.dtype == np.uint8
    assert img.flags.c_contiguous and img.flags.writeable
    assert img[15, 20, 3] == 255 and img[15, 20, :3].any()    # the centre hits the sphere
    for y, x in ((0, 0), (0, 39), (29, 0), (29, 39)):           # the corners see background
        assert tuple(img[y, x]) == (0, 0, 0, 0)
    assert np.array_equal(a, before)                            # the input is never written
    assert not isocast._borrowed                                # and no longer lent


def test_render_matches_the_renderer_it_stands_for():
    a = _sphere(centre=(10.0, 12.0, 13.0))
    img = isocast.render(a, 0.5, spacing=(1, 1, 2), size=32, view=(45, 20, 1.5))
    with isocast.Volume.from_array(a, spacing=(1, 1, 2), copy=True) as v, \
            isocast.Index(v) as x, isocast.Renderer(x) as r:
        r.set(Param.IMAGE_WIDTH, 32)
        r.set(Param.IMAGE_HEIGHT, 32)
        r.set(Param.ISOVALUE, 0.5)
        r.set_orbit(45, 20, 1.5)
        r.render()
        assert np.array_equal(img, r.read(Channel.COLOR))


def test_views_orbit_and_eye_target_up():
    a = _sphere(centre=(8.0, 11.5, 11.5))            # off centre along x
    c = (11.5, 11.5, 11.5)
    # looking down the x axis from +x and from -x: the sphere is nearer in one
    plus = isocast.render(a, 0.0, size=32, view={"eye": (60, c[1], c[2]), "target": c,
                                                  "up": (0, 0, 1), "fovy": 30})
    minus = isocast.render(a, 0.0, size=32, view={"eye": (-36, c[1], c[2]), "target": c,
                                                   "up": (0, 0, 1), "fovy": 30})
    hits_plus, hits_minus = (plus[..., 3] == 255).sum(), (minus[..., 3] == 255).sum()
    assert hits_plus > 0 and hits_minus > hits_plus    # nearer from -x: larger on screen
    orbit = isocast.render(a, 0.0, size=32, view=(90, 0))
    orbit3 = isocast.render(a, 0.0, size=32, view=(90, 0, 1))
    default = isocast.render(a, 0.0, size=32)
    explicit_default = isocast.render(a, 0.0, size=32, view=(60, 30, 1))
    assert np.array_equal(orbit, orbit3) and np.array_equal(default, explicit_default)
    assert not np.array_equal(orbit, default)


def test_render_takes_a_volume_and_copies_what_it_cannot_borrow():
    a = _sphere()
    with isocast.Volume.generate(isocast.Generator.SPHERE, N) as v:
        img = isocast.render(v, size=24)                # the generator's suggested isovalue
        assert img[12, 12, 3] == 255 and not v.closed   # the caller's volume stays open
    f = np.asfortranarray(a)                            # cannot be read in place: copied
    assert np.array_equal(isocast.render(f, 0.0, size=24), isocast.render(a, 0.0, size=24))
    ints = (a * 10).astype("int32")                     # converted to float64
    assert isocast.render(ints, 0.0, size=24)[12, 12, 3] == 255


def test_render_lets_go_of_the_array():
    a = _sphere()
    alive = weakref.ref(a)
    isocast.render(a, 0.0, size=16)
    del a
    gc.collect()
    assert alive() is None and not isocast._borrowed


def test_render_argument_errors():
    a = _sphere()
    with pytest.raises(ValueError):
        isocast.render(a, 0.0, view={"eye": (1, 2, 3), "centre": (0, 0, 0)})
    with pytest.raises(ValueError):
        isocast.render(a, 0.0, view=(1, 2, 3, 4))
    with pytest.raises(TypeError):
        isocast.render(a, 0.0, view="front")
    with pytest.raises(TypeError):
        isocast.render(a, "0.5")
    with pytest.raises(TypeError):
        isocast.render(a, 0.0, size=True)
    with pytest.raises(ValueError):
        isocast.render(a[0], 0.0)                       # 2D
    with isocast.Volume.generate(isocast.Generator.SPHERE, 8) as v, pytest.raises(ValueError):
        isocast.render(v, spacing=(1, 1, 1))
    with pytest.raises(IsocastError) as e:
        isocast.render(a, 0.0, size=0)
    assert e.value.code == Status.INVALID_ARGUMENT
    with pytest.raises(IsocastError) as e:
        isocast.render(a, 0.0, view=(60, 30, 0))        # zoom must be positive
    assert e.value.code == Status.INVALID_ARGUMENT
    assert not isocast._borrowed                        # failures let go of the array too


# ---- Jupyter -----------------------------------------------------------------------
def _decode_png(data):
    """(width, height, RGBA bytes) of an 8-bit RGBA PNG, decoded without libpng
    (tools/tests/pngread.py, the tests' one PNG reader)."""
    im = pngread.decode(data)
    assert (im.depth, im.channels) == (8, 4)
    return im.width, im.height, b"".join(bytes(r) for r in im.rows)


def test_repr_png_is_the_last_finished_frame(renderer):
    r = configure(renderer, 36, 20)
    assert r._repr_png_() is None                       # no frame yet: the text repr shows
    r.render()
    data = r._repr_png_()
    assert isinstance(data, bytes) and data[:8] == b"\x89PNG\r\n\x1a\n"
    w, h, pixels = _decode_png(data)
    assert (w, h) == (36, 20)
    assert pixels == r.read_bytes(Channel.COLOR)        # exactly the frame's pixels
    assert any(pixels[3::4])                            # and something was hit
    configure(r, 12, 10)                                # staged only: still the last frame
    assert _decode_png(r._repr_png_())[:2] == (36, 20)
    r.render()
    assert _decode_png(r._repr_png_())[:2] == (12, 10)
    r.close()
    assert r._repr_png_() is None and "closed" in repr(r)


def test_repr_png_while_a_frame_is_in_flight(renderer):
    r = configure(renderer, 32, 32, threads=1)
    seen = []

    def cb(ev):
        if ev.event == isocast.FrameEvent.PROGRESS and len(seen) < frames[0]:
            seen.append(r._repr_png_())                 # from the frame's own callback

    frames = [1]
    r.render(cb)                                        # the first frame: none finished yet
    frames[0] = 2
    r.render(cb)                                        # the second: the first is finished
    assert seen == [None, None]                         # but a frame in flight shows nothing
    assert _decode_png(r._repr_png_())[:2] == (32, 32)
