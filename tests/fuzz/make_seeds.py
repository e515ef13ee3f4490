#!/usr/bin/env python3
"""make_seeds.py - writes the hand-made seed inputs of tests/fuzz/corpus/.

The byte layouts mirror the decoders of the harnesses (fuzz_common.c's
fz_* readers and each harness's field order); run it after changing one:
    python3 tests/fuzz/make_seeds.py
Inputs the fuzzer found are added to the corpus directories as they are.
"""
import gzip
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))

# ---- fz_* encoders (fuzz_common.c) ------------------------------------------
SPECIAL = [0.0, -0.0, 1.0, -1.0, 0.5, 2.0, 0.25, 10.0,
           4.4e-310, -4.4e-310, 5e-324, "DBL_MIN", "DBL_MAX", "-DBL_MAX", 1e300, -1e300,
           1e-300, 1e30, -1e30, "FLT_MAX", "-FLT_MAX", "FLT_MIN", 1e-45, 1e-40,
           65535.0, 65536.0, 2147483648.0, -2147483649.0, 4294967296.0, 9007199254740993.0, 1e10, 1e20,
           127.5, 255.0, 255.5, 1000.0, 1000.5, 10.000001, 16.0, 4096.0,
           180.0, 179.999, 360.0, -90.0, 1e-7, 0.999, 16384.0, 16385.0]
assert len(SPECIAL) == 48
SPECIAL_INT = [0, 1, -1, 2, 3, 4, 5, 7, 8, 9, 15, 16, 17, 31, 32, 33, 63, 64, 65, 127, 128, 255, 256, 257,
               1023, 1024, 1025, 16383, 16384, 16385, 65535, 65536, 2**31 - 1, -2**31, 0xfe, 0xff, 0x80, -2]
assert len(SPECIAL_INT) == 38


def _special_or_small(x):
    if x != x:
        return bytes([0xf0])
    if x in (float('inf'), float('-inf')):
        return bytes([0xf5 if x > 0 else 0xf4])
    for i, s in enumerate(SPECIAL):
        if isinstance(s, float) and s == x and str(s) == str(float(x)):
            return bytes([i])
    b = x * 8 + 150
    if abs(x) < 1e6 and b == int(b) and 48 <= b < 0xf0:
        return bytes([int(b)])
    return None


def f_dbl(x):
    """fz_double: a table entry, a small value (b - 150) / 8, or raw bits."""
    return _special_or_small(x) or bytes([0xf8]) + struct.pack('<d', x)


def f_flt(x):
    """fz_float: the same, with 4 raw bytes."""
    return _special_or_small(x) or bytes([0xf8]) + struct.pack('<f', x)


NAN = bytes([0xf0])
INF = bytes([0xf5])
NINF = bytes([0xf4])


def f_int(v):
    if v in SPECIAL_INT:
        return bytes([SPECIAL_INT.index(v)])
    if 38 <= v + 100 < 0xf0:
        return bytes([v + 100])
    return bytes([0xf0]) + struct.pack('<I', v & 0xffffffff)


def f_dim(v):
    assert 0 <= v <= 32
    return bytes([v])


def u8(v):
    return bytes([v])


def write(harness, name, data, where='corpus'):
    d = os.path.join(HERE, where, harness)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), 'wb') as fp:
        fp.write(data)


# ---- NRRD ----------------------------------------------------------------------
def nrrd_seeds():
    u8data = bytes((i * 37) % 256 for i in range(4 * 3 * 2))
    write('nrrd', 'attached_uchar',
          b'NRRD0004\ntype: uchar\ndimension: 3\nsizes: 4 3 2\nencoding: raw\n\n' + u8data)
    f32 = b''.join(struct.pack('>f', (i % 5) - 2.0) for i in range(3 * 3 * 3))
    write('nrrd', 'attached_float_big',
          b'NRRD0005\n# comment\ntype: float\ndimension: 3\nsizes: 3 3 3\nendian: big\n'
          b'spacings: 0.5 1 2\nspace origin: (1,-2,3.5)\nencoding: raw\ncontent:=key value\n\n' + f32)
    i16 = b''.join(struct.pack('<h', (i * 911) % 4000 - 2000) for i in range(5 * 4 * 3))
    write('nrrd', 'attached_short_gzip',
          b'NRRD0004\ntype: short\ndimension: 3\nsizes: 5 4 3\nencoding: gzip\nendian: little\n\n'
          + gzip.compress(i16, mtime=0))
    u16 = b''.join(struct.pack('<H', (i * 4099) % 65536) for i in range(4 * 4 * 4))
    write('nrrd', 'detached_ushort_raw',
          b'NRRD0004\ntype: ushort\ndimension: 3\nsizes: 4 4 4\nencoding: raw\ndata file: d\n\n' + u16)
    f64 = b''.join(struct.pack('<d', (i % 7) * 0.25) for i in range(3 * 2 * 4))
    write('nrrd', 'detached_double_gzip',
          b'NRRD0004\ntype: double\ndimension: 3\nsizes: 3 2 4\nencoding: gzip\ndata file: z\n'
          b'space directions: (1,0,0) (0,2,0) (0,0,0.5)\n\n' + f64)
    write('nrrd', 'skips',
          b'NRRD0004\ntype: unsigned char\ndimension: 3\nsizes: 2 2 2\nencoding: raw\nbyte skip: -1\n'
          b'line skip: 1\n\nline\nXXXX' + bytes(range(8)))
    write('nrrd', 'byteskip_gzip',
          b'NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 3 2\nencoding: gz\nbyteskip: 3\n'
          b'datafile: z\n\nabc' + bytes(range(12)))
    write('nrrd', 'unsupported',
          b'NRRD0004\ntype: int\ndimension: 4\nsizes: 2 2 2 2\nencoding: ascii\n\n1 2 3 4')
    write('nrrd', 'crlf',
          b'NRRD0004\r\ntype: uchar\r\ndimension: 3\r\nsizes: 2 2 1\r\nencoding: raw\r\n\r\n' + bytes(4))


