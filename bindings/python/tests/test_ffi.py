"""The ctypes layer against the header: prototypes, struct layout, enums,
loading and the status -> exception mapping."""
import ctypes
import re
import sys
from ctypes import byref

import pytest

import isocast
from isocast import _ffi
from conftest import header_text, run_python

LP64 = ctypes.sizeof(ctypes.c_void_p) == 8 and ctypes.sizeof(ctypes.c_long) == 8

# sizeof and offsetof on LP64 (the values tests/test_abi_layout.c pins).
LAYOUT = {
    "isocast_vec3f": (12, {"x": 0, "y": 4, "z": 8}),
    "isocast_volume_desc": (112, {"size": 0, "dims": 8, "type": 20, "spacing": 24, "origin": 36,
                                  "data": 48, "data_size": 56, "release_fn": 64,
                                  "release_user_data": 72, "reserved": 80}),
    "isocast_raw_desc": (104, {"size": 0, "path": 8, "dims": 16, "type": 28, "endian": 32,
                               "header_offset": 40, "spacing": 48, "origin": 60,
                               "reserved": 72}),
    "isocast_generator_desc": (104, {"size": 0, "generator": 8, "dims": 12, "type": 24,
                                     "seed": 32, "params": 40, "num_threads": 72,
                                     "reserved32": 76, "reserved": 80}),
    "isocast_volume_info": (96, {"size": 0, "dims": 8, "type": 20, "spacing": 24, "origin": 36,
                                 "value_min": 48, "value_max": 56, "suggested_isovalue": 64,
                                 "sample_bytes": 72, "borrowed": 80, "nonfinite_count": 84,
                                 "flags": 88, "format": 92}),
    "isocast_load_desc": (48, {"size": 0, "format": 8, "flags": 12, "reserved": 16}),
    "isocast_index_desc": (48, {"size": 0, "block_size": 8, "num_threads": 12, "reserved": 16}),
    "isocast_index_info": (72, {"size": 0, "block_size": 8, "blocks": 12, "num_blocks": 24,
                                "num_bono_nodes": 32, "bono_depth": 40, "reserved32": 44,
                                "index_bytes": 48, "sample_bytes": 56, "build_ms": 64}),
    "isocast_light": (32, {"type": 0, "vector": 4, "color": 16, "cast_shadows": 28}),
    "isocast_isosurface": (24, {"value": 0, "color": 8, "opacity": 20}),
    "isocast_frame_plan": (40, {"size": 0, "stages": 8, "num_isosurfaces": 12, "num_lights": 16,
                                "num_shadow_lights": 20, "ao_samples": 24,
                                "num_clip_planes": 28, "max_layers": 32,
                                "secondary_rays_per_hit": 36}),
    "isocast_frame_stats": (192, {"size": 0, "frame_id": 8, "width": 16, "height": 20,
                                  "num_threads": 24, "render_mode": 28, "rays_cast": 32,
                                  "traversal_steps": 40, "cells_tested": 48, "hits": 56,
                                  "misses": 64, "bono_nodes_visited": 72,
                                  "blocks_projected": 80, "lists_empty": 88,
                                  "lists_partial": 96, "lists_full": 104,
                                  "miss_after_partial": 112, "miss_after_full": 120,
                                  "resumed": 128, "time_phase1_ms": 136,
                                  "time_schedule_ms": 144, "time_phase2_ms": 152,
                                  "time_total_ms": 160, "evaluations": 168, "hybrid_k": 176, "reserved32": 180, "nodes_listed": 184}),
    "isocast_query_desc": (64, {"size": 0, "isovalue": 8, "accuracy": 16, "precision": 20,
                                "normal_method": 24, "flags": 28, "reserved": 32}),
    "isocast_ray": (64, {"org": 0, "dir": 24, "tnear": 48, "tfar": 56}),
    "isocast_ray_hit": (40, {"t": 0, "error": 8, "cell": 16, "normal": 24, "reserved32": 36}),
    "isocast_thread_stats": (72, {"size": 0, "rays_cast": 8, "traversal_steps": 16,
                                  "cells_tested": 24, "hits": 32, "blocks_projected": 40,
                                  "tasks": 48, "time_phase1_ms": 56, "time_phase2_ms": 64}),
    "isocast_frame_info": (72, {"size": 0, "frame_id": 8, "event": 16, "status": 20,
                                "progress": 24, "tiles_done": 28, "tiles_total": 32,
                                "width": 36, "height": 40, "rgba8": 48, "depth": 56,
                                "stats": 64}),
}

