"""ctypes layer of the isocast binding: loading, struct mirrors, prototypes.

This module knows C and nothing else.  Every public struct of
``include/isocast/isocast.h`` is mirrored field for field (C enums are
``c_int``), every ``ISOCAST_API`` function is declared once in ``PROTOTYPES``,
and every function that returns an ``isocast_status`` gets an ``errcheck``
that turns a negative status into :class:`IsocastError`.  Review this file
against the header whenever the header changes; the tests compare the two.
"""
import ctypes
import ctypes.util
import os
import sys
from ctypes import (CFUNCTYPE, POINTER, Structure, c_char_p, c_double, c_float,
                    c_int, c_int32, c_size_t, c_uint8, c_uint32, c_uint64,
                    c_void_p)

__all__ = ["ABI_MAJOR", "IsocastError", "lib", "LIBRARY_PATH", "PROTOTYPES"]

#: The soname major (``libisocast.so.0``) these bindings were written for.
ABI_MAJOR = 0


class IsocastError(Exception):
    """A libisocast call returned a negative ``isocast_status``.

    ``status`` is the library's name for it (``"ISOCAST_ERR_IO"``), ``message``
    the calling thread's ``isocast_last_error_message()`` read right after the
    call, and ``code`` the integer status (compare it with ``isocast.Status``).
    """

    def __init__(self, status, message, code):
        super().__init__(status, message, code)
        self.status = status
        self.message = message
        self.code = code

    def __str__(self):
        return "%s: %s" % (self.status, self.message)


# ---- opaque handles: distinct pointer types, so a volume is never passed as an index
class _Volume(Structure):
    pass


class _Index(Structure):
    pass


class _Renderer(Structure):
    pass


VolumeP = POINTER(_Volume)
IndexP = POINTER(_Index)
RendererP = POINTER(_Renderer)


# ---- plain value types and versioned structs (exact field order of the header)
class Vec3f(Structure):
    _fields_ = [("x", c_float), ("y", c_float), ("z", c_float)]


#: typedef void (*isocast_release_fn)(void *user_data, const void *data);
RELEASE_FN = CFUNCTYPE(None, c_void_p, c_void_p)


class _Versioned(Structure):
    """A struct whose first field is ``size_t size``: the constructor sets it,
    like the header's ``*_INIT`` macros."""

    def __init__(self, *args, **kw):
        super().__init__(*args, **kw)
        self.size = ctypes.sizeof(type(self))

    def has_field(self, name):
        """``ISOCAST_HAS_FIELD``: is ``self.size`` large enough to hold ``name``?"""
        f = getattr(type(self), name)
        return self.size >= f.offset + f.size


class VolumeDesc(_Versioned):
    _fields_ = [("size", c_size_t), ("dims", c_uint32 * 3), ("type", c_int),
                ("spacing", Vec3f), ("origin", Vec3f), ("data", c_void_p),
                ("data_size", c_size_t), ("release_fn", RELEASE_FN),
                ("release_user_data", c_void_p), ("reserved", c_uint64 * 4)]


class RawDesc(_Versioned):
    _fields_ = [("size", c_size_t), ("path", c_char_p), ("dims", c_uint32 * 3),
                ("type", c_int), ("endian", c_int), ("header_offset", c_uint64),
                ("spacing", Vec3f), ("origin", Vec3f), ("reserved", c_uint64 * 4)]


class GeneratorDesc(_Versioned):
    _fields_ = [("size", c_size_t), ("generator", c_int), ("dims", c_uint32 * 3),
                ("type", c_int), ("seed", c_uint64), ("params", c_double * 4),
                ("num_threads", c_uint32), ("reserved32", c_uint32),
                ("reserved", c_uint64 * 3)]


class VolumeInfo(_Versioned):
    _fields_ = [("size", c_size_t), ("dims", c_uint32 * 3), ("type", c_int),
                ("spacing", Vec3f), ("origin", Vec3f), ("value_min", c_double),
                ("value_max", c_double), ("suggested_isovalue", c_double),
                ("sample_bytes", c_uint64), ("borrowed", c_uint32),
                ("nonfinite_count", c_uint32),
                # since 0.2
                ("flags", c_uint32), ("format", c_int)]


class LoadDesc(_Versioned):
    _fields_ = [("size", c_size_t), ("format", c_int), ("flags", c_uint32),
                ("reserved", c_uint64 * 4)]