# ---- raw (fuzz_raw.c) ------------------------------------------------------------
def raw_seed(flags, dims, typ, endian, offset, spacing, origin, payload, extra=b''):
    b = u8(flags) + b''.join(f_dim(d) for d in dims) + u8(typ) + u8(endian) + u8(offset)
    b += b''.join(f_flt(x) for x in spacing) + b''.join(f_flt(x) for x in origin)
    return b + extra + payload


def raw_seed_dims(flags, dimbytes, typ, payload):
    """A raw seed whose dims are given as fz_dim bytes (0xe0..0xef: 65534 + (b & 3))."""
    b = u8(flags) + dimbytes + u8(typ) + u8(0) + u8(0)
    return b + b''.join(f_flt(x) for x in (1, 1, 1)) + b''.join(f_flt(x) for x in (0, 0, 0)) + payload


def raw_seeds():
    n = 4 * 4 * 4
    write('raw', 'u8_native', raw_seed(0x80, (4, 4, 4), 1, 0, 0, (1, 1, 1), (0, 0, 0),
                                       bytes((i * 13) % 256 for i in range(n))))
    write('raw', 'u16_big_offset', raw_seed(0x80, (3, 4, 2), 2, 2, 5, (0.5, 1, 2), (1, -1, 0),
                                            b'HEADR' + b''.join(struct.pack('>H', i * 2000) for i in range(24))))
    write('raw', 'i16_little', raw_seed(0x80, (2, 3, 4), 3, 1, 0, (1, 1, 1), (0, 0, 0),
                                        b''.join(struct.pack('<h', i * 1000 - 12000) for i in range(24))))
    f32 = [float('nan') if i == 5 else float(i % 6) for i in range(27)]
    write('raw', 'f32_nan', raw_seed(0x81, (3, 3, 3), 4, 1, 0, (2, 2, 2), (0, 0, 0),
                                     b''.join(struct.pack('<f', x) for x in f32)))
    write('raw', 'f64_big', raw_seed(0x80, (2, 2, 3), 5, 2, 1, (1, 0.25, 1), (0, 0, 0),
                                     b'-' + b''.join(struct.pack('>d', i * 0.5) for i in range(12))))
    write('raw', 'short_file', raw_seed(0x00, (8, 8, 8), 4, 0, 0, (1, 1, 1), (0, 0, 0), bytes(100)))
    write('raw', 'bad_desc', raw_seed(0x06, (0, 4, 4), 9, 3, 0, (-1, 0, 1), (0, 0, 0), bytes(16),
                                      extra=u8(2) + bytes(8) + struct.pack('<H', 12)))
    write('raw', 'newer_caller', raw_seed(0x0b, (2, 2, 2), 1, 0, 0, (1, 1, 1), (0, 0, 0), bytes(8)))
    write('raw', 'no_path', raw_seed(0x30, (2, 2, 2), 1, 0, 0, (1, 1, 1), (0, 0, 0), bytes(8)))
    write('raw', 'dir_path', raw_seed(0x60, (2, 2, 2), 1, 0, 0, (1, 1, 1), (0, 0, 0), bytes(8)))


# ---- volume (fuzz_volume.c) --------------------------------------------------------
def create_seed(flags, dims, typ, spacing, origin, data):
    b = u8(flags) + b''.join(f_dim(d) for d in dims) + u8(typ)
    return b + b''.join(f_flt(x) for x in spacing) + b''.join(f_flt(x) for x in origin) + data