# Each C enum and its Python mirror: (IntEnum, prefix stripped from the C names).
ENUMS = {
    "isocast_status": (isocast.Status, ("ISOCAST_ERR_", "ISOCAST_")),
    "isocast_scalar_type": (isocast.ScalarType, ("ISOCAST_SCALAR_",)),
    "isocast_endian": (isocast.Endian, ("ISOCAST_ENDIAN_",)),
    "isocast_file_format": (isocast.FileFormat, ("ISOCAST_FORMAT_",)),
    "isocast_load_flag": (isocast.LoadFlag, ("ISOCAST_LOAD_",)),
    "isocast_volume_flag": (isocast.VolumeFlag, ("ISOCAST_VOLUME_",)),
    "isocast_generator": (isocast.Generator, ("ISOCAST_GEN_",)),
    "isocast_param": (isocast.Param, ("ISOCAST_PARAM_",)),
    "isocast_param_type": (isocast.ParamType, ("ISOCAST_PARAM_TYPE_",)),
    "isocast_query_flag": (isocast.QueryFlag, ("ISOCAST_QUERY_",)),
    "isocast_render_mode": (isocast.RenderMode, ("ISOCAST_MODE_",)),
    "isocast_schedule": (isocast.Schedule, ("ISOCAST_SCHEDULE_",)),
    "isocast_curve": (isocast.Curve, ("ISOCAST_CURVE_",)),
    "isocast_projection": (isocast.Projection, ("ISOCAST_PROJECTION_",)),
    "isocast_normal_method": (isocast.NormalMethod, ("ISOCAST_NORMAL_",)),
    "isocast_accuracy": (isocast.Accuracy, ("ISOCAST_ACCURACY_",)),
    "isocast_intersect_method": (isocast.IntersectMethod, ("ISOCAST_INTERSECT_",)),
    "isocast_precision": (isocast.Precision, ("ISOCAST_PRECISION_",)),
    "isocast_light_type": (isocast.LightType, ("ISOCAST_LIGHT_",)),
    "isocast_stage": (isocast.Stage, ("ISOCAST_STAGE_",)),
    "isocast_frame_event": (isocast.FrameEvent, ("ISOCAST_FRAME_",)),
    "isocast_channel": (isocast.Channel, ("ISOCAST_CHANNEL_",)),
}


def _strip_comments(text):
    return re.sub(r"/\*.*?\*/", " ", text, flags=re.S)


def header_functions():
    """{name: (return type, [parameter declarations])} of every ISOCAST_API function."""
    text = _strip_comments(header_text())
    out = {}
    for m in re.finditer(r"ISOCAST_API\s+([^;(]*?)\b(isocast_\w+)\s*\(([^)]*)\)\s*;", text):
        ret, name, params = " ".join(m.group(1).split()), m.group(2), m.group(3)
        params = [p.strip() for p in params.split(",") if p.strip() and p.strip() != "void"]
        out[name] = (ret, params)
    return out


def header_structs():
    """{name: [(field, array length or None, C type)]} of every public struct."""
    text = _strip_comments(header_text())
    out = {}
    for m in re.finditer(r"typedef struct (isocast_\w+) \{(.*?)\} \1;", text, re.S):
        fields = []
        for decl in m.group(2).split(";"):
            decl = " ".join(decl.split())
            if not decl:
                continue
            if "(" in decl:
                raise AssertionError("unexpected declaration " + decl)
            ctype, names = re.match(r"((?:const )?[\w]+(?: \*)?)\s*(.*)", decl).groups()
            for n in names.split(","):
                n = n.strip()
                star = n.startswith("*")
                n = n.lstrip("*")
                arr = re.match(r"(\w+)\[(\d+)\]", n)
                fields.append((arr.group(1) if arr else n, int(arr.group(2)) if arr else None,
                               ctype + (" *" if star else "")))
        out[m.group(1)] = fields
    return out


