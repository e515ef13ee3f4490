"""isocast: Python bindings (ctypes, no compiled extension) for libisocast.

    import isocast
    rgba = isocast.render(array, 0.5, view=(60, 30, 1), size=256)   # (256, 256, 4) uint8

    import isocast
    with isocast.Volume.generate(isocast.Generator.MARSCHNER_LOBB, 64) as vol, \\
         isocast.Index(vol) as index, isocast.Renderer(index) as r:
        r.set(isocast.Param.IMAGE_WIDTH, 256)
        r.set_orbit(60, 30, 1)
        r.render()
        rgba = r.read(isocast.Channel.COLOR)      # numpy (h, w, 4) uint8, or bytes

Ownership: each Python object owns exactly one reference to its C object;
``close()`` (or leaving a ``with`` block, or garbage collection) drops it.  The
library keeps parents alive (index -> volume, renderer -> index), so objects
may be closed in any order.  Objects still open at interpreter exit are closed
by an ``atexit`` handler (renderers first, after cancelling their frame).  A
closed object raises ``ValueError`` when used.

Failures raise :class:`IsocastError` with the library's status name, its
message and the integer code (see :class:`Status`).

numpy is optional: without it the framebuffer comes back as ``bytes`` and
volumes can be made with :meth:`Volume.from_buffer` (copied) or the loaders
(:func:`render` needs numpy).

The library is ``$ISOCAST_LIBRARY`` if set, else the copy bundled in this
package by ``pip install``, else the system's ``libisocast.so.0``
(``isocast._ffi.LIBRARY_PATH`` says which).  Arguments are type-checked before
they reach C: a str or bool for a number, a float or bool for an integer
(bools are taken by the 0/1 switches only) raise TypeError; a path with a NUL
byte raises ValueError.
"""
import atexit
import contextlib
import ctypes
import itertools
import mmap
import operator
import os
import tempfile
import threading
import time
import weakref
from collections import namedtuple
from ctypes import byref
from dataclasses import dataclass
from enum import IntEnum, IntFlag

from . import _ffi
from ._ffi import IsocastError, lib

try:
    import numpy as _np
except ImportError:                                  # numpy is optional
    _np = None

__version__ = "0.1.0"

__all__ = [
    "IsocastError", "Status", "ScalarType", "Endian", "FileFormat", "LoadFlag", "VolumeFlag",
    "Generator", "Param", "RenderMode",
    "Schedule", "Curve", "Projection", "NormalMethod", "Accuracy", "IntersectMethod",
    "Precision", "FrameEvent", "Channel", "LightType", "Stage", "Light", "IsoSurface",
    "Volume", "Index", "Renderer", "FrameEventInfo", "VolumeInfo", "IndexInfo", "render",
    "version", "version_number", "status_name", "scalar_size", "channel_pixel_size",
    "channel_mask", "stage_names",
]


# ---- enums: mirrors of the header's, prefix stripped (ISOCAST_PARAM_ISOVALUE -> Param.ISOVALUE)
class Status(IntEnum):
    """isocast_status (ISOCAST_OK, ISOCAST_ERR_*); any other negative value is a failure too."""
    OK = 0
    INVALID_ARGUMENT = -1
    OUT_OF_MEMORY = -2
    INVALID_OPERATION = -3
    UNSUPPORTED = -4
    IO = -5
    CANCELLED = -6
    TIMEOUT = -7
    ABI_MISMATCH = -8
    FORMAT = -9
    INTERNAL = -99


class ScalarType(IntEnum):
    U8 = 1
    U16 = 2
    I16 = 3
    F32 = 4
    F64 = 5


class Endian(IntEnum):
    NATIVE = 0
    LITTLE = 1
    BIG = 2


class FileFormat(IntEnum):
    """isocast_file_format: what :meth:`Volume.load` reads (AUTO: tell from
    the file); in :class:`VolumeInfo`, the file a volume came from (AUTO: none)."""
    AUTO = 0
    NRRD = 1
    NIFTI = 2
    METAIMAGE = 3
    RAW = 4


class LoadFlag(IntFlag):
    """isocast_load_flag: options of :meth:`Volume.load`."""
    CONFINE_DATA_FILES = 1 << 0


class VolumeFlag(IntFlag):
    """isocast_volume_flag: what loading did to fit a file into a volume
    (:class:`VolumeInfo`'s ``flags``)."""
    ORIENTATION_DROPPED = 1 << 0
    AXES_FLIPPED = 1 << 1
    VALUES_SCALED = 1 << 2
    TYPE_CONVERTED = 1 << 3


class Generator(IntEnum):
    MARSCHNER_LOBB = 1
    SPHERE = 2
    TORUS = 3
    NESTED_SPHERES = 4
    TURBULENCE = 5
    HEAD_PHANTOM = 6


class Param(IntEnum):
    ISOVALUE = 1
    IMAGE_WIDTH = 2
    IMAGE_HEIGHT = 3
    NUM_THREADS = 4
    RENDER_MODE = 5
    CHANNELS = 6
    TILE_SIZE = 7
    HYBRID_K = 8
    HYBRID_PACKET = 9
    HYBRID_ADAPTIVE = 10
    TILE_CURVE = 11
    SCHEDULE = 12
    CAMERA_EYE = 16
    CAMERA_TARGET = 17
    CAMERA_UP = 18
    CAMERA_FOVY = 19
    CAMERA_PROJECTION = 20
    CAMERA_ORTHO_HEIGHT = 21
    NORMAL_METHOD = 40
    SURFACE_COLOR = 41
    BACKGROUND_COLOR = 42
    AMBIENT = 43
    ACCURACY = 44
    INTERSECT_METHOD = 45
    INTERSECT_STEPS = 46
    PRECISION = 47
    SPECULAR = 48
    SHININESS = 49
    AO_SAMPLES = 50
    AO_RADIUS = 51
    AO_SEED = 52
    MAX_LAYERS = 53
    CLIP_BOX = 54
    CLIP_BOX_MIN = 55
    CLIP_BOX_MAX = 56
    CLIP_CAP = 57
    FOG_START = 58
    FOG_END = 59
    FOG_COLOR = 60
    BACKGROUND_BOTTOM = 61
    BACKGROUND_GRADIENT = 62


class RenderMode(IntEnum):
    STANDARD = 1
    HYBRID = 2


class Schedule(IntEnum):
    GROUPS = 0
    STATIC = 1
    DYNAMIC = 2


class Curve(IntEnum):
    MORTON = 0
    HILBERT = 1


class QueryFlag(IntEnum):
    ANY_HIT = 1
    NO_NORMALS = 2


class ParamType(IntEnum):
    INT = 1
    FLOAT = 2
    VEC3 = 3


class Projection(IntEnum):
    PERSPECTIVE = 1
    ORTHOGRAPHIC = 2


class NormalMethod(IntEnum):
    CENTRAL = 1
    FORWARD = 2
    ANALYTIC = 3
    INTERP_CD = 4


class Accuracy(IntEnum):
    FAST = 1
    BALANCED = 2
    EXACT = 3


class IntersectMethod(IntEnum):
    LINEAR = 1
    NEUBAUER = 2
    MARMITT = 3


class Precision(IntEnum):
    FLOAT = 1
    DOUBLE = 2


class LightType(IntEnum):
    """isocast_light_type: what a :class:`Light`'s ``vector`` means."""
    HEADLIGHT = 1          # from the eye, along each ray (vector unused)
    DIRECTIONAL = 2        # vector: the direction the light travels
    POINT = 3              # vector: the light's world position


class Stage(IntFlag):
    """isocast_stage: the bits of a frame plan's ``stage_mask``."""
    TRACE = 1 << 0
    MULTI_ISO = 1 << 1
    LAYERS = 1 << 2
    CLIP = 1 << 3
    CAP = 1 << 4
    NORMALS = 1 << 5
    SHADE = 1 << 6
    LIGHTS = 1 << 7
    SPECULAR = 1 << 8
    SHADOWS = 1 << 9
    AO = 1 << 10
    FOG = 1 << 11
    GRADIENT = 1 << 12


