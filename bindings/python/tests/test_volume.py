"""Volumes: numpy (borrowed and copied), buffers, generators, loaders, info,
values and their errors; indices."""
import gc
import math
import struct
import sys
import weakref

import pytest

import isocast
from isocast import Generator, IsocastError, ScalarType, Status
from conftest import configure


def _err(excinfo, code):
    e = excinfo.value
    assert e.code == code, e
    assert e.status == isocast.status_name(code)
    assert e.message
    return e


# ---- numpy ---------------------------------------------------------------------------
@pytest.mark.parametrize("dtype,stype", [("uint8", ScalarType.U8), ("uint16", ScalarType.U16),
                                         ("int16", ScalarType.I16), ("float32", ScalarType.F32),
                                         ("float64", ScalarType.F64)])
def test_from_array_borrows_contiguous_supported_dtypes(dtype, stype):
    np = pytest.importorskip("numpy")
    a = (np.arange(5 * 4 * 3) % 100).astype(dtype).reshape(5, 4, 3)      # (nz, ny, nx)
    with isocast.Volume.from_array(a, spacing=(1, 2, 3), origin=(-1, 0, 1)) as v:
        info = v.info()
        assert info.borrowed == 1
        assert info.dims == (3, 4, 5) and info.type == stype
        assert info.spacing == (1.0, 2.0, 3.0) and info.origin == (-1.0, 0.0, 1.0)
        assert info.sample_bytes == a.nbytes
        assert v.value(2, 1, 4) == float(a[4, 1, 2])        # x fastest
        assert info.value_min == float(a.min()) and info.value_max == float(a.max())
        assert math.isnan(info.suggested_isovalue) and info.nonfinite_count == 0


def _sphere(np, n=20, dtype="float32"):
    z, y, x = np.mgrid[0:n, 0:n, 0:n].astype("float64")
    c = (n - 1) / 2.0
    return (0.4 * n - np.sqrt((x - c) ** 2 + (y - c) ** 2 + (z - c) ** 2)).astype(dtype)


def _render(volume, w=40, h=32):
    with isocast.Index(volume) as x, isocast.Renderer(x) as r:
        configure(r, w, h)
        r.set(isocast.Param.ISOVALUE, 0.0)
        r.render()
        return r.read(isocast.Channel.COLOR), r.read(isocast.Channel.DEPTH)


def test_borrowed_array_is_kept_alive_and_released_once():
    np = pytest.importorskip("numpy")
    a = _sphere(np)
    expected = _render(isocast.Volume.from_array(a, copy=True))
    alive = weakref.ref(a)
    v = isocast.Volume.from_array(a)
    x = isocast.Index(v)
    r = configure(isocast.Renderer(x), 40, 32)
    r.set(isocast.Param.ISOVALUE, 0.0)
    assert v.info().borrowed == 1
    refs = sys.getrefcount(a)
    del a
    gc.collect()
    assert alive() is not None                    # the volume keeps the array
    r.render()
    color, depth = r.read(isocast.Channel.COLOR), r.read(isocast.Channel.DEPTH)
    assert (color == expected[0]).all() and np.array_equal(depth, expected[1])
    assert color[..., 3].any()                    # something was hit
    v.close()
    x.close()
    gc.collect()
    assert alive() is not None                    # the renderer still holds the volume
    r.render()
    r.close()
    gc.collect()
    assert alive() is None                        # release_fn ran: the array is gone
    assert refs >= 2 and not isocast._borrowed


def test_failed_create_does_not_keep_the_array():
    np = pytest.importorskip("numpy")
    a = np.zeros((0, 3, 3), dtype="float32")
    alive = weakref.ref(a)
    with pytest.raises(IsocastError) as e:
        isocast.Volume.from_array(a)
    _err(e, Status.INVALID_ARGUMENT)
    del a, e                                      # the traceback refers to the array too
    gc.collect()
    assert alive() is None and not isocast._borrowed