def _int_expr(text):
    """Value of an enumerator's integer constant expression (-1, 0x10, 1 << 3, ...)."""
    import ast
    import operator as op
    ops = {ast.LShift: op.lshift, ast.BitOr: op.or_, ast.Add: op.add, ast.Sub: op.sub,
           ast.USub: op.neg, ast.Invert: op.invert}

    def ev(node):
        if isinstance(node, ast.Constant) and isinstance(node.value, int):
            return node.value
        if isinstance(node, ast.BinOp) and type(node.op) in ops:
            return ops[type(node.op)](ev(node.left), ev(node.right))
        if isinstance(node, ast.UnaryOp) and type(node.op) in ops:
            return ops[type(node.op)](ev(node.operand))
        if isinstance(node, ast.Num):                     # Python 3.7
            return node.n
        raise ValueError("cannot evaluate %r" % text)
    return ev(ast.parse(re.sub(r"(?<=\d)[uUlL]+\b", "", text), mode="eval").body)


def header_enums():
    text = _strip_comments(header_text())
    out = {}
    for m in re.finditer(r"typedef enum (isocast_\w+) \{(.*?)\} \1;", text, re.S):
        members = {}
        for item in m.group(2).split(","):
            item = item.strip()
            if item:
                name, value = [s.strip() for s in item.split("=", 1)]
                members[name] = _int_expr(value)
        out[m.group(1)] = members
    return out


# ---- prototypes ------------------------------------------------------------------
def test_prototype_table_covers_every_api_function():
    declared = header_functions()
    table = {name: (argtypes, restype, checked) for name, argtypes, restype, checked
             in _ffi.PROTOTYPES}
    assert len(table) == len(_ffi.PROTOTYPES), "a function is declared twice"
    assert sorted(declared) == sorted(table)
    for name, (ret, params) in declared.items():
        argtypes, restype, checked = table[name]
        assert len(argtypes) == len(params), name
        assert checked == (ret == "isocast_status"), name
        if ret == "void":
            assert restype is None, name
        f = getattr(_ffi.lib, name)
        assert f.argtypes == argtypes and f.restype == restype, name
        assert (f.errcheck is _ffi._check) == checked, name


_SCALAR_CTYPES = {"size_t": ctypes.c_size_t, "uint32_t": ctypes.c_uint32,
                  "int32_t": ctypes.c_int32, "uint64_t": ctypes.c_uint64,
                  "float": ctypes.c_float, "double": ctypes.c_double}


def _expected_ctype(ctype):
    """The ctypes type a C parameter or field type maps to (None: any pointer)."""
    if ctype.endswith("*") or ctype.endswith("_fn"):
        return None
    if ctype in _SCALAR_CTYPES:
        return _SCALAR_CTYPES[ctype]
    if ctype == "isocast_vec3f":
        return _ffi.Vec3f
    assert ctype.startswith("isocast_"), ctype
    return ctypes.c_int                                  # every other isocast_* is an enum


def test_prototype_argument_types_match_the_header():
    for name, (ret, params) in header_functions().items():
        f = getattr(_ffi.lib, name)
        for decl, argtype in zip(params, f.argtypes):
            ctype = " ".join(re.sub(r"\b(const)\b", "", decl).split()[:-1])
            if decl.split()[-1].startswith("*"):
                ctype += " *"
            want = _expected_ctype(ctype.replace(" *", "*").replace("*", " *").strip())
            if want is None:
                assert (issubclass(argtype, (ctypes._Pointer, ctypes._CFuncPtr))
                        or argtype in (ctypes.c_void_p, ctypes.c_char_p)), (name, decl)
            else:
                assert argtype is want, (name, decl)