class FrameEvent(IntEnum):
    PROGRESS = 1
    DONE = 2


class Channel(IntEnum):
    COLOR = 1
    DEPTH = 2
    NORMAL = 3
    CELL = 4
    POSITION = 5
    SURFACE_ID = 6
    HIT_MASK = 7
    POSITION64 = 9


def _enum(cls, value):
    """cls(value), or the plain int for a value this module does not know yet."""
    try:
        return cls(value)
    except ValueError:
        return int(value)


# The enum an int parameter's value belongs to.  Which setter each parameter
# takes comes from the library (isocast_param_info, param_info below).
_PARAM_ENUMS = {
    Param.RENDER_MODE: RenderMode, Param.TILE_CURVE: Curve, Param.SCHEDULE: Schedule,
    Param.CAMERA_PROJECTION: Projection, Param.NORMAL_METHOD: NormalMethod,
    Param.ACCURACY: Accuracy, Param.INTERSECT_METHOD: IntersectMethod,
    Param.PRECISION: Precision,
}
_PARAM_KINDS = ("int", "float", "double", "vec3")
# ParamType -> the setter kind this module calls: float parameters go through
# the double setters, vec3 ones through the double-precision vec3 calls.
_KIND_OF_TYPE = {1: "int", 2: "double", 3: "vec3"}
_kind_cache = {}
# int parameters that are 0/1 switches: these also take True/False (any other
# int parameter refuses a bool, which is almost always a mistake there).
_BOOL_PARAMS = frozenset([Param.HYBRID_ADAPTIVE, Param.CLIP_BOX, Param.CLIP_CAP,
                          Param.BACKGROUND_GRADIENT])

# numpy layout of each channel: (dtype, components per pixel)
_CHANNEL_LAYOUT = {
    Channel.COLOR: ("uint8", 4), Channel.DEPTH: ("float32", 1),
    Channel.NORMAL: ("float32", 3), Channel.CELL: ("uint32", 1),
    Channel.POSITION: ("float32", 3), Channel.SURFACE_ID: ("int32", 1),
    Channel.HIT_MASK: ("uint8", 1), Channel.POSITION64: ("float64", 3),
}


# ---- module functions ----------------------------------------------------------
def version():
    """The runtime library's version string, e.g. ``"0.1.0"``."""
    return _ffi._decode(lib.isocast_version_string())


def version_number():
    """MAJOR*10000 + MINOR*100 + PATCH of the runtime library."""
    return int(lib.isocast_version_number())


def status_name(code):
    """The library's name of a status code (``"ISOCAST_ERR_UNKNOWN"`` if unknown)."""
    return _ffi._decode(lib.isocast_status_name(_i32(code, "status")))


def scalar_size(scalar_type):
    """Bytes per sample of a ScalarType; 0 for an unknown one."""
    return int(lib.isocast_scalar_size(_i32(scalar_type, "scalar type")))


def channel_pixel_size(channel):
    """Bytes per pixel of a Channel; 0 for an unknown one."""
    return int(lib.isocast_channel_pixel_size(_i32(channel, "channel")))


def param_info(param):
    """``(ParamType, min, max)`` of a parameter, from the library: the setter
    it takes and its documented range (a bound may be exclusive or
    infinite; for an enumeration the first and last value).  An unknown
    parameter raises IsocastError (UNSUPPORTED)."""
    t, lo, hi = ctypes.c_int(), ctypes.c_double(), ctypes.c_double()
    lib.isocast_param_info(_i32(param, "param"), byref(t), byref(lo), byref(hi))
    return (_enum(ParamType, t.value), lo.value, hi.value)


def _param_kind(param):
    """The setter kind of a parameter this library knows, else None."""
    if param not in _kind_cache:
        try:
            _kind_cache[param] = _KIND_OF_TYPE.get(int(param_info(param)[0]))
        except (IsocastError, TypeError, ValueError):
            return None
    return _kind_cache[param]


def channel_mask(*channels):
    """The ``Param.CHANNELS`` bitmask (``ISOCAST_CHANNEL_BIT``) of the given channels."""
    mask = 0
    for c in channels:
        mask |= 1 << _u32(c, "channel")
    return mask


def stage_names(mask):
    """The names of the :class:`Stage` bits set in ``mask``, lowest bit first;
    a bit this module does not know is named ``"BIT<n>"``."""
    mask = _u64(mask, "stage mask")
    known = {int(m): m.name for m in Stage.__members__.values()}
    return [known.get(1 << bit, "BIT%d" % bit)
            for bit in range(mask.bit_length()) if mask >> bit & 1]


# ---- argument conversion ---------------------------------------------------------
# Strict on purpose: float("1.5") and operator.index(True) would let a string
# through as a number and a bool as a count; numpy scalars (np.float32(1),
# np.int64(3)) are numbers and pass.  A bool is taken only where the C value is
# a 0/1 switch (_BOOL_PARAMS, Light.cast_shadows).
def _is_bool(value):
    return isinstance(value, bool) or (_np is not None and isinstance(value, _np.bool_))


def _int(value, what, allow_bool=False):
    """An int from an integer (int, IntEnum, numpy integer); a bool only with
    allow_bool; anything else (float, str, None): TypeError."""
    if _is_bool(value):
        if allow_bool:
            return int(bool(value))
        raise TypeError("%s must be an integer, not a bool" % what)
    try:
        return operator.index(value)
    except TypeError:
        raise TypeError("%s must be an integer, got %s" % (what, type(value).__name__)) from None


def _real(value, what):
    """A float from a real number (int, float, numpy scalar, anything with
    __float__ or __index__); a str, bytes or bool: TypeError."""
    if _is_bool(value) or isinstance(value, (str, bytes, bytearray)):
        raise TypeError("%s must be a number, got %s" % (what, type(value).__name__))
    t = type(value)
    if hasattr(t, "__float__"):
        return float(value)
    if hasattr(t, "__index__"):
        return float(operator.index(value))
    raise TypeError("%s must be a number, got %s" % (what, type(value).__name__))


def _i32(value, what, allow_bool=False):
    v = _int(value, what, allow_bool)
    if not -2 ** 31 <= v < 2 ** 31:
        raise OverflowError("%s %d does not fit a C int" % (what, v))
    return v


def _u32(value, what):
    v = _int(value, what)
    if not 0 <= v < 2 ** 32:
        raise OverflowError("%s %d does not fit a uint32" % (what, v))
    return v


def _u64(value, what):
    v = _int(value, what)
    if not 0 <= v < 2 ** 64:
        raise OverflowError("%s %d does not fit a uint64" % (what, v))
    return v


def _floats(value, n, what):
    if isinstance(value, (str, bytes, bytearray)):
        raise TypeError("%s must be %d numbers, got %s" % (what, n, type(value).__name__))
    v = tuple(_real(c, what) for c in value)
    if len(v) != n:
        raise ValueError("%s needs %d values, got %d" % (what, n, len(v)))
    return v


def _vec3(value, what="vector"):
    return _ffi.Vec3f(*_floats(value, 3, what))


def _dims3(dims):
    if dims is None:
        return (0, 0, 0)
    if _is_bool(dims) or hasattr(type(dims), "__index__"):
        return (_u32(dims, "dims"),) * 3
    if isinstance(dims, (str, bytes, bytearray)):
        raise TypeError("dims must be an int or 3 ints, got %s" % type(dims).__name__)
    d = tuple(_u32(n, "dims") for n in dims)
    if len(d) != 3:
        raise ValueError("dims needs 3 values (x, y, z), got %d" % len(d))
    return d


def _path(path, what="path"):
    """A file system path as bytes for C; a NUL inside would silently cut it
    short there, so it is refused like open() refuses it."""
    b = os.fsencode(path)
    if b"\0" in b:
        raise ValueError("embedded null byte in %s %r" % (what, path))
    return b