@pytest.mark.parametrize("make", [
    lambda np, a: a[:, :, ::2],                          # not contiguous
    lambda np, a: np.asfortranarray(a),                  # F order
    lambda np, a: a.astype(">f4"),                       # not native-endian
    lambda np, a: a.astype("float16"),                   # unsupported dtypes: converted
    lambda np, a: a.astype("int32"),
    lambda np, a: a.astype("int8"),
    lambda np, a: a.astype("uint32"),
    lambda np, a: a > 0,
])
def test_from_array_copies_otherwise(make):
    np = pytest.importorskip("numpy")
    base = (np.arange(6 * 5 * 8, dtype="float32") % 7 - 3).reshape(6, 5, 8)
    a = make(np, base)
    with isocast.Volume.from_array(a) as v:
        info = v.info()
        assert info.borrowed == 0
        assert info.dims == a.shape[::-1]
        for (z, y, x) in [(0, 0, 0), (5, 4, a.shape[2] - 1), (3, 2, 1)]:
            assert v.value(x, y, z) == float(a[z, y, x])
    with pytest.raises(ValueError):
        isocast.Volume.from_array(a, copy=False)


def test_from_array_conversions():
    np = pytest.importorskip("numpy")
    a = np.ones((2, 2, 2))
    cases = {"bool": ScalarType.U8, "int8": ScalarType.I16, "uint32": ScalarType.F64,
             "int64": ScalarType.F64, "float16": ScalarType.F32}
    for dtype, stype in cases.items():
        with isocast.Volume.from_array(a.astype(dtype)) as v:
            assert v.info().type == stype, dtype
    with pytest.raises(TypeError):
        isocast.Volume.from_array(a.astype("complex64"))
    with pytest.raises(ValueError):
        isocast.Volume.from_array(np.ones((2, 2)))


def test_from_array_copy_true_and_nonfinite():
    np = pytest.importorskip("numpy")
    a = np.ones((3, 3, 3), dtype="float64")
    a[1, 1, 1] = np.nan
    a[0, 0, 0] = np.inf
    with isocast.Volume.from_array(a, copy=True) as v:
        info = v.info()
        assert info.borrowed == 0 and info.nonfinite_count == 2
        assert math.isnan(v.value(1, 1, 1))


# ---- buffers, generators, loaders --------------------------------------------------------
def test_from_buffer_copies_without_numpy():
    samples = [float(i) for i in range(4 * 3 * 2)]
    for data in (struct.pack("24f", *samples), bytearray(struct.pack("24f", *samples))):
        with isocast.Volume.from_buffer(data, (4, 3, 2), ScalarType.F32) as v:
            info = v.info()
            assert info.dims == (4, 3, 2) and info.borrowed == 0
            assert v.value(3, 2, 1) == 23.0 and v.value(1, 1, 0) == 5.0
    with pytest.raises(IsocastError) as e:
        isocast.Volume.from_buffer(b"\0" * 8, (4, 3, 2), ScalarType.F32)
    assert "data_size" in _err(e, Status.INVALID_ARGUMENT).message
    with pytest.raises(IsocastError) as e:
        isocast.Volume.from_buffer(b"\0" * 8, (2, 2, 2), 42)
    _err(e, Status.UNSUPPORTED)
    with pytest.raises(IsocastError) as e:
        isocast.Volume.from_buffer(b"\0" * 8, (2, 2, 2), ScalarType.U8, spacing=(1, -1, 1))
    _err(e, Status.INVALID_ARGUMENT)


@pytest.mark.parametrize("gen", list(Generator))
def test_generate_every_generator(gen):
    with isocast.Volume.generate(gen, (12, 10, 8), num_threads=1, seed=3) as v:
        info = v.info()
        assert info.dims == (12, 10, 8)
        expected = {Generator.TURBULENCE: ScalarType.U8,
                    Generator.HEAD_PHANTOM: ScalarType.U16}.get(gen, ScalarType.F32)
        assert info.type == expected and not math.isnan(info.suggested_isovalue)


def test_generate_options_and_errors():
    with isocast.Volume.generate(Generator.SPHERE, 8, scalar_type=ScalarType.U16,
                                 params=[3.0]) as v:
        assert v.info().type == ScalarType.U16 and v.info().dims == (8, 8, 8)
    with isocast.Volume.generate(Generator.MARSCHNER_LOBB) as v:
        assert v.info().dims == (64, 64, 64)          # 0 => 64
    with pytest.raises(IsocastError) as e:
        isocast.Volume.generate(99, 8)
    _err(e, Status.UNSUPPORTED)
    with pytest.raises(IsocastError) as e:
        isocast.Volume.generate(Generator.SPHERE, 8, scalar_type=77)
    _err(e, Status.UNSUPPORTED)
    with pytest.raises(ValueError):
        isocast.Volume.generate(Generator.SPHERE, (8, 8))
    with pytest.raises(ValueError):
        isocast.Volume.generate(Generator.SPHERE, 8, params=[1, 2, 3, 4, 5])