# ---- structs ---------------------------------------------------------------------
def test_every_struct_is_mirrored_field_for_field():
    structs = header_structs()
    assert sorted(structs) == sorted(_ffi.STRUCTS)
    for cname, fields in structs.items():
        mirror = _ffi.STRUCTS[cname]
        assert [f for f, _, _ in fields] == [f for f, _ in mirror._fields_], cname
        for (field, length, ctype), (_, pytype) in zip(fields, mirror._fields_):
            if length is not None:
                assert issubclass(pytype, ctypes.Array) and pytype._length_ == length, field
                pytype = pytype._type_
            want = _expected_ctype(ctype.replace("const ", ""))
            if want is None:
                assert (issubclass(pytype, (ctypes._Pointer, ctypes._CFuncPtr))
                        or pytype in (ctypes.c_void_p, ctypes.c_char_p)), (cname, field)
            else:
                assert pytype is want, (cname, field)


@pytest.mark.skipif(not LP64, reason="the pinned sizes are LP64's")
@pytest.mark.parametrize("cname", sorted(LAYOUT))
def test_struct_layout_lp64(cname):
    size, offsets = LAYOUT[cname]
    mirror = _ffi.STRUCTS[cname]
    assert ctypes.sizeof(mirror) == size
    assert {n: getattr(mirror, n).offset for n, _ in mirror._fields_} == offsets


def test_versioned_structs_set_their_size():
    for cname, mirror in _ffi.STRUCTS.items():
        if mirror._fields_[0][0] == "size" and issubclass(mirror, _ffi._Versioned):
            assert mirror().size == ctypes.sizeof(mirror), cname
    info = _ffi.FrameInfo(size=36)
    assert info.has_field("tiles_total") and not info.has_field("width")


# ---- enums -----------------------------------------------------------------------
def test_enums_mirror_the_header():
    enums = header_enums()
    assert sorted(enums) == sorted(ENUMS), "a C enum without a Python mirror (or vice versa)"
    for cname, members in enums.items():
        py, prefixes = ENUMS[cname]
        expected = {}
        for name, value in members.items():
            prefix = next(p for p in prefixes if name.startswith(p))
            expected[name[len(prefix):]] = value
        assert {m.name: int(m) for m in py} == expected, cname


def test_param_type_table_follows_the_header_comments():
    text = header_text()
    body = re.search(r"typedef enum isocast_param \{(.*?)\} isocast_param;", text, re.S).group(1)
    kinds = {}
    for name, words in re.findall(r"ISOCAST_PARAM_(\w+)\s*=\s*\d+,?\s*/\*\s*([\w ]+)", body):
        words = words.split()
        kinds[name] = "double" if words[:3] == ["float", "or", "double"] else words[0]
    types = {"int": isocast.ParamType.INT, "float": isocast.ParamType.FLOAT,
             "double": isocast.ParamType.FLOAT, "vec3": isocast.ParamType.VEC3}
    assert kinds == {p.name: k for p, k in ((p, kinds.get(p.name)) for p in isocast.Param)}
    assert {n: types[k] for n, k in kinds.items()} == {p.name: isocast.param_info(p)[0] for p in isocast.Param}