def _to_python(struct, skip=("size", "reserved", "reserved32")):
    """A ctypes struct as a dict: arrays and Vec3f as tuples, size and reserved left out."""
    out = {}
    for name, _type in struct._fields_:
        if name in skip:
            continue
        v = getattr(struct, name)
        if isinstance(v, _ffi.Vec3f):
            v = (v.x, v.y, v.z)
        elif isinstance(v, ctypes.Array):
            v = tuple(v)
        out[name] = v
    return out


def _stats_dict(s):
    d = _to_python(s)
    d["render_mode"] = _enum(RenderMode, d["render_mode"])
    return d


VolumeInfo = namedtuple("VolumeInfo", [n for n, _ in _ffi.VolumeInfo._fields_ if n != "size"])
VolumeInfo.__doc__ = "isocast_volume_info: dims (x, y, z), type, spacing, origin, value range, ..."
IndexInfo = namedtuple("IndexInfo", [n for n, _ in _ffi.IndexInfo._fields_
                                     if n not in ("size", "reserved32")])
IndexInfo.__doc__ = ("isocast_index_info: block size, blocks per axis, node counts, memory, "
                     "build time")


# ---- scene -----------------------------------------------------------------------
#: SURFACE_COLOR's default, the colour an :class:`IsoSurface` gets unless told.
DEFAULT_SURFACE_COLOR = (0.9, 0.85, 0.75)


@dataclass(frozen=True)
class Light(object):
    """One light of :meth:`Renderer.set_lights` (isocast_light).

    ``type`` is a :class:`LightType` (an unknown int is kept as it is and
    rejected by the library); ``vector`` is the direction the light travels
    (DIRECTIONAL) or its world position (POINT), unused by a HEADLIGHT;
    ``color`` the linear RGB intensity (>= 0); ``cast_shadows`` asks for hard
    shadows traced through the index.  Prefer the constructors
    :meth:`headlight`, :meth:`directional` and :meth:`point`.
    """
    type: int = LightType.HEADLIGHT
    vector: tuple = (0.0, 0.0, 0.0)
    color: tuple = (1.0, 1.0, 1.0)
    cast_shadows: bool = False

    def __post_init__(self):
        object.__setattr__(self, "type", _enum(LightType, _i32(self.type, "light type")))
        object.__setattr__(self, "vector", _floats(self.vector, 3, "vector"))
        object.__setattr__(self, "color", _floats(self.color, 3, "color"))
        shadows = _int(self.cast_shadows, "cast_shadows", allow_bool=True)
        if shadows not in (0, 1):
            raise ValueError("cast_shadows must be True/False (or 0/1), got %d" % shadows)
        object.__setattr__(self, "cast_shadows", bool(shadows))

    @classmethod
    def headlight(cls, color=(1.0, 1.0, 1.0), cast_shadows=False):
        """Light from the eye along each ray."""
        return cls(LightType.HEADLIGHT, (0.0, 0.0, 0.0), color, cast_shadows)

    @classmethod
    def directional(cls, direction, color=(1.0, 1.0, 1.0), cast_shadows=False):
        """A light at infinity travelling along ``direction`` (need not be unit)."""
        return cls(LightType.DIRECTIONAL, direction, color, cast_shadows)

    @classmethod
    def point(cls, position, color=(1.0, 1.0, 1.0), cast_shadows=False):
        """A light at a world position."""
        return cls(LightType.POINT, position, color, cast_shadows)

    def _to_c(self, out):
        out.type = int(self.type)
        out.vector = _ffi.Vec3f(*self.vector)
        out.color = _ffi.Vec3f(*self.color)
        out.cast_shadows = 1 if self.cast_shadows else 0


@dataclass(frozen=True)
class IsoSurface(object):
    """One isosurface of :meth:`Renderer.set_isosurfaces` (isocast_isosurface):
    the ``value``, its ``color`` (0..1) and ``opacity`` in (0, 1] -- below 1
    the surfaces behind it show through (up to ``Param.MAX_LAYERS`` layers)."""
    value: float
    color: tuple = DEFAULT_SURFACE_COLOR
    opacity: float = 1.0

    def __post_init__(self):
        object.__setattr__(self, "value", _real(self.value, "value"))
        object.__setattr__(self, "color", _floats(self.color, 3, "color"))
        object.__setattr__(self, "opacity", _real(self.opacity, "opacity"))

    def _to_c(self, out):
        out.value = self.value
        out.color = _ffi.Vec3f(*self.color)
        out.opacity = self.opacity


def _scene_array(items, cls, ctype, what):
    """A ctypes array of ``ctype`` from cls instances (or mappings of their fields)."""
    items = list(items)
    arr = (ctype * max(1, len(items)))()
    for i, item in enumerate(items):
        if isinstance(item, ctype):
            arr[i] = item
            continue
        if isinstance(item, dict):
            item = cls(**item)
        elif not isinstance(item, cls):
            raise TypeError("%s %d must be an isocast.%s, got %r" % (what, i, cls.__name__, item))
        item._to_c(arr[i])
    return arr, _u32(len(items), "count")


# ---- handles -------------------------------------------------------------------
_live = weakref.WeakSet()           # every open handle, for the exit handler
_keys = itertools.count(1)          # user_data keys for the C callbacks
_borrowed = {}                      # key -> _Loan of an array a volume reads in place
_frames = {}                        # key -> _Frame, from render() to its DONE event


class _Core(object):
    """What a handle's finalizer gets (never the Python object itself): the C
    pointer, the lock that orders "retain for a call" against close, and a
    renderer's last frame id."""
    __slots__ = ("ptr", "lock", "frame_id")

    def __init__(self, ptr):
        self.ptr = ptr
        self.lock = threading.Lock()
        self.frame_id = 0

    def take(self):
        """The pointer, once: later calls (and _held) see None."""
        with self.lock:
            ptr, self.ptr = self.ptr, None
        return ptr


class _Handle(object):
    """One owned reference to a C object."""
    _exit_order = 2
    _ptr_type = None
    _loans = ()                     # numpy arrays this object's volume reads in place

    def __init__(self, ptr):
        if not isinstance(ptr, self._ptr_type) or not ptr:
            raise TypeError("%s objects come from its constructors or classmethods"
                            % type(self).__name__)
        self._core = _Core(ptr)              # all the finalizer gets: never self
        self._finalizer = weakref.finalize(self, type(self)._free, self._core)
        _live.add(self)

    def _ptr(self):
        p = self._core.ptr
        if p is None:
            raise ValueError("this %s is closed" % type(self).__name__)
        return p

    @contextlib.contextmanager
    def _held(self):
        """The pointer with a reference of its own for the duration of a call,
        so that close() from another thread or from a frame callback cannot
        free the C object under a call that is still using it."""
        core = self._core
        with core.lock:                      # close() cannot take the pointer meanwhile
            p = core.ptr
            if p is None:
                raise ValueError("this %s is closed" % type(self).__name__)
            self._retain_fn(p)
        try:
            yield p
        finally:
            self._release_fn(p)

    @property
    def closed(self):
        return self._core.ptr is None

    def close(self):
        """Drops this object's reference; a second call does nothing."""
        self._loans = ()
        self._finalizer()

    def retain(self):
        """Another Python object owning a new reference to the same C object
        (``*_retain``); each one is closed on its own."""
        obj = type(self).__new__(type(self))
        with self._held() as p:
            _Handle.__init__(obj, self._retain_fn(p))
        obj._loans = self._loans
        return obj

    def __enter__(self):
        self._ptr()
        return self

    def __exit__(self, *exc):
        self.close()

    def __repr__(self):
        return "<isocast.%s%s>" % (type(self).__name__, " closed" if self.closed else "")


def _numpy():
    if _np is None:
        raise ImportError("this needs numpy (pip install numpy)")
    return _np


# dtype -> ScalarType for samples the library reads as they are
_NATIVE_TYPES = {("u", 1): ScalarType.U8, ("u", 2): ScalarType.U16, ("i", 2): ScalarType.I16,
                 ("f", 4): ScalarType.F32, ("f", 8): ScalarType.F64}