class IndexDesc(_Versioned):
    _fields_ = [("size", c_size_t), ("block_size", c_uint32), ("num_threads", c_uint32),
                ("reserved", c_uint64 * 4)]


class QueryDesc(_Versioned):
    _fields_ = [("size", c_size_t), ("isovalue", c_double), ("accuracy", c_int),
                ("precision", c_int), ("normal_method", c_int), ("flags", c_uint32),
                ("reserved", c_uint64 * 4)]


class Ray(Structure):
    _fields_ = [("org", c_double * 3), ("dir", c_double * 3), ("tnear", c_double), ("tfar", c_double)]


class RayHit(Structure):
    _fields_ = [("t", c_double), ("error", c_double), ("cell", c_uint64), ("normal", c_float * 3),
                ("reserved32", c_uint32)]


class IndexInfo(_Versioned):
    _fields_ = [("size", c_size_t), ("block_size", c_uint32), ("blocks", c_uint32 * 3),
                ("num_blocks", c_uint64), ("num_bono_nodes", c_uint64),
                ("bono_depth", c_uint32), ("reserved32", c_uint32),
                ("index_bytes", c_uint64), ("sample_bytes", c_uint64),
                ("build_ms", c_double)]


# ---- scene: lights, isosurfaces (plain arrays passed with their element size)
class Light(Structure):
    """isocast_light: ``type`` is an isocast_light_type; ``vector`` the
    direction the light travels (DIRECTIONAL) or its position (POINT)."""
    _fields_ = [("type", c_int), ("vector", Vec3f), ("color", Vec3f),
                ("cast_shadows", c_uint32)]


class IsoSurface(Structure):
    """isocast_isosurface: an isovalue with its colour and opacity in (0, 1]."""
    _fields_ = [("value", c_double), ("color", Vec3f), ("opacity", c_float)]


class FramePlan(_Versioned):
    _fields_ = [("size", c_size_t), ("stages", c_uint32), ("num_isosurfaces", c_uint32),
                ("num_lights", c_uint32), ("num_shadow_lights", c_uint32),
                ("ao_samples", c_uint32), ("num_clip_planes", c_uint32),
                ("max_layers", c_uint32), ("secondary_rays_per_hit", c_uint32)]


class FrameStats(_Versioned):
    _fields_ = [("size", c_size_t), ("frame_id", c_uint64),
                ("width", c_uint32), ("height", c_uint32),
                ("num_threads", c_uint32), ("render_mode", c_uint32),
                ("rays_cast", c_uint64), ("traversal_steps", c_uint64),
                ("cells_tested", c_uint64), ("hits", c_uint64), ("misses", c_uint64),
                ("bono_nodes_visited", c_uint64), ("blocks_projected", c_uint64),
                ("lists_empty", c_uint64), ("lists_partial", c_uint64),
                ("lists_full", c_uint64), ("miss_after_partial", c_uint64),
                ("miss_after_full", c_uint64), ("resumed", c_uint64),
                ("time_phase1_ms", c_double), ("time_schedule_ms", c_double),
                ("time_phase2_ms", c_double), ("time_total_ms", c_double),
                ("evaluations", c_uint64), ("hybrid_k", c_uint32), ("reserved32", c_uint32),
                ("nodes_listed", c_uint64)]


class ThreadStats(_Versioned):
    _fields_ = [("size", c_size_t), ("rays_cast", c_uint64), ("traversal_steps", c_uint64),
                ("cells_tested", c_uint64), ("hits", c_uint64),
                ("blocks_projected", c_uint64), ("tasks", c_uint64),
                ("time_phase1_ms", c_double), ("time_phase2_ms", c_double)]


class FrameInfo(Structure):
    """Handed out by the library (which sets ``size``); read a field only if
    ``has_field`` says the library's struct is large enough to contain it."""
    _fields_ = [("size", c_size_t), ("frame_id", c_uint64), ("event", c_int),
                ("status", c_int), ("progress", c_float),
                ("tiles_done", c_uint32), ("tiles_total", c_uint32),
                ("width", c_uint32), ("height", c_uint32),
                ("rgba8", POINTER(c_uint8)), ("depth", POINTER(c_float)),
                ("stats", POINTER(FrameStats))]

    has_field = _Versioned.has_field


#: typedef int (*isocast_frame_fn)(const isocast_frame_info *info, void *user_data);
FRAME_FN = CFUNCTYPE(c_int, POINTER(FrameInfo), c_void_p)
#: A NULL isocast_frame_fn (ctypes does not accept None for a CFUNCTYPE argument).
NULL_FRAME_FN = FRAME_FN()