def gen_seed(flags, gen, dims, typ, seed, params, threads):
    b = u8(flags | 1) + u8(gen) + b''.join(f_dim(d) for d in dims) + u8(typ)
    b += struct.pack('<Q', seed) if flags & 0x10 else u8(seed)
    for a in range(4):
        if flags >> (a + 4) & 1:
            b += f_dbl(params[a])
    return b + u8(threads)


def volume_seeds():
    write('volume', 'create_u8', create_seed(0x00, (4, 4, 4), 1, (1, 1, 1), (0, 0, 0),
                                             bytes((i * 29) % 256 for i in range(64))))
    write('volume', 'create_f32_borrowed', create_seed(0x08, (3, 3, 2), 4, (0.5, 2, 1), (-1, 1, 0.5),
                                                       b''.join(struct.pack('=f', (i % 4) - 1.5) for i in range(18))))
    write('volume', 'create_f64_inf', create_seed(0x00, (2, 2, 2), 5, (1, 1, 1), (0, 0, 0),
                                                  b''.join(struct.pack('=d', x) for x in
                                                           [0, 1, float('inf'), 2, 3, float('-inf'), 4, 5])))
    write('volume', 'create_i16', create_seed(0x00, (5, 1, 3), 3, (1, 1, 1), (0, 0, 0),
                                              b''.join(struct.pack('=h', i * 3000 - 20000) for i in range(15))))
    write('volume', 'create_short', create_seed(0x00, (4, 4, 4), 2, (1, 1, 1), (0, 0, 0), bytes(10)))
    write('volume', 'create_old_size', create_seed(0x60, (2, 2, 2), 1, (1, 1, 1), (0, 0, 0), bytes(8)))
    for g, name in [(1, 'ml'), (2, 'sphere'), (3, 'torus'), (4, 'nested'), (5, 'turbulence'), (6, 'phantom')]:
        write('volume', 'gen_' + name, gen_seed(0x00, g, (9, 8, 7), 0, 3, (0, 0, 0, 0), 1))
    write('volume', 'gen_ml_params', gen_seed(0x30, 1, (6, 6, 6), 4, 1, (4.0, 0.5, 0, 0), 2))
    write('volume', 'gen_turbulence_params', gen_seed(0x30, 5, (8, 6, 5), 2, 99, (0.25, 2.0, 0, 0), 0))
    write('volume', 'gen_sphere_u16', gen_seed(0x10, 2, (7, 7, 7), 2, 5, (0.5, 0, 0, 0), 3))
    write('volume', 'gen_torus_i16', gen_seed(0x30, 3, (10, 10, 5), 3, 0, (0.6, 0.2, 0, 0), 1))
    write('volume', 'gen_bad', gen_seed(0xf0, 7, (0, 1, 2), 6, 0, (1, 1, 1, 1), 9))


# ---- settings (fuzz_settings.c) -------------------------------------------------------
KNOWN = [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 16, 17, 18, 19, 20, 21] + list(range(40, 63))


def param(p):
    return u8(KNOWN.index(p))


def set_int(p, v):
    return u8(0) + param(p) + f_int(v)


def set_double(p, v):
    return u8(1) + param(p) + f_dbl(v)


def set_vec3(p, v):
    return u8(3) + param(p) + b''.join(f_flt(x) for x in v)


def lights(ls):
    b = u8(4) + u8(len(ls)) + u8(0)       # count, element size: as is
    if ls:
        b += u8(0)                         # not NULL
    for t, vec, col, sh in ls:
        b += u8(t) + b''.join(f_flt(x) for x in vec) + b''.join(f_flt(x) for x in col) + u8(sh)
        if sh:
            b += struct.pack('<I', 1)
    return b


def isos(ss):
    b = u8(5) + u8(len(ss)) + u8(0)
    for v, col, op in ss:
        b += f_dbl(v) + b''.join(f_flt(x) for x in col) + f_flt(op)
    return b


def clips(ps):
    b = u8(6) + u8(len(ps))
    for p in ps:
        b += b''.join(f_flt(x) for x in p)
    if ps:
        b += u8(0)
    return b


def orbit(phi, theta, zoom):
    return u8(7) + f_flt(phi) + f_flt(theta) + f_flt(zoom)


def frame(b=0):
    return u8(10) + u8(b)