_TYPE_DTYPES = {ScalarType.U8: "u1", ScalarType.U16: "u2", ScalarType.I16: "i2",
                ScalarType.F32: "f4", ScalarType.F64: "f8"}


def _converted_type(dtype):
    """The ScalarType an unsupported dtype is converted to (losslessly where possible)."""
    k, n = dtype.kind, dtype.itemsize
    if k == "b":
        return ScalarType.U8
    if k == "i" and n == 1:
        return ScalarType.I16
    if k in "iu":
        return ScalarType.F64        # exact up to 2^53
    if k == "f":
        return ScalarType.F32 if n < 4 else ScalarType.F64
    raise TypeError("cannot make a volume of dtype %s" % dtype)


def _release_trampoline(user_data, data):
    # isocast_release_fn: may run on a library thread (ctypes takes the GIL).
    try:
        _borrowed.pop(user_data, None)
    except Exception:                # interpreter teardown: nothing left to release
        pass


_RELEASE = _ffi.RELEASE_FN(_release_trampoline)    # lives as long as the module


class _Loan(object):
    """A numpy array lent to a volume, with the memory it had when lent.

    numpy cannot stop ``a.resize(..., refcheck=False)`` from moving the data
    of an array that is lent, nor ``mmap.close()`` from unmapping a memmap's
    file; the library would then read freed memory.  :meth:`check` catches
    both before the library reads the samples again (a new index, a frame,
    a sample read); what happens while a frame is in flight cannot be caught.
    """
    __slots__ = ("array", "address", "nbytes", "maps")

    def __init__(self, array):
        self.array = array
        self.address = array.__array_interface__["data"][0]
        self.nbytes = array.nbytes
        maps, base = [], array
        while base is not None:                  # the mmap a (memmap) view rests on
            if isinstance(base, mmap.mmap):
                maps.append(base)
                break
            m = getattr(base, "_mmap", None)     # numpy.memmap keeps its mmap here
            if isinstance(m, mmap.mmap):
                maps.append(m)
                break
            base = getattr(base, "base", None)
        self.maps = tuple(maps)

    def check(self):
        a = self.array
        if a.__array_interface__["data"][0] != self.address or a.nbytes != self.nbytes:
            raise ValueError("the numpy array lent to this volume was resized or reallocated "
                             "(ndarray.resize with refcheck=False?) after Volume.from_array: "
                             "the volume's samples are gone")
        for m in self.maps:
            if m.closed:
                raise ValueError("the memory map of the numpy array lent to this volume was "
                                 "closed after Volume.from_array: the volume's samples are gone")


def _check_loans(loans):
    for loan in loans:
        loan.check()


class Volume(_Handle):
    """A 3D scalar volume (isocast_volume): immutable, usable from any thread.

    Make one with :meth:`from_array`, :meth:`from_buffer`, :meth:`generate`,
    :meth:`load` (NRRD, NIfTI-1, MetaImage), :meth:`load_raw` or :meth:`load_nrrd`.
    """
    _ptr_type = _ffi.VolumeP
    _retain_fn = staticmethod(lib.isocast_volume_retain)
    _release_fn = staticmethod(lib.isocast_volume_release)
    _exit_order = 2

    @staticmethod
    def _free(core):
        ptr = core.take()
        if ptr:
            lib.isocast_volume_release(ptr)

    @classmethod
    def from_array(cls, array, spacing=None, origin=None, copy=None):
        """A volume of a 3D numpy array of shape (nz, ny, nx): x varies fastest.

        Zero-copy when the layout allows: a C-contiguous, aligned, native-endian
        array of uint8, uint16, int16, float32 or float64 is lent to the library
        (``info().borrowed == 1``), which reads it in place; the volume keeps the
        array alive until the library releases it.  Do not modify the array while
        the volume (or an index or renderer made from it) exists.  Moving or
        freeing its memory behind numpy's back -- ``a.resize(..., refcheck=False)``,
        closing the ``mmap`` of a ``numpy.memmap`` -- is refused with
        ``ValueError`` at the next index build, frame or sample read; while a
        frame is in flight it is undefined behaviour.  Pass ``copy=True`` when
        the array may change.

        Otherwise the samples are copied into the library's own layout
        (``borrowed == 0``): non-contiguous or non-native arrays as they are,
        other dtypes converted first (bool -> uint8, int8 -> int16, 32/64-bit
        integers -> float64, float16 -> float32, longdouble -> float64).
        ``copy=True`` always copies; ``copy=False`` raises ``ValueError``
        instead of copying.  ``spacing`` and ``origin`` are (x, y, z).
        """
        np = _numpy()
        a = np.asarray(array)
        if a.ndim != 3:
            raise ValueError("a volume needs a 3D array (nz, ny, nx), got shape %s" % (a.shape,))
        st = _NATIVE_TYPES.get((a.dtype.kind, a.dtype.itemsize))
        borrow = (copy is not True and st is not None and a.flags.c_contiguous
                  and a.flags.aligned and a.dtype.isnative)
        if not borrow:
            if copy is False:
                raise ValueError("cannot read this array in place: it needs to be C-contiguous, "
                                 "aligned, native-endian uint8/uint16/int16/float32/float64 "
                                 "(dtype %s)" % a.dtype)
            if st is None:
                st = _converted_type(a.dtype)
            a = np.ascontiguousarray(a, dtype=np.dtype(_TYPE_DTYPES[st]))
        desc = _ffi.VolumeDesc()
        desc.dims[:] = [_u32(n, "dims") for n in a.shape[::-1]]
        desc.type = st
        desc.data = a.ctypes.data
        desc.data_size = a.nbytes
        if spacing is not None:
            desc.spacing = _vec3(spacing)
        if origin is not None:
            desc.origin = _vec3(origin)
        key = loan = None
        if borrow:
            key = next(_keys)
            loan = _Loan(a)
            _borrowed[key] = loan     # dropped by _release_trampoline
            desc.release_fn = _RELEASE
            desc.release_user_data = key
        out = _ffi.VolumeP()
        try:
            lib.isocast_volume_create(byref(out), byref(desc))
        except BaseException:
            if key is not None:       # on failure release_fn is never called
                _borrowed.pop(key, None)
            raise
        vol = cls(out)
        if loan is not None:
            vol._loans = (loan,)
        return vol

    @classmethod
    def from_buffer(cls, data, dims, scalar_type, spacing=None, origin=None):
        """A volume of raw samples (any bytes-like object, x fastest), copied by
        the library.  Needs no numpy."""
        mv = memoryview(data).cast("B")
        if mv.readonly:
            buf = (ctypes.c_char * mv.nbytes).from_buffer_copy(mv)
        else:
            buf = (ctypes.c_char * mv.nbytes).from_buffer(mv)
        desc = _ffi.VolumeDesc()
        desc.dims[:] = _dims3(dims)
        desc.type = _i32(scalar_type, "scalar type")
        desc.data = ctypes.addressof(buf) if mv.nbytes else None
        desc.data_size = mv.nbytes
        if spacing is not None:
            desc.spacing = _vec3(spacing)
        if origin is not None:
            desc.origin = _vec3(origin)
        out = _ffi.VolumeP()
        try:
            lib.isocast_volume_create(byref(out), byref(desc))
        finally:
            del buf
            mv.release()
        return cls(out)

    @classmethod
    def generate(cls, generator, dims=None, scalar_type=None, seed=0, params=None,
                 num_threads=0):
        """A built-in procedural volume (see :class:`Generator`); ``dims`` is an
        int (a cube) or (x, y, z), default 64; ``scalar_type`` None is the
        generator's natural type; ``params`` up to 4 floats, 0 = default."""
        desc = _ffi.GeneratorDesc()
        desc.generator = _i32(generator, "generator")
        desc.dims[:] = _dims3(dims)
        desc.type = _i32(scalar_type or 0, "scalar type")
        desc.seed = _u64(seed, "seed")
        if params is not None:
            p = [_real(x, "generator param") for x in params]
            if len(p) > 4:
                raise ValueError("at most 4 generator params")
            desc.params[:len(p)] = p
        desc.num_threads = _u32(num_threads, "num_threads")
        out = _ffi.VolumeP()
        lib.isocast_volume_generate(byref(out), byref(desc))
        return cls(out)

    @classmethod
    def load_raw(cls, path, dims, scalar_type, endian=Endian.NATIVE, header_offset=0,
                 spacing=None, origin=None):
        """A headerless file of samples, x fastest."""
        desc = _ffi.RawDesc()
        desc.path = _path(path)
        desc.dims[:] = _dims3(dims)
        desc.type = _i32(scalar_type, "scalar type")
        desc.endian = _i32(endian, "endian")
        desc.header_offset = _u64(header_offset, "header_offset")
        if spacing is not None:
            desc.spacing = _vec3(spacing)
        if origin is not None:
            desc.origin = _vec3(origin)
        out = _ffi.VolumeP()
        lib.isocast_volume_load_raw(byref(out), byref(desc))
        return cls(out)

    @classmethod
    def load(cls, path, format=FileFormat.AUTO, confine_data_files=False):
        """A NRRD, NIfTI-1 or MetaImage file, its format told from its content
        (or given).  ``confine_data_files`` keeps the data files a header names
        inside the header's directory (use it for files you did not make)."""
        desc = _ffi.LoadDesc()
        desc.format = _i32(format, "format")
        desc.flags = int(LoadFlag.CONFINE_DATA_FILES) if confine_data_files else 0
        out = _ffi.VolumeP()
        lib.isocast_volume_load(byref(out), os.fsencode(path), byref(desc))
        return cls(out)

    @classmethod
    def load_nrrd(cls, path):
        """A .nrrd file or a .nhdr header with its data file."""
        out = _ffi.VolumeP()
        lib.isocast_volume_load_nrrd(byref(out), _path(path))
        return cls(out)

    def info(self):
        """:class:`VolumeInfo` (dims are (x, y, z))."""
        s = _ffi.VolumeInfo()
        with self._held() as p:
            lib.isocast_volume_get_info(p, byref(s))
        d = _to_python(s)
        d["type"] = _enum(ScalarType, d["type"])
        d["format"] = _enum(FileFormat, d["format"])
        d["flags"] = VolumeFlag(d["flags"])
        return VolumeInfo(**d)

    def value(self, x, y, z):
        """Sample (x, y, z) as a float."""
        out = ctypes.c_double()
        x, y, z = _u32(x, "x"), _u32(y, "y"), _u32(z, "z")
        _check_loans(self._loans)
        with self._held() as p:
            lib.isocast_volume_get_value(p, x, y, z, byref(out))
        return out.value