#: Every public struct mirror, by its C name (the tests check their layout).
STRUCTS = {
    "isocast_vec3f": Vec3f, "isocast_volume_desc": VolumeDesc,
    "isocast_raw_desc": RawDesc, "isocast_generator_desc": GeneratorDesc,
    "isocast_load_desc": LoadDesc,
    "isocast_volume_info": VolumeInfo, "isocast_index_desc": IndexDesc,
    "isocast_index_info": IndexInfo, "isocast_light": Light,
    "isocast_query_desc": QueryDesc, "isocast_ray": Ray, "isocast_ray_hit": RayHit,
    "isocast_isosurface": IsoSurface, "isocast_frame_plan": FramePlan,
    "isocast_frame_stats": FrameStats,
    "isocast_thread_stats": ThreadStats, "isocast_frame_info": FrameInfo,
}


# ---- loading -------------------------------------------------------------------
def _candidates():
    """Where to look after $ISOCAST_LIBRARY, in order: the copy bundled next to
    this module (what ``pip install ./bindings/python`` puts there), then the
    system's loader."""
    if sys.platform == "win32":
        names = ["isocast-%d.dll" % ABI_MAJOR, "libisocast-%d.dll" % ABI_MAJOR, "isocast.dll"]
    elif sys.platform == "darwin":
        names = ["libisocast.%d.dylib" % ABI_MAJOR]
    else:
        names = ["libisocast.so.%d" % ABI_MAJOR]
    here = os.path.dirname(os.path.abspath(__file__))
    found = [os.path.join(here, n) for n in names if os.path.exists(os.path.join(here, n))]
    found += names                                  # the dynamic loader's search path
    system = ctypes.util.find_library("isocast")
    if system:
        found.append(system)
    return found


def _load():
    explicit = os.environ.get("ISOCAST_LIBRARY")
    if explicit:                                    # an explicit override never falls back
        try:
            return ctypes.CDLL(explicit), explicit  # CDLL releases the GIL during each call
        except OSError as e:
            raise ImportError("cannot load ISOCAST_LIBRARY=%r: %s" % (explicit, e)) from None
    errors = []
    for name in _candidates():
        try:
            return ctypes.CDLL(name), name
        except OSError as e:
            errors.append(str(e))
    raise ImportError("cannot load libisocast (soname major %d): pip install ./bindings/python "
                      "bundles one, or install it, or set ISOCAST_LIBRARY to its path "
                      "(tried: %s)" % (ABI_MAJOR, "; ".join(errors)))


lib, LIBRARY_PATH = _load()


def _decode(b):
    return b.decode("utf-8", "replace") if b else ""


def _check(status, func, args):
    """errcheck: runs on the calling thread right after the call, so the
    thread-local message is the one of this failure."""
    if status < 0:
        message = _decode(lib.isocast_last_error_message())
        name = _decode(lib.isocast_status_name(status))
        raise IsocastError(name, message or func.__name__, status)
    return status


_ST = c_int                                         # isocast_status
_ENUM = c_int                                       # any other C enum

