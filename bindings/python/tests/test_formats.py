"""Volume.load: NIfTI-1 and MetaImage files written here with struct, gzip and
zlib (real deflate streams, independent of isocast), the load options, the
info's format and flags, and the MNI152 template when it is on this machine."""
import gzip
import os
import random
import struct
import zlib

import pytest

import isocast
from isocast import FileFormat, VolumeFlag

DIMS = (7, 5, 4)


def values(n):
    """Deterministic int16 values of both signs."""
    return [((i * 7919) % 60001) - 30000 for i in range(n)]


def nifti_bytes(vals, big=False, sform=None, datatype=4, slope=0.0, inter=0.0):
    e = ">" if big else "<"
    h = bytearray(352)
    struct.pack_into(e + "i", h, 0, 348)
    struct.pack_into(e + "8h", h, 40, 3, *DIMS, 1, 1, 1, 1)
    struct.pack_into(e + "hh", h, 70, datatype, 16)
    struct.pack_into(e + "8f", h, 76, 1, 1, 1, 1, 1, 1, 1, 1)
    struct.pack_into(e + "fff", h, 108, 352.0, slope, inter)
    if sform is not None:
        struct.pack_into(e + "hh", h, 252, 0, 1)
        struct.pack_into(e + "12f", h, 280, *sform)
    h[344:348] = b"n+1\0"
    return bytes(h) + struct.pack(e + "%dh" % len(vals), *vals)


def check_values(vol, vals, flip_x=False, scale=1.0, offset=0.0):
    nx, ny, nz = DIMS
    for z in range(nz):
        for y in range(ny):
            for x in range(nx):
                fx = nx - 1 - x if flip_x else x
                assert vol.value(x, y, z) == pytest.approx(vals[fx + nx * (y + ny * z)] * scale + offset,
                                                           rel=1e-6), (x, y, z)


def test_nifti_gz_big_endian_flipped(tmp_path):
    vals = values(DIMS[0] * DIMS[1] * DIMS[2])
    # x runs along -world with 2 mm steps, y 3 mm, z 1 mm, origin (10, 20, 30)
    sform = [-2, 0, 0, 10, 0, 3, 0, 20, 0, 0, 1, 30]
    path = tmp_path / "head.nii.gz"
    path.write_bytes(gzip.compress(nifti_bytes(vals, big=True, sform=sform)))
    with isocast.Volume.load(path) as vol:
        info = vol.info()
        assert info.format == FileFormat.NIFTI
        assert info.flags == VolumeFlag.AXES_FLIPPED
        assert info.type == isocast.ScalarType.I16 and info.dims == DIMS
        assert info.spacing == pytest.approx((2, 3, 1))
        assert info.origin == pytest.approx((10 - 2 * (DIMS[0] - 1), 20, 30))
        check_values(vol, vals, flip_x=True)


def test_nifti_scaling(tmp_path):
    vals = values(DIMS[0] * DIMS[1] * DIMS[2])
    path = tmp_path / "ct.nii"
    path.write_bytes(nifti_bytes(vals, slope=0.5, inter=-1024.0))
    with isocast.Volume.load(path) as vol:
        info = vol.info()
        assert info.type == isocast.ScalarType.F32
        assert info.flags == VolumeFlag.VALUES_SCALED | VolumeFlag.TYPE_CONVERTED
        check_values(vol, vals, scale=0.5, offset=-1024.0)


def test_metaimage_zlib(tmp_path):
    n = DIMS[0] * DIMS[1] * DIMS[2]
    vals = [i * 0.25 - 3.0 for i in range(n)]
    raw = struct.pack(">%df" % n, *vals)
    header = ("ObjectType = Image\nNDims = 3\nDimSize = %d %d %d\nElementType = MET_FLOAT\n"
              "BinaryDataByteOrderMSB = True\nCompressedData = True\nElementSpacing = 0.5 0.5 2\n"
              "Offset = 1 2 3\nElementDataFile = LOCAL\n" % DIMS)
    path = tmp_path / "a.mha"
    path.write_bytes(header.encode() + zlib.compress(raw, 9))
    with isocast.Volume.load(str(path)) as vol:
        info = vol.info()
        assert info.format == FileFormat.METAIMAGE and info.flags == 0
        assert info.spacing == pytest.approx((0.5, 0.5, 2)) and info.origin == pytest.approx((1, 2, 3))
        nx, ny = DIMS[0], DIMS[1]
        for i in (0, 1, n // 2, n - 1):
            assert vol.value(i % nx, i // nx % ny, i // (nx * ny)) == vals[i]


def test_confine_data_files(tmp_path):
    outside = tmp_path / "outside.raw"
    outside.write_bytes(bytes(range(8)))
    sub = tmp_path / "sub"
    sub.mkdir()
    hdr = sub / "a.nhdr"
    hdr.write_text("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n"
                   "data file: %s\n" % outside)
    with isocast.Volume.load(hdr) as vol:             # NRRD allows any path
        assert vol.info().format == FileFormat.NRRD and vol.value(1, 1, 1) == 7
    with pytest.raises(isocast.IsocastError) as e:
        isocast.Volume.load(hdr, confine_data_files=True)
    assert e.value.code == isocast.Status.IO and "absolute" in e.value.message


def test_explicit_format_and_errors(tmp_path):
    path = tmp_path / "x.bin"
    path.write_bytes(nifti_bytes(values(140)))
    with isocast.Volume.load(path, format=FileFormat.NIFTI) as vol:
        assert vol.info().format == FileFormat.NIFTI
    with pytest.raises(isocast.IsocastError) as e:
        isocast.Volume.load(path, format=FileFormat.NRRD)
    assert e.value.code == isocast.Status.FORMAT
    with pytest.raises(isocast.IsocastError) as e:
        isocast.Volume.load(path, format=FileFormat.RAW)
    assert e.value.code == isocast.Status.INVALID_ARGUMENT
    junk = tmp_path / "junk.dat"
    junk.write_bytes(b"not an image")
    with pytest.raises(isocast.IsocastError) as e:
        isocast.Volume.load(junk)
    assert e.value.code == isocast.Status.UNSUPPORTED


def test_generated_volume_has_no_file():
    with isocast.Volume.generate(isocast.Generator.SPHERE, 8) as vol:
        info = vol.info()
        assert info.format == FileFormat.AUTO and info.flags == 0


MNI_NAME = "mni_icbm152_t1_tal_nlin_sym_09a_converted.nii.gz"


def mni_path():
    """$ISOCAST_MNI152, else the cache of tests/fetch_mni152.py."""
    env = os.environ.get("ISOCAST_MNI152")
    if env:
        return env if os.path.exists(env) else None
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    p = os.path.join(base, "isocast", MNI_NAME)
    return p if os.path.exists(p) else None


def test_mni152_template():
    path = mni_path()
    if path is None:
        pytest.skip("the MNI152 template is not here (tests/fetch_mni152.py fetches it)")
    raw = gzip.open(path).read()
    dims = struct.unpack("<3h", raw[42:48])
    vox = int(struct.unpack("<f", raw[108:112])[0])
    with isocast.Volume.load(path) as vol:
        info = vol.info()
        assert info.format == FileFormat.NIFTI and info.dims == dims == (197, 233, 189)
        assert info.spacing == (1, 1, 1) and info.origin == (-98, -134, -72)
        rng = random.Random(1)
        for _ in range(2000):
            x, y, z = rng.randrange(dims[0]), rng.randrange(dims[1]), rng.randrange(dims[2])
            assert vol.value(x, y, z) == raw[vox + x + dims[0] * (y + dims[1] * z)]