class Index(_Handle):
    """The acceleration structure of a volume (isocast_index); serves every
    isovalue.  ``block_size`` 4 or 8 (None: 4), ``num_threads`` None: all CPUs."""
    _ptr_type = _ffi.IndexP
    _retain_fn = staticmethod(lib.isocast_index_retain)
    _release_fn = staticmethod(lib.isocast_index_release)
    _exit_order = 1

    def __init__(self, volume, block_size=None, num_threads=None):
        if not isinstance(volume, Volume):
            raise TypeError("Index needs a Volume, got %r" % (volume,))
        desc = None
        if block_size is not None or num_threads is not None:
            desc = _ffi.IndexDesc(block_size=_u32(block_size or 0, "block_size"),
                                  num_threads=_u32(num_threads or 0, "num_threads"))
        out = _ffi.IndexP()
        _check_loans(volume._loans)
        with volume._held() as vp:
            lib.isocast_index_build(byref(out), vp, byref(desc) if desc else None)
        _Handle.__init__(self, out)
        self._loans = volume._loans

    @classmethod
    def build(cls, volume, block_size=None, num_threads=None):
        """Same as ``Index(volume, ...)``."""
        return cls(volume, block_size, num_threads)

    @staticmethod
    def _free(core):
        ptr = core.take()
        if ptr:
            lib.isocast_index_release(ptr)

    def info(self):
        """:class:`IndexInfo`."""
        s = _ffi.IndexInfo()
        with self._held() as p:
            lib.isocast_index_get_info(p, byref(s))
        return IndexInfo(**_to_python(s))

    def intersect(self, origins, directions, isovalue, tnear=0.0, tfar=float("inf"), accuracy=None,
                  precision=None, normal_method=None, any_hit=False, normals=True):
        """Where world rays meet the isosurface (isocast_index_intersect): the
        hit a renderer frame finds for the same ray.  ``origins`` and
        ``directions`` are (N, 3) arrays (directions need not be unit length:
        t is in units of their length); ``tnear``/``tfar`` scalars or (N,)
        arrays.  Returns a dict of numpy arrays: ``t`` (N,) (inf: no hit),
        ``error`` (N,) (bound on |t - the crossing|), ``cell`` (N,) uint64
        (2**64-1: no hit), ``normal`` (N, 3) float32 (zeros with any_hit or
        normals=False).  ``any_hit`` answers occlusion only (t unrefined).
        Needs numpy.  Thread-safe: threads may query one index at once."""
        np = _numpy()
        o = np.ascontiguousarray(origins, dtype=np.float64).reshape(-1, 3)
        d = np.ascontiguousarray(directions, dtype=np.float64).reshape(-1, 3)
        if o.shape != d.shape:
            raise ValueError("origins and directions must have the same shape, got %s and %s" % (o.shape, d.shape))
        n = o.shape[0]
        rays = np.zeros(n, dtype=[("org", "<f8", 3), ("dir", "<f8", 3), ("tnear", "<f8"), ("tfar", "<f8")])
        rays["org"] = o
        rays["dir"] = d
        rays["tnear"] = tnear
        rays["tfar"] = tfar
        hits = np.zeros(n, dtype=[("t", "<f8"), ("error", "<f8"), ("cell", "<u8"), ("normal", "<f4", 3),
                                  ("reserved32", "<u4")])
        desc = _ffi.QueryDesc(isovalue=_real(isovalue, "isovalue"),
                              accuracy=_i32(accuracy or 0, "accuracy"),
                              precision=_i32(precision or 0, "precision"),
                              normal_method=_i32(normal_method or 0, "normal_method"),
                              flags=(1 if any_hit else 0) | (0 if normals else 2))
        assert rays.itemsize == ctypes.sizeof(_ffi.Ray) and hits.itemsize == ctypes.sizeof(_ffi.RayHit)
        with self._held() as p:
            lib.isocast_index_intersect(p, byref(desc), rays.ctypes.data_as(ctypes.POINTER(_ffi.Ray)),
                                        hits.ctypes.data_as(ctypes.POINTER(_ffi.RayHit)), n)
        return {"t": hits["t"].copy(), "error": hits["error"].copy(), "cell": hits["cell"].copy(),
                "normal": hits["normal"].copy()}


class FrameEventInfo(object):
    """What a frame callback receives (isocast_frame_info).

    ``color()`` and ``depth()`` copy the finished framebuffer out of a
    successful DONE event (numpy arrays, or bytes without numpy; None when
    absent); like the C pointers they are valid only during the callback.
    ``stats`` is the frame's statistics dict on a successful DONE, else None.
    """
    __slots__ = ("frame_id", "event", "status", "progress", "tiles_done", "tiles_total",
                 "width", "height", "stats", "_info")

    def __init__(self, info):
        self._info = info
        self.frame_id = info.frame_id
        self.event = _enum(FrameEvent, info.event)
        self.status = _enum(Status, info.status)
        self.progress = info.progress
        self.tiles_done = info.tiles_done
        self.tiles_total = info.tiles_total
        self.width = info.width
        self.height = info.height
        self.stats = None
        if info.has_field("stats") and info.stats:
            self.stats = _stats_dict(info.stats.contents)

    def _pixels(self, field, ctype_size, dtype, comps):
        info = self._info
        if info is None:
            raise RuntimeError("frame data is only valid during the callback")
        if not info.has_field(field):
            return None
        ptr = getattr(info, field)
        if not ptr:
            return None
        h, w = info.height, info.width
        raw = ctypes.string_at(ptr, w * h * comps * ctype_size)
        if _np is None:
            return raw
        shape = (h, w, comps) if comps > 1 else (h, w)
        return _np.frombuffer(raw, dtype=dtype).reshape(shape)

    def color(self):
        """RGBA8 (h, w, 4) of a successful DONE event, row 0 at the top."""
        return self._pixels("rgba8", 1, "uint8", 4)

    def depth(self):
        """Ray distance (h, w) float32 of a successful DONE event, +inf: no hit."""
        return self._pixels("depth", 4, "float32", 1)

    def __repr__(self):
        return ("FrameEventInfo(frame_id=%d, event=%r, status=%r, progress=%.3f, tiles=%d/%d)"
                % (self.frame_id, self.event, self.status, self.progress, self.tiles_done,
                   self.tiles_total))