def test_load_raw(tmp_path):
    samples = list(range(3 * 4 * 5))
    path = tmp_path / "v.raw"
    path.write_bytes(b"HDR!" + struct.pack(">60H", *samples))
    with isocast.Volume.load_raw(path, (3, 4, 5), ScalarType.U16, endian=isocast.Endian.BIG,
                                 header_offset=4, spacing=(0.5, 0.5, 2)) as v:
        info = v.info()
        assert info.dims == (3, 4, 5) and info.spacing == (0.5, 0.5, 2.0)
        assert v.value(2, 3, 4) == 59.0 and v.value(1, 0, 1) == 13.0
    with pytest.raises(IsocastError) as e:
        isocast.Volume.load_raw(str(path), (30, 4, 5), ScalarType.U16)
    _err(e, Status.FORMAT)
    with pytest.raises(IsocastError) as e:
        isocast.Volume.load_raw(tmp_path / "missing.raw", (3, 4, 5), ScalarType.U16)
    assert "missing.raw" in _err(e, Status.IO).message
    with pytest.raises(IsocastError) as e:
        isocast.Volume.load_raw(path, (3, 4, 5), ScalarType.U16, endian=9)
    _err(e, Status.INVALID_ARGUMENT)


def test_load_nrrd(tmp_path):
    path = tmp_path / "v.nrrd"
    header = (b"NRRD0004\ntype: float\ndimension: 3\nsizes: 4 3 2\nencoding: raw\n"
              b"endian: little\nspacings: 1 1 2\n\n")
    path.write_bytes(header + struct.pack("<24f", *[i / 2.0 for i in range(24)]))
    with isocast.Volume.load_nrrd(path) as v:
        info = v.info()
        assert info.dims == (4, 3, 2) and info.type == ScalarType.F32
        assert info.spacing == (1.0, 1.0, 2.0) and v.value(3, 2, 1) == 11.5
    bad = tmp_path / "bad.nrrd"
    bad.write_bytes(b"not a nrrd\n")
    with pytest.raises(IsocastError) as e:
        isocast.Volume.load_nrrd(bad)
    _err(e, Status.FORMAT)
    with pytest.raises(IsocastError) as e:
        isocast.Volume.load_nrrd(tmp_path / "missing.nrrd")
    _err(e, Status.IO)


def test_value_errors(volume):
    assert 0.0 <= volume.value(0, 0, 0) <= 1.0
    with pytest.raises(IsocastError) as e:
        volume.value(24, 0, 0)
    assert "outside" in _err(e, Status.INVALID_ARGUMENT).message
    with pytest.raises(OverflowError):
        volume.value(-1, 0, 0)


# ---- index ---------------------------------------------------------------------------
def test_index_build_and_info(volume):
    with isocast.Index(volume) as x:                      # NULL desc: defaults
        info = x.info()
        assert info.block_size == 4 and info.blocks == (6, 6, 6) and info.num_blocks == 216
        assert info.sample_bytes == volume.info().sample_bytes
        assert info.index_bytes > 0 and info.build_ms >= 0 and info.bono_depth >= 1
    with isocast.Index.build(volume, block_size=8, num_threads=1) as x:
        assert x.info().block_size == 8 and x.info().blocks == (3, 3, 3)


def test_index_errors(volume):
    with pytest.raises(IsocastError) as e:
        isocast.Index(volume, block_size=5)
    assert "block_size" in _err(e, Status.INVALID_ARGUMENT).message
    with pytest.raises(IsocastError) as e:
        isocast.Index(volume, num_threads=1000)
    _err(e, Status.INVALID_ARGUMENT)
    with pytest.raises(TypeError):
        isocast.Index("not a volume")
    with pytest.raises(TypeError):
        isocast.Renderer(volume)
    with pytest.raises(TypeError):
        isocast.Volume(None)