# ---- loading and versions ----------------------------------------------------------
def test_version():
    assert isocast.version() == _ffi.lib.isocast_version_string().decode()
    n = isocast.version_number()
    assert n // 10000 == _ffi.ABI_MAJOR
    assert isocast.version() == "%d.%d.%d" % (n // 10000, n // 100 % 100, n % 100)


def test_library_path_override_is_used():
    import os
    expected = _ffi.LIBRARY_PATH
    if os.path.exists(expected):
        expected = os.path.abspath(expected)
    r = run_python("from isocast import _ffi; print(_ffi.LIBRARY_PATH)")
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == expected


def test_bad_library_path_is_an_import_error():
    r = run_python("import os\n"
                   "os.environ['ISOCAST_LIBRARY'] = '/nonexistent/libisocast.so.0'\n"
                   "try:\n    import isocast\n"
                   "except ImportError as e:\n    print('ImportError', e)\n")
    assert r.returncode == 0, r.stderr
    assert "ImportError" in r.stdout and "/nonexistent/libisocast.so.0" in r.stdout


# ---- status names and the error mapping ---------------------------------------------
def test_status_names():
    for s in isocast.Status:
        expected = "ISOCAST_OK" if s == 0 else "ISOCAST_ERR_" + s.name
        assert isocast.status_name(s) == expected
    assert isocast.status_name(-1234) == "ISOCAST_ERR_UNKNOWN"


def test_errcheck_raises_with_name_message_and_code():
    with pytest.raises(isocast.IsocastError) as e:
        _ffi.lib.isocast_volume_get_info(None, byref(_ffi.VolumeInfo()))
    err = e.value
    assert err.status == "ISOCAST_ERR_INVALID_ARGUMENT"
    assert err.code == isocast.Status.INVALID_ARGUMENT
    assert err.message == "volume is NULL"
    assert "ISOCAST_ERR_INVALID_ARGUMENT" in str(err) and "volume is NULL" in str(err)
    # the message is the thread's last failure
    assert _ffi.lib.isocast_last_error_message().decode() == "volume is NULL"


NUMBERS = (ctypes.c_int, ctypes.c_int32, ctypes.c_uint32, ctypes.c_uint64, ctypes.c_float,
           ctypes.c_double, ctypes.c_size_t)


def test_every_checked_function_rejects_null_with_a_message():
    """Each status-returning function, called with NULL handles/outputs,
    raises IsocastError carrying a status name and a non-empty message."""
    lib = _ffi.lib
    for name, argtypes, restype, checked in _ffi.PROTOTYPES:
        if not checked:
            continue
        args = []
        for t in argtypes:
            if t in NUMBERS:
                args.append(1)
            elif t is _ffi.FRAME_FN:
                args.append(_ffi.NULL_FRAME_FN)
            elif t is _ffi.Vec3f:
                args.append(_ffi.Vec3f(0, 0, 0))
            else:
                args.append(None)                    # a NULL pointer
        with pytest.raises(isocast.IsocastError) as e:
            getattr(lib, name)(*args)
        assert e.value.status.startswith("ISOCAST_ERR_"), name
        assert e.value.code < 0 and e.value.message, name


def test_struct_size_mismatch_is_abi_mismatch():
    d = _ffi.GeneratorDesc(generator=isocast.Generator.SPHERE)
    d.size = 8
    out = _ffi.VolumeP()
    with pytest.raises(isocast.IsocastError) as e:
        _ffi.lib.isocast_volume_generate(byref(out), byref(d))
    assert e.value.code == isocast.Status.ABI_MISMATCH and e.value.message
    assert not out


def test_scalar_and_channel_sizes():
    assert [isocast.scalar_size(t) for t in isocast.ScalarType] == [1, 2, 2, 4, 8]
    assert isocast.scalar_size(0) == 0 and isocast.scalar_size(99) == 0
    assert [isocast.channel_pixel_size(c) for c in isocast.Channel] == [4, 4, 12, 4, 12, 4, 1, 24]
    assert isocast.channel_pixel_size(0) == 0
    assert isocast.channel_mask(isocast.Channel.COLOR, isocast.Channel.DEPTH) == 6
    with pytest.raises(OverflowError):
        isocast.scalar_size(2 ** 40)


def test_channel_layouts_match_the_pixel_sizes():
    np = pytest.importorskip("numpy")
    assert sorted(isocast._CHANNEL_LAYOUT) == sorted(isocast.Channel)
    for ch, (dtype, comps) in isocast._CHANNEL_LAYOUT.items():
        assert np.dtype(dtype).itemsize * comps == isocast.channel_pixel_size(ch), ch


def test_scene_arrays_directly(renderer):
    """The scene functions take arrays with their element size; a short
    element size is refused, a longer one (a newer caller's struct) read by stride."""
    lib, ptr = _ffi.lib, renderer._ptr()
    lights = (_ffi.Light * 2)()
    lights[0].type, lights[0].color = 1, _ffi.Vec3f(1, 1, 1)
    lights[1].type, lights[1].vector, lights[1].color = 2, _ffi.Vec3f(0, 0, -1), _ffi.Vec3f(1, 1, 1)
    lights[1].cast_shadows = 1
    assert lib.isocast_renderer_set_lights(ptr, lights, 2, ctypes.sizeof(_ffi.Light)) == 0
    with pytest.raises(isocast.IsocastError) as e:
        lib.isocast_renderer_set_lights(ptr, lights, 2, ctypes.sizeof(_ffi.Light) - 4)
    assert e.value.code == isocast.Status.INVALID_ARGUMENT and "element_size" in e.value.message

    class Wider(ctypes.Structure):                      # a struct that grew by a field
        _fields_ = [("s", _ffi.IsoSurface), ("extra", ctypes.c_double)]
    wide = (Wider * 2)()
    for i, v in enumerate((0.3, 0.6)):
        wide[i].s.value, wide[i].s.color, wide[i].s.opacity = v, _ffi.Vec3f(1, 0, 0), 1.0
        wide[i].extra = float("nan")
    assert lib.isocast_renderer_set_isosurfaces(
        ptr, ctypes.cast(wide, ctypes.POINTER(_ffi.IsoSurface)), 2, ctypes.sizeof(Wider)) == 0
    planes = (ctypes.c_float * 4)(0, 0, 1, -5)
    assert lib.isocast_renderer_set_clip_planes(ptr, planes, 1) == 0
    assert lib.isocast_renderer_set_clip_planes(ptr, None, 0) == 0
    plan = _ffi.FramePlan()
    assert lib.isocast_renderer_get_plan(ptr, byref(plan)) == 0
    assert (plan.num_lights, plan.num_shadow_lights, plan.num_isosurfaces) == (2, 1, 2)
    assert plan.num_clip_planes == 0 and plan.stages & isocast.Stage.MULTI_ISO
    short = _ffi.FramePlan()
    short.size = 12                                     # a first-version caller: size + stages
    assert lib.isocast_renderer_get_plan(ptr, byref(short)) == 0
    assert short.stages == plan.stages and short.num_isosurfaces == 0
    short.size = 8
    with pytest.raises(isocast.IsocastError) as e:
        lib.isocast_renderer_get_plan(ptr, byref(short))
    assert e.value.code == isocast.Status.ABI_MISMATCH


def test_ffi_render_sync_directly(renderer):
    """render_sync is the C blocking helper; the Pythonic layer polls instead."""
    lib = _ffi.lib
    ptr = renderer._ptr()
    assert lib.isocast_renderer_render_sync(ptr, _ffi.NULL_FRAME_FN, None) == 0
    seen = []
    fn = _ffi.FRAME_FN(lambda info, ud: seen.append((info.contents.event, ud)) or 0)
    assert lib.isocast_renderer_render_sync(ptr, fn, 7) == 0
    assert seen[-1] == (isocast.FrameEvent.DONE, 7)
    cancel = _ffi.FRAME_FN(lambda info, ud: 1)
    renderer.set(isocast.Param.NUM_THREADS, 1)
    with pytest.raises(isocast.IsocastError) as e:
        lib.isocast_renderer_render_sync(ptr, cancel, None)
    assert e.value.code == isocast.Status.CANCELLED


def test_retain_release_directly(volume):
    lib = _ffi.lib
    p = lib.isocast_volume_retain(volume._ptr())
    assert ctypes.addressof(p.contents) == ctypes.addressof(volume._ptr().contents)
    lib.isocast_volume_release(p)
    assert not lib.isocast_volume_retain(None)
    lib.isocast_volume_release(None)
    lib.isocast_index_release(None)
    lib.isocast_renderer_release(None)
    assert not lib.isocast_index_retain(None) and not lib.isocast_renderer_retain(None)
    assert volume.info().dims == (24, 24, 24)


if sys.platform == "win32":                   # pragma: no cover
    pytestmark = pytest.mark.skip("the tests assume a POSIX library")