class _Frame(object):
    """Python state of one frame: its callback and the exception it raised."""
    __slots__ = ("callback", "error", "done")

    def __init__(self, callback):
        self.callback = callback
        self.error = None
        self.done = False


def _frame_trampoline(info_p, key):
    # isocast_frame_fn, on the renderer's library thread (ctypes takes the GIL).
    # Exceptions never cross into C: the first one is kept, cancels the frame
    # and is re-raised by wait(); the callback is not called again after it.
    frame = None
    try:
        frame = _frames.get(key)
        if frame is None:
            return 0
        info = info_p.contents
        if info.event == FrameEvent.DONE:
            _frames.pop(key, None)                   # the last call for this frame
            frame.done = True
        if frame.error is not None:
            return 1
        ev = FrameEventInfo(info)
        try:
            result = frame.callback(ev)
        finally:
            ev._info = None
        return 1 if result else 0
    except BaseException as e:
        if frame is not None and frame.error is None:
            frame.error = e
        return 1


_FRAME_FN = _ffi.FRAME_FN(_frame_trampoline)       # lives as long as the module


#: The slice isocast_renderer_wait blocks for at a time inside render()/wait():
#: between slices the interpreter runs signal handlers, so Ctrl-C lands within
#: about this long (plus the library's cancel latency).
_WAIT_SLICE_MS = 20


def _wait_polling(ptr, frame_id, timeout):
    """isocast_renderer_wait in slices of at most _WAIT_SLICE_MS, so that
    signal handlers (Ctrl-C) run while a frame renders.  The caller holds a
    reference to ``ptr`` of its own for the whole wait."""
    deadline = None if timeout is None else time.monotonic() + max(0.0, timeout)
    while True:
        if deadline is None:
            ms = _WAIT_SLICE_MS
        else:
            ms = int(min(_WAIT_SLICE_MS, max(0.0, (deadline - time.monotonic()) * 1000.0)))
        try:
            lib.isocast_renderer_wait(ptr, frame_id, ms)
            return
        except IsocastError as e:
            if e.code != Status.TIMEOUT or (deadline is not None and time.monotonic() >= deadline):
                raise


def _cancel_and_wait(ptr, frame_id):
    """After an interrupt: cancel the frame and wait for it to end, in slices.
    A second interrupt meanwhile propagates at once; the frame then ends on its
    own (it holds its own reference to the renderer)."""
    try:
        lib.isocast_renderer_cancel(ptr, frame_id)
        _wait_polling(ptr, frame_id, None)
    except IsocastError:                            # CANCELLED, or the frame's own failure
        pass