#: (name, argtypes, restype, checked): one line per ISOCAST_API function, in
#: header order.  ``checked`` functions return isocast_status and raise on < 0.
PROTOTYPES = [
    ("isocast_status_name", [_ST], c_char_p, False),
    ("isocast_last_error_message", [], c_char_p, False),
    ("isocast_version_number", [], c_uint32, False),
    ("isocast_version_string", [], c_char_p, False),
    ("isocast_scalar_size", [_ENUM], c_size_t, False),
    # volume
    ("isocast_volume_create", [POINTER(VolumeP), POINTER(VolumeDesc)], _ST, True),
    ("isocast_volume_retain", [VolumeP], VolumeP, False),
    ("isocast_volume_release", [VolumeP], None, False),
    ("isocast_volume_load_raw", [POINTER(VolumeP), POINTER(RawDesc)], _ST, True),
    ("isocast_volume_load_nrrd", [POINTER(VolumeP), c_char_p], _ST, True),
    ("isocast_volume_load", [POINTER(VolumeP), c_char_p, POINTER(LoadDesc)], _ST, True),
    ("isocast_volume_generate", [POINTER(VolumeP), POINTER(GeneratorDesc)], _ST, True),
    ("isocast_volume_get_info", [VolumeP, POINTER(VolumeInfo)], _ST, True),
    ("isocast_volume_get_value", [VolumeP, c_uint32, c_uint32, c_uint32, POINTER(c_double)],
     _ST, True),
    # index
    ("isocast_index_build", [POINTER(IndexP), VolumeP, POINTER(IndexDesc)], _ST, True),
    ("isocast_index_retain", [IndexP], IndexP, False),
    ("isocast_index_release", [IndexP], None, False),
    ("isocast_index_get_info", [IndexP, POINTER(IndexInfo)], _ST, True),
    ("isocast_index_intersect", [IndexP, POINTER(QueryDesc), POINTER(Ray), POINTER(RayHit), c_size_t],
     _ST, True),
    # renderer
    ("isocast_renderer_create", [POINTER(RendererP), IndexP], _ST, True),
    ("isocast_renderer_retain", [RendererP], RendererP, False),
    ("isocast_renderer_release", [RendererP], None, False),
    ("isocast_renderer_set_int", [RendererP, _ENUM, c_int32], _ST, True),
    ("isocast_renderer_set_float", [RendererP, _ENUM, c_float], _ST, True),
    ("isocast_renderer_set_double", [RendererP, _ENUM, c_double], _ST, True),
    ("isocast_renderer_set_vec3", [RendererP, _ENUM, Vec3f], _ST, True),
    ("isocast_renderer_get_int", [RendererP, _ENUM, POINTER(c_int32)], _ST, True),
    ("isocast_renderer_get_float", [RendererP, _ENUM, POINTER(c_float)], _ST, True),
    ("isocast_renderer_get_double", [RendererP, _ENUM, POINTER(c_double)], _ST, True),
    ("isocast_renderer_get_vec3", [RendererP, _ENUM, POINTER(Vec3f)], _ST, True),
    ("isocast_renderer_set_vec3d", [RendererP, _ENUM, POINTER(c_double)], _ST, True),
    ("isocast_renderer_get_vec3d", [RendererP, _ENUM, POINTER(c_double)], _ST, True),
    ("isocast_renderer_set_orbit", [RendererP, c_float, c_float, c_float], _ST, True),
    ("isocast_param_info", [_ENUM, POINTER(c_int), POINTER(c_double), POINTER(c_double)], _ST, True),
    # scene
    ("isocast_renderer_set_lights", [RendererP, POINTER(Light), c_uint32, c_size_t], _ST, True),
    ("isocast_renderer_set_isosurfaces", [RendererP, POINTER(IsoSurface), c_uint32, c_size_t],
     _ST, True),
    ("isocast_renderer_set_clip_planes", [RendererP, POINTER(c_float), c_uint32], _ST, True),
    ("isocast_renderer_get_plan", [RendererP, POINTER(FramePlan)], _ST, True),
    # frames
    ("isocast_renderer_render", [RendererP, FRAME_FN, c_void_p, POINTER(c_uint64)], _ST, True),
    ("isocast_renderer_wait", [RendererP, c_uint64, c_int32], _ST, True),
    ("isocast_renderer_cancel", [RendererP, c_uint64], _ST, True),
    ("isocast_renderer_render_sync", [RendererP, FRAME_FN, c_void_p], _ST, True),
    # output
    ("isocast_channel_pixel_size", [_ENUM], c_size_t, False),
    ("isocast_renderer_read_channel", [RendererP, _ENUM, c_void_p, c_size_t], _ST, True),
    ("isocast_renderer_write_png", [RendererP, c_char_p], _ST, True),
    ("isocast_renderer_write_depth_png", [RendererP, c_char_p], _ST, True),
    ("isocast_renderer_get_stats", [RendererP, POINTER(FrameStats)], _ST, True),
    ("isocast_renderer_get_thread_stats", [RendererP, c_uint32, POINTER(ThreadStats)],
     _ST, True),
]

for _name, _argtypes, _restype, _checked in PROTOTYPES:
    try:
        _f = getattr(lib, _name)
    except AttributeError:
        raise ImportError("%s lacks %s: is the library older than these bindings?"
                          % (LIBRARY_PATH, _name)) from None
    _f.argtypes, _f.restype = _argtypes, _restype
    if _checked:
        _f.errcheck = _check
del _name, _argtypes, _restype, _checked, _f

if lib.isocast_version_number() // 10000 != ABI_MAJOR:
    raise ImportError("%s is libisocast %s; these bindings need major version %d"
                      % (LIBRARY_PATH, _decode(lib.isocast_version_string()), ABI_MAJOR))
