"""Bad input is refused before it reaches C: NUL bytes in paths, strings for
numbers, bools for counts, and numpy buffers moved or unmapped behind numpy's
back after they were lent to a volume."""
import fractions
import os
import struct

import pytest

import isocast
from isocast import Generator, IsocastError, Light, IsoSurface, Param, ScalarType
from conftest import configure

NRRD = (b"NRRD0004\ntype: float\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n"
        b"endian: little\n\n" + struct.pack("<8f", *range(8)))


# ---- NUL bytes in paths ------------------------------------------------------------
def _nul_paths(base):
    """The same path with a NUL after its first part, as str, bytes and PathLike."""
    s = str(base) + "\0ignored"
    return [s, os.fsencode(s), _PathLike(s)]


class _PathLike(object):
    def __init__(self, p):
        self.p = p

    def __fspath__(self):
        return self.p


def test_nul_in_a_load_path_is_refused(tmp_path):
    good = tmp_path / "a"
    good.write_bytes(NRRD)
    assert isocast.Volume.load_nrrd(good).info().dims == (2, 2, 2)   # "a" itself loads
    for p in _nul_paths(good):                       # C would have opened "a"
        with pytest.raises(ValueError, match="null byte"):
            isocast.Volume.load_nrrd(p)
    raw = tmp_path / "r"
    raw.write_bytes(struct.pack("<8f", *range(8)))
    assert isocast.Volume.load_raw(raw, 2, ScalarType.F32).value(1, 1, 1) == 7.0
    for p in _nul_paths(raw):
        with pytest.raises(ValueError, match="null byte"):
            isocast.Volume.load_raw(p, 2, ScalarType.F32)


def test_nul_in_a_write_path_is_refused(tmp_path, renderer):
    renderer.render()
    for method in (renderer.write_png, renderer.write_depth_png):
        target = tmp_path / ("out_" + method.__name__)
        for p in _nul_paths(target):
            with pytest.raises(ValueError, match="null byte"):
                method(p)
            assert not target.exists()               # nothing written under the cut name
        method(target)                               # the path without the NUL works
        assert target.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_a_path_of_the_wrong_type_is_refused(tmp_path, renderer):
    with pytest.raises(TypeError):
        isocast.Volume.load_nrrd(42)
    renderer.render()
    with pytest.raises(TypeError):
        renderer.write_png(None)


# ---- numbers ------------------------------------------------------------------------
FLOAT_PARAMS = [Param.ISOVALUE, Param.AMBIENT, Param.CAMERA_FOVY, Param.SPECULAR]
INT_PARAMS = [Param.IMAGE_WIDTH, Param.NUM_THREADS, Param.TILE_SIZE, Param.AO_SAMPLES]
SWITCH_PARAMS = [Param.HYBRID_ADAPTIVE, Param.CLIP_BOX, Param.CLIP_CAP, Param.BACKGROUND_GRADIENT]


@pytest.mark.parametrize("param", FLOAT_PARAMS)
@pytest.mark.parametrize("value", ["0.5", b"0.5", True, False, None, [0.5]])
def test_a_float_param_refuses_non_numbers(renderer, param, value):
    before = renderer.get(param)
    with pytest.raises(TypeError):
        renderer.set(param, value)
    assert renderer.get(param) == before             # nothing was staged


@pytest.mark.parametrize("param", INT_PARAMS)
@pytest.mark.parametrize("value", [True, False, "16", 16.0, None])
def test_an_int_param_refuses_bools_strings_and_floats(renderer, param, value):
    before = renderer.get(param)
    with pytest.raises(TypeError):
        renderer.set(param, value)
    assert renderer.get(param) == before


def test_numpy_scalars_and_other_reals_are_numbers(renderer):
    np = pytest.importorskip("numpy")
    r = renderer
    r.set(Param.AMBIENT, np.float32(0.25))
    assert r.get(Param.AMBIENT) == 0.25
    r.set(Param.AMBIENT, fractions.Fraction(3, 8))
    assert r.get(Param.AMBIENT) == 0.375
    r.set(Param.ISOVALUE, np.float64(0.125))
    assert r.get(Param.ISOVALUE) == 0.125
    r.set(Param.ISOVALUE, np.int16(2))                 # an integer is a real number
    assert r.get(Param.ISOVALUE) == 2.0
    r.set(Param.IMAGE_WIDTH, np.int64(36))
    r.set(Param.NUM_THREADS, np.uint8(1))
    assert r.get(Param.IMAGE_WIDTH) == 36 and r.get(Param.NUM_THREADS) == 1
    r.set(Param.SURFACE_COLOR, np.array([0.5, 0.25, 1.0], dtype=np.float32))
    assert r.get(Param.SURFACE_COLOR) == (0.5, 0.25, 1.0)
    r.set_orbit(np.float32(45), np.int32(10), np.float64(2))
    with pytest.raises(TypeError):
        r.set(Param.IMAGE_WIDTH, np.bool_(True))
    with pytest.raises(TypeError):
        r.set(Param.AMBIENT, np.bool_(False))


@pytest.mark.parametrize("param", SWITCH_PARAMS)
def test_switch_params_take_bools(renderer, param):
    np = pytest.importorskip("numpy")
    r = renderer
    for value, expected in ((True, 1), (False, 0), (np.bool_(True), 1), (0, 0), (1, 1)):
        r.set(param, value)
        got = r.get(param)
        assert got == expected and type(got) is int
    with pytest.raises(TypeError):
        r.set(param, "1")
    with pytest.raises(TypeError):
        r.set(param, 1.0)