class Renderer(_Handle):
    """Renders an index (isocast_renderer).  Parameters are typed and staged
    (:meth:`set`, :meth:`get`); a frame snapshots them.  One frame at a time.

    Methods may be called from any thread.  Closing a renderer cancels the
    frame in flight, if any, and waits for it (unless closed from that frame's
    own callback, which cannot wait); a :meth:`render` or :meth:`wait` that is
    blocked on the frame meanwhile keeps the C renderer alive until it returns
    and then raises ``IsocastError`` (``CANCELLED``) -- or returns normally if
    the frame had already finished.  In Jupyter a renderer shows its last
    finished frame (:meth:`_repr_png_`).
    """
    _ptr_type = _ffi.RendererP
    _retain_fn = staticmethod(lib.isocast_renderer_retain)
    _release_fn = staticmethod(lib.isocast_renderer_release)
    _exit_order = 0

    def __init__(self, index):
        if not isinstance(index, Index):
            raise TypeError("Renderer needs an Index, got %r" % (index,))
        out = _ffi.RendererP()
        with index._held() as ip:
            lib.isocast_renderer_create(byref(out), ip)
        _Handle.__init__(self, out)
        self._loans = index._loans

    def _init_state(self):
        if not hasattr(self, "_pending"):
            self._pending = {}          # frame_id -> _Frame, until waited for

    @staticmethod
    def _free(core):
        with core.lock:                 # see _start: one of the two cancels a new frame
            ptr, core.ptr = core.ptr, None
            fid = core.frame_id
        if not ptr:
            return
        if fid:
            try:
                lib.isocast_renderer_cancel(ptr, fid)
                lib.isocast_renderer_wait(ptr, fid, -1)
            except IsocastError:        # CANCELLED; or closed from its own callback
                pass
        lib.isocast_renderer_release(ptr)

    @property
    def frame_id(self):
        """Id of the last frame started through this object (0: none)."""
        return self._core.frame_id

    # -- parameters
    def set(self, param, value, type=None):
        """Sets a parameter with the C setter of its type ("int", "float",
        "double" or "vec3"; ``type`` overrides the table, which a parameter
        unknown to this module needs unless the value's type says it).

        Values are checked for their kind: an int parameter takes an integer
        (int, IntEnum, numpy integer) and refuses a float, str or bool -- except
        the 0/1 switches HYBRID_ADAPTIVE, CLIP_BOX, CLIP_CAP and
        BACKGROUND_GRADIENT, which also take True/False; a float parameter takes
        any real number (int, float, numpy scalar) and refuses a str or bool;
        a vec3 takes 3 such numbers.  Otherwise ``TypeError``."""
        kind = type or _param_kind(param)
        if kind is None:
            if _is_bool(value) or hasattr(value.__class__, "__index__"):
                kind = "int"
            elif isinstance(value, float) or (_np is not None and isinstance(value, _np.floating)):
                kind = "double"
            else:
                kind = "vec3"
        if kind not in _PARAM_KINDS:
            raise ValueError("type must be one of %s" % (_PARAM_KINDS,))
        p = _i32(param, "param")
        what = "value of %s" % (getattr(param, "name", param),)
        if kind == "int":
            v = _i32(value, what, allow_bool=param in _BOOL_PARAMS)
        elif kind == "vec3":
            v = tuple(_floats(value, 3, what))
        else:
            v = _real(value, what)
        with self._held() as ptr:
            if kind == "int":
                lib.isocast_renderer_set_int(ptr, p, v)
            elif kind == "float":
                lib.isocast_renderer_set_float(ptr, p, v)
            elif kind == "double":
                lib.isocast_renderer_set_double(ptr, p, v)
            else:
                lib.isocast_renderer_set_vec3d(ptr, p, (ctypes.c_double * 3)(*v))

    def get(self, param, type=None):
        """A parameter's staged value: int (an enum member where one applies;
        a 0/1 switch stays an int), float, or a tuple of 3 floats."""
        kind = type or _param_kind(param)
        if kind is None:
            raise ValueError("parameter %r is unknown to this library: pass type=" % (param,))
        if kind not in _PARAM_KINDS:
            raise ValueError("type must be one of %s" % (_PARAM_KINDS,))
        p = _i32(param, "param")
        with self._held() as ptr:
            if kind == "int":
                out = ctypes.c_int32()
                lib.isocast_renderer_get_int(ptr, p, byref(out))
                cls = _PARAM_ENUMS.get(param)
                return _enum(cls, out.value) if cls else out.value
            if kind == "float":
                out = ctypes.c_float()
                lib.isocast_renderer_get_float(ptr, p, byref(out))
                return out.value
            if kind == "double":
                out = ctypes.c_double()
                lib.isocast_renderer_get_double(ptr, p, byref(out))
                return out.value
            out = (ctypes.c_double * 3)()
            lib.isocast_renderer_get_vec3d(ptr, p, out)
            return (out[0], out[1], out[2])

    def set_orbit(self, phi_deg, theta_deg, zoom=1.0):
        """The paper's views: eye on a sphere at zenith phi, azimuth theta
        (degrees, z up); zoom 1 frames the volume, 4 is the Close view."""
        args = (_real(phi_deg, "phi"), _real(theta_deg, "theta"), _real(zoom, "zoom"))
        with self._held() as ptr:
            lib.isocast_renderer_set_orbit(ptr, *args)

    # -- scene
    def set_lights(self, lights=()):
        """Lights the scene with 1..8 :class:`Light` objects; an empty list
        restores the single headlight without shadows.  Staged like the
        parameters.  More than 8, a bad type, vector or colour: IsocastError."""
        arr, n = _scene_array(lights, Light, _ffi.Light, "light")
        with self._held() as ptr:
            lib.isocast_renderer_set_lights(ptr, arr if n else None, n, ctypes.sizeof(_ffi.Light))

    def set_isosurfaces(self, surfaces=()):
        """Draws 1..8 :class:`IsoSurface` objects together (the first crossing
        of any of them along a ray is its first hit); an empty list goes back
        to ``Param.ISOVALUE`` alone.  More than 8, a non-finite value, a colour
        outside 0..1 or an opacity outside (0, 1]: IsocastError."""
        arr, n = _scene_array(surfaces, IsoSurface, _ffi.IsoSurface, "isosurface")
        with self._held() as ptr:
            lib.isocast_renderer_set_isosurfaces(ptr, arr if n else None, n,
                                                 ctypes.sizeof(_ffi.IsoSurface))

    def set_clip_planes(self, planes=()):
        """0..6 world clip planes, each 4 numbers (nx, ny, nz, d): points with
        n.p + d >= 0 are kept.  More than 6, a non-finite value or a zero
        normal: IsocastError; a plane without 4 values: ValueError."""
        flat = []
        for i, plane in enumerate(planes):
            flat.extend(_floats(plane, 4, "clip plane %d" % i))
        n = _u32(len(flat) // 4, "count")
        arr = (ctypes.c_float * max(1, len(flat)))(*flat)
        with self._held() as ptr:
            lib.isocast_renderer_set_clip_planes(ptr, arr if n else None, n)

    def plan(self):
        """What a frame with the staged settings will run (isocast_frame_plan),
        as a dict: ``stages`` the names of its stages (``"TRACE"``,
        ``"NORMALS"``, ... lowest bit first; see :class:`Stage`),
        ``stage_mask`` the raw bitmask, and the counts ``num_isosurfaces``,
        ``num_lights``, ``num_shadow_lights``, ``ao_samples``,
        ``num_clip_planes``, ``max_layers``, ``secondary_rays_per_hit``."""
        s = _ffi.FramePlan()
        with self._held() as ptr:
            lib.isocast_renderer_get_plan(ptr, byref(s))
        d = _to_python(s)
        mask = d.pop("stages")
        out = {"stages": stage_names(mask), "stage_mask": mask}
        out.update(d)
        return out

    # -- frames
    def _start(self, ptr, callback):
        """isocast_renderer_render on ``ptr`` (held by the caller); the frame id."""
        self._init_state()
        _check_loans(self._loans)
        fid = ctypes.c_uint64()
        if callback is None:
            lib.isocast_renderer_render(ptr, _ffi.NULL_FRAME_FN, None, byref(fid))
        else:
            if not callable(callback):
                raise TypeError("callback must be callable")
            frame = _Frame(callback)
            key = next(_keys)
            _frames[key] = frame                     # DONE (maybe before render returns) drops it
            try:
                lib.isocast_renderer_render(ptr, _FRAME_FN, key, byref(fid))
            except BaseException:
                _frames.pop(key, None)               # on an error return fn is never called
                raise
            # forget finished frames nobody waited for, unless their callback raised
            for old in [k for k, f in self._pending.items() if f.done and f.error is None]:
                del self._pending[old]
            self._pending[fid.value] = frame
        core = self._core
        with core.lock:
            core.frame_id = fid.value
            closed = core.ptr is None
        if closed:                      # close() ran before the id was known: it could not cancel
            lib.isocast_renderer_cancel(ptr, fid.value)
        return fid.value

    def _finish(self, ptr, fid, timeout):
        """Waits for frame ``fid`` on ``ptr`` (held by the caller) and raises
        what its callback raised, or the frame's failure."""
        self._init_state()
        try:
            _wait_polling(ptr, fid, timeout)
            failure = None
        except IsocastError as e:
            if e.code == Status.TIMEOUT:
                raise
            failure = e
        frame = self._pending.get(fid)
        if frame is not None and frame.done:         # else the wait itself failed
            del self._pending[fid]
            if frame.error is not None:
                error, frame.error = frame.error, None
                raise error
        if failure is not None:
            raise failure

    def render_async(self, callback=None):
        """Starts a frame and returns its id at once; finish it with :meth:`wait`.

        ``callback(info)`` (a :class:`FrameEventInfo`) runs on a library thread
        for each PROGRESS event and the final DONE event; returning True
        cancels the frame.  An exception raised in it cancels the frame and is
        re-raised by :meth:`wait`.  It must not call :meth:`wait`.
        """
        with self._held() as ptr:
            return self._start(ptr, callback)

    def wait(self, frame_id=None, timeout=None):
        """Blocks until the frame (default: the last one started) is done.

        Raises the exception its callback raised, if any; else IsocastError
        for a failed or cancelled frame (CANCELLED), or TIMEOUT after
        ``timeout`` seconds (the frame then goes on; wait again).
        """
        fid = self.frame_id if frame_id is None else _u64(frame_id, "frame_id")
        if timeout is not None:
            timeout = _real(timeout, "timeout")
        with self._held() as ptr:
            self._finish(ptr, fid, timeout)

    def cancel(self, frame_id=None):
        """Requests cancellation of the frame (default: the last one started);
        a frame no longer in flight is not an error."""
        fid = self.frame_id if frame_id is None else _u64(frame_id, "frame_id")
        with self._held() as ptr:
            lib.isocast_renderer_cancel(ptr, fid)

    def render(self, callback=None):
        """Renders one frame and blocks until it is done (see
        :meth:`render_async` for ``callback``); returns the frame id.

        Interrupted (Ctrl-C: KeyboardInterrupt, or any other BaseException
        raised while it waits), it cancels the frame and waits for it to end
        before re-raising; a second interrupt during that wait propagates at
        once.  Closed meanwhile (from the callback or another thread), it
        raises IsocastError CANCELLED once the frame has ended."""
        with self._held() as ptr:
            fid = self._start(ptr, callback)
            try:
                self._finish(ptr, fid, None)
            except Exception:
                raise
            except BaseException:                    # KeyboardInterrupt and the like
                try:
                    _cancel_and_wait(ptr, fid)
                finally:
                    self._pending.pop(fid, None)
                raise
        return fid

    # -- output
    def _read_channel(self, channel, alloc):
        """Reads a channel into alloc(width, height, pixel_size) -> (buffer, nbytes, result).

        The size of the last finished frame comes from get_stats; if another
        thread finishes a frame between that and the copy (the copy then
        fails for a larger frame, or holds the wrong one), the frame id moves
        and the read is done again, so the result never mixes two frames."""
        ch = _i32(channel, "channel")
        with self._held() as ptr:
            px = lib.isocast_channel_pixel_size(ch)
            if px == 0:                              # let the library report the unknown channel
                lib.isocast_renderer_read_channel(ptr, ch, ctypes.byref(ctypes.c_char()), 1)
            s = _ffi.FrameStats()
            lib.isocast_renderer_get_stats(ptr, byref(s))
            while True:
                frame = s.frame_id
                buf, nbytes, result = alloc(s.width, s.height, px)
                try:
                    lib.isocast_renderer_read_channel(ptr, ch, buf, nbytes)
                except IsocastError as e:
                    if e.code != Status.INVALID_ARGUMENT:
                        raise
                    lib.isocast_renderer_get_stats(ptr, byref(s))
                    if s.frame_id == frame:
                        raise
                    continue
                lib.isocast_renderer_get_stats(ptr, byref(s))
                if s.frame_id == frame:
                    return result

    def read_bytes(self, channel):
        """The last finished frame's channel as bytes, row 0 at the top, tightly packed."""
        def alloc(w, h, px):
            cbuf = ctypes.create_string_buffer(w * h * px)
            return cbuf, len(cbuf), cbuf
        return self._read_channel(channel, alloc).raw

    def read(self, channel):
        """The last finished frame's channel: a numpy array shaped (h, w) or
        (h, w, c) -- COLOR uint8 (h, w, 4), DEPTH float32 (h, w), NORMAL
        float32 (h, w, 3), CELL uint32 (h, w), POSITION float32 (h, w, 3),
        SURFACE_ID int32 (h, w) (-1: no hit), HIT_MASK uint8 (h, w) -- or
        bytes without numpy."""
        if _np is None:
            return self.read_bytes(channel)

        def alloc(w, h, px):
            dtype, comps = _CHANNEL_LAYOUT.get(channel, ("uint8", px))
            arr = _np.empty((h, w, comps) if comps > 1 else (h, w), dtype=dtype)
            return arr.ctypes.data, arr.nbytes, arr
        return self._read_channel(channel, alloc)

    def write_png(self, path):
        """The colour channel as an 8-bit RGBA PNG (a path with a NUL: ValueError)."""
        b = _path(path)
        with self._held() as ptr:
            lib.isocast_renderer_write_png(ptr, b)

    def write_depth_png(self, path):
        """The depth channel as a 16-bit grey PNG (near bright, no hit 0)."""
        b = _path(path)
        with self._held() as ptr:
            lib.isocast_renderer_write_depth_png(ptr, b)

    def _repr_png_(self):
        """The last finished frame as PNG bytes, for Jupyter/IPython's rich
        display (the same file :meth:`write_png` writes); None while there is
        none to show (closed, no finished frame yet, a frame in flight), so
        that the text repr is shown instead."""
        if self.closed:
            return None
        fd, path = tempfile.mkstemp(prefix="isocast-", suffix=".png")
        os.close(fd)
        try:
            try:
                self.write_png(path)
            except IsocastError as e:
                if e.code == Status.INVALID_OPERATION:
                    return None
                raise
            except ValueError:                       # closed meanwhile
                return None
            with open(path, "rb") as f:
                return f.read()
        finally:
            os.unlink(path)

    def stats(self):
        """Statistics of the last finished frame (isocast_frame_stats) as a dict."""
        s = _ffi.FrameStats()
        with self._held() as ptr:
            lib.isocast_renderer_get_stats(ptr, byref(s))
        return _stats_dict(s)

    def thread_stats(self, thread):
        """Statistics of one thread (0 .. stats()['num_threads'] - 1) as a dict."""
        s = _ffi.ThreadStats()
        t = _u32(thread, "thread")
        with self._held() as ptr:
            lib.isocast_renderer_get_thread_stats(ptr, t, byref(s))
        return _to_python(s)


# ---- one call: array in, image out ------------------------------------------------
_VIEW_KEYS = {"eye": Param.CAMERA_EYE, "target": Param.CAMERA_TARGET, "up": Param.CAMERA_UP,
              "fovy": Param.CAMERA_FOVY}


def _size2(size):
    """(width, height) from an int (a square) or a pair."""
    if _is_bool(size) or hasattr(size.__class__, "__index__"):
        n = _int(size, "size")
        return n, n
    w, h = size
    return _int(w, "width"), _int(h, "height")


def _apply_view(r, view):
    if view is None:
        return                                       # the library's orbit (60, 30, 1)
    if isinstance(view, dict):
        unknown = sorted(set(view) - set(_VIEW_KEYS))
        if unknown:
            raise ValueError("unknown view keys %s (use %s)" % (unknown, sorted(_VIEW_KEYS)))
        for key in ("target", "up", "eye", "fovy"):
            if key in view:
                r.set(_VIEW_KEYS[key], view[key])
        return
    if isinstance(view, (str, bytes)):
        raise TypeError("view must be None, (phi, theta[, zoom]) or a dict, got %r" % (view,))
    try:
        v = tuple(view)
    except TypeError:
        raise TypeError("view must be None, (phi, theta[, zoom]) or a dict, got %r"
                        % (view,)) from None
    if len(v) not in (2, 3):
        raise ValueError("an orbit view is (phi, theta) or (phi, theta, zoom), got %d values"
                         % len(v))
    r.set_orbit(*v)


def render(volume, isovalue=None, spacing=None, view=None, size=512, origin=None, params=None):
    """Renders one frame of an isosurface in one call and returns its colour
    as a numpy array shaped (height, width, 4), dtype uint8 (RGBA, row 0 at
    the top; background pixels have alpha 0).

    ``volume`` is a 3D numpy array shaped (nz, ny, nx) -- x varies fastest --
    or an :class:`isocast.Volume`.  An array is read in place when its layout
    allows (see :meth:`Volume.from_array`) and copied otherwise; either way the
    library has let go of it when this returns, and it is never written.
    ``isovalue`` None takes the library's default (the volume's suggested
    isovalue, else the middle of its value range).  ``spacing`` and ``origin``
    are (x, y, z) of an array's samples (not with a Volume, which has its own).

    ``view`` is where the camera is:

    * None: the library's default, the orbit (60, 30, 1);
    * ``(phi, theta)`` or ``(phi, theta, zoom)``: an orbit around the volume's
      centre (:meth:`Renderer.set_orbit`): zenith angle phi and azimuth theta
      in degrees (z up), zoom 1 frames the whole volume, larger is closer;
    * a dict with any of ``"eye"``, ``"target"``, ``"up"`` (world (x, y, z))
      and ``"fovy"`` (degrees): set as the CAMERA_* parameters over the
      default orbit's values.

    ``size`` is an int (a square image) or (width, height).  ``params`` maps
    more :class:`Param` values to set last (e.g. ``{Param.NUM_THREADS: 2}``).
    Needs numpy.  Ctrl-C cancels the frame.  Failures raise IsocastError
    (e.g. an isovalue no sample reaches gives an empty image, not an error).
    """
    _numpy()
    width, height = _size2(size)
    if isinstance(volume, Volume):
        if spacing is not None or origin is not None:
            raise ValueError("a Volume has its own spacing and origin: pass them to "
                             "Volume.from_array instead")
        vol = volume.retain()
    else:
        vol = Volume.from_array(volume, spacing=spacing, origin=origin)
    try:
        with Index(vol) as index, Renderer(index) as r:
            r.set(Param.IMAGE_WIDTH, width)
            r.set(Param.IMAGE_HEIGHT, height)
            if isovalue is not None:
                r.set(Param.ISOVALUE, isovalue)
            _apply_view(r, view)
            for param, value in (params or {}).items():
                r.set(param, value)
            r.render()
            return r.read(Channel.COLOR)
    finally:
        vol.close()


# ---- interpreter exit ------------------------------------------------------------
def _close_all_at_exit():
    """Closes what is still open while the interpreter can still run the
    callbacks: renderers first (their frames cancelled and waited for), then
    indices, then volumes; then gives a library thread that drops the last
    reference of a borrowed volume a moment to run its release_fn."""
    for h in sorted(list(_live), key=lambda h: h._exit_order):
        try:
            h.close()
        except Exception:
            pass
    deadline = time.monotonic() + 2.0
    while _borrowed and time.monotonic() < deadline:
        time.sleep(0.001)


atexit.register(_close_all_at_exit)