def settings_seeds():
    write('settings', 'base', u8(0) + set_int(2, 16) + set_int(3, 16) + frame() + set_int(5, 1) + frame())
    write('settings', 'effects',
          u8(1) + lights([(2, (0.5, 1, -1), (1, 1, 1), 1), (1, (0, 0, 0), (0.25, 0.25, 0.25), 0)])
          + isos([(127.5, (1, 0.5, 0.5), 0.5), (200.0, (0.5, 1, 1), 1.0)])
          + clips([(1, 0, 0, -3.5)]) + set_int(50, 4) + set_double(48, 0.5) + set_double(58, 1.0)
          + set_double(59, 40.0) + set_int(62, 1) + set_vec3(61, (0.25, 0.5, 1)) + frame() + frame(0x83))
    write('settings', 'anisotropic',
          u8(2) + isos([(0.0, (1, 1, 1), 1.0)]) + orbit(90, 45, 2) + set_int(20, 2) + set_double(21, 10.0)
          + set_int(7, 8) + set_int(8, 1) + set_int(9, 4) + set_int(12, 2) + frame() + set_int(5, 1) + frame())
    write('settings', 'cancel', u8(0) + set_int(2, 16) + set_int(3, 16) + frame(0x81) + frame(0x82)
          + frame(0x40) + u8(9) + u8(1) + u8(1) + u8(0))
    write('settings', 'bad_values',
          u8(0) + u8(1) + param(1) + NAN + u8(1) + param(19) + INF + u8(0) + param(2) + f_int(16385)
          + u8(0) + param(4) + f_int(257) + u8(3) + param(41) + f_flt(2) + f_flt(0) + f_flt(0)
          + u8(2) + param(43) + bytes([0xf8]) + struct.pack('<f', -0.5) + orbit(0, 0, 0) + clips([(0, 0, 0, 1)])
          + lights([(9, (0, 0, 0), (1, 1, 1), 0)]) + frame())
    write('settings', 'accuracy', u8(1) + set_int(44, 3) + set_int(47, 2) + set_int(40, 3) + frame()
          + set_int(44, 1) + set_int(45, 1) + set_int(46, 0) + set_int(40, 4) + set_int(10, 0) + frame())
    write('settings', 'channels', u8(0) + set_int(6, 0xfe) + frame() + u8(9) + u8(4) + u8(1) + u8(0)
          + u8(9) + u8(6) + u8(0) + struct.pack('<H', 12) + u8(2) + set_int(6, 4) + frame())


# ---- reproducers of defects found and fixed (in the corpus: they stay fixed) --
def fixed_defect_seeds():
    # turbulence with a denormal layer half-width: NaN samples, NaN -> uint8_t (UBSan)
    write('volume', 'turbulence_denormal_u8', gen_seed(0x10, 5, (6, 5, 4), 0, 1, (4.4e-310, 0, 0, 0), 1))
    # ... and as f32: the volume comes back full of NaN
    write('volume', 'turbulence_denormal_f32', gen_seed(0x10, 5, (6, 5, 4), 4, 1, (4.4e-310, 0, 0, 0), 1))
    # a NaN origin is accepted by volume_create ...
    write('volume', 'create_origin_nan', create_seed(0x00, (2, 2, 2), 1, (1, 1, 1), (float('nan'), 0, 0),
                                                     bytes(range(8))))
    # huge finite parameters: the marschner-lobb, sphere and torus samples overflow to Inf/NaN
    write('volume', 'torus_huge_params_u8', gen_seed(0x30, 3, (10, 10, 10), 1, 0, (1e308, 1e308, 0, 0), 1))
    write('volume', 'sphere_huge_param_f32', gen_seed(0x10, 2, (10, 10, 10), 4, 0, (1e306, 0, 0, 0), 1))
    write('volume', 'ml_huge_alpha_f64', gen_seed(0x30, 1, (10, 10, 10), 5, 0, (6.0, 1e308, 0, 0), 1))
    # a directory as the path: its "size" (SEEK_END) is huge, so the declared 65535x65535x32 u8
    # volume (128 GiB) is allocated before the first read fails
    write('raw', 'directory_huge_dims', raw_seed_dims(0x60, u8(0xe1) + u8(0xe1) + f_dim(32), 1, bytes(8)))
    # the same through a detached NRRD header whose data file is a directory
    write('nrrd', 'data_file_directory_huge_sizes',
          b'NRRD0004\ntype: uchar\ndimension: 3\nsizes: 65535 65535 32\nencoding: raw\ndata file: .\n\n')
    # a denormal orthographic height or field of view is accepted; the camera's half extent
    # becomes 0 and hybrid Phase I casts NaN to int32_t (UBSan, src/lists.c project())
    # (looking straight down the z axis, so that block bounds project to exactly 0: 0 / 0)
    write('settings', 'ortho_height_denormal', u8(2) + orbit(0, 0, 2) + set_int(20, 2) + set_double(21, 5e-324))
    write('settings', 'fovy_denormal', u8(2) + orbit(0, 0, 2) + set_double(19, 5e-324))
    # ... and an infinite one by load_raw
    write('raw', 'origin_inf', raw_seed(0x80, (2, 2, 2), 1, 0, 0, (1, 1, 1), (float('inf'), 0, 0),
                                        bytes(range(8))))


if __name__ == '__main__':
    nrrd_seeds()
    raw_seeds()
    volume_seeds()
    settings_seeds()
    fixed_defect_seeds()