def test_vectors_refuse_strings(renderer):
    r = renderer
    before = r.get(Param.CAMERA_EYE)
    for value in ("123", ("1", 2, 3), (1, 2, None), (True, 0, 0), b"abc"):
        with pytest.raises(TypeError):
            r.set(Param.CAMERA_EYE, value)
    assert r.get(Param.CAMERA_EYE) == before
    with pytest.raises(TypeError):
        r.set_orbit("30", 0)
    with pytest.raises(TypeError):
        r.set_orbit(30, 0, True)
    with pytest.raises(TypeError):
        r.set_clip_planes([("1", 0, 0, 0)])
    with pytest.raises(TypeError):
        r.wait(timeout="1")


def test_scene_objects_refuse_strings_and_bad_switches():
    with pytest.raises(TypeError):
        IsoSurface("0.5")
    with pytest.raises(TypeError):
        IsoSurface(0.5, opacity="1")
    with pytest.raises(TypeError):
        IsoSurface(0.5, color="rgb")
    with pytest.raises(TypeError):
        Light.directional(("1", 0, 0))
    with pytest.raises(TypeError):
        Light.headlight(cast_shadows="yes")
    with pytest.raises(ValueError):
        Light.headlight(cast_shadows=2)
    assert Light.headlight(cast_shadows=1).cast_shadows is True
    assert Light.headlight(cast_shadows=False).cast_shadows is False
    with pytest.raises(TypeError):
        Light(type=True)


def test_volume_and_index_arguments_refuse_bools_and_strings(volume):
    for kwargs in ({"dims": True}, {"dims": (8, 8, True)}, {"dims": "8"}, {"seed": True},
                   {"num_threads": True}, {"params": ["1"]}, {"params": [True]},
                   {"dims": 8.0}):
        with pytest.raises(TypeError):
            isocast.Volume.generate(Generator.SPHERE, **kwargs)
    with pytest.raises(TypeError):
        isocast.Index(volume, block_size=True)
    with pytest.raises(TypeError):
        volume.value(True, 0, 0)
    with pytest.raises(TypeError):
        isocast.Volume.from_buffer(b"\0" * 8, 2, True)
    np = pytest.importorskip("numpy")
    with pytest.raises(TypeError):
        isocast.Volume.from_array(np.zeros((2, 2, 2), "f4"), spacing=("1", 1, 1))
    v = isocast.Volume.generate(Generator.SPHERE, np.int64(8), seed=np.uint64(3),
                                params=[np.float32(0.5)])
    assert v.info().dims == (8, 8, 8)


# ---- numpy buffers changed behind numpy's back -------------------------------------------
def _sphere(np, n=16):
    z, y, x = np.mgrid[0:n, 0:n, 0:n].astype("float32")
    c = (n - 1) / 2.0
    return 0.4 * n - np.sqrt((x - c) ** 2 + (y - c) ** 2 + (z - c) ** 2)


def test_a_lent_array_resized_behind_numpys_back_is_refused():
    np = pytest.importorskip("numpy")
    a = np.ascontiguousarray(_sphere(np))
    v = isocast.Volume.from_array(a)
    assert v.info().borrowed == 1
    r = configure(isocast.Renderer(isocast.Index(v)), 16, 16)
    r.set(Param.ISOVALUE, 0.0)
    r.render()
    a.resize((64, 64, 64), refcheck=False)           # numpy moves (reallocates) the data
    with pytest.raises(ValueError, match="resized"):
        r.render()
    with pytest.raises(ValueError, match="resized"):
        isocast.Index(v)
    with pytest.raises(ValueError, match="resized"):
        v.value(0, 0, 0)
    assert v.info().dims == (16, 16, 16)             # reads no samples: still fine
    r.close()
    v.close()
    # a copied volume does not care
    b = np.ascontiguousarray(_sphere(np))
    with isocast.Volume.from_array(b, copy=True) as w:
        b.resize((64, 64, 64), refcheck=False)
        with isocast.Index(w) as x, configure(isocast.Renderer(x), 16, 16) as r2:
            r2.set(Param.ISOVALUE, 0.0)
            r2.render()


def test_a_lent_memmap_closed_behind_numpys_back_is_refused(tmp_path):
    np = pytest.importorskip("numpy")
    m = np.memmap(tmp_path / "v.f32", dtype="float32", mode="w+", shape=(16, 16, 16))
    m[:] = _sphere(np)
    v = isocast.Volume.from_array(m)
    assert v.info().borrowed == 1                    # read in place from the mapping
    x = isocast.Index(v)
    r = configure(isocast.Renderer(x), 16, 16)
    r.set(Param.ISOVALUE, 0.0)
    r.render()
    assert r.read(isocast.Channel.COLOR)[8, 8, 3] == 255
    m._mmap.close()                                  # unmaps the file; numpy does not know
    with pytest.raises(ValueError, match="closed"):
        r.render()
    with pytest.raises(ValueError, match="closed"):
        isocast.Index(v)
    with pytest.raises(ValueError, match="closed"):
        v.value(1, 1, 1)
    for o in (r, x, v):
        o.close()
    assert not isocast._borrowed


def test_an_error_before_a_frame_is_not_an_isocast_error():
    # the checks run before the library is called: nothing is left half done
    np = pytest.importorskip("numpy")
    a = np.ascontiguousarray(_sphere(np))
    with isocast.Volume.from_array(a) as v, isocast.Index(v) as x, \
            configure(isocast.Renderer(x), 16, 16) as r:
        a.resize((2, 2, 2), refcheck=False)
        fid = r.frame_id
        with pytest.raises(ValueError) as e:
            r.render()
        assert not isinstance(e.value, IsocastError) and r.frame_id == fid
