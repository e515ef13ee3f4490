"""The scene API: lights, isosurfaces, clip planes, the frame plan, the
effect parameters and the POSITION / SURFACE_ID / HIT_MASK channels."""
import pytest

import isocast
from isocast import (Channel, IsocastError, IsoSurface, Light, LightType, Param, RenderMode,
                     Stage, Status)
from conftest import H, W

DEFAULT_STAGES = ["TRACE", "NORMALS", "SHADE"]


def _err(excinfo, code, text=None):
    e = excinfo.value
    assert e.code == code, e
    assert e.status == isocast.status_name(code) and e.message
    if text is not None:
        assert text in e.message, e.message
    return e


def _default_plan(r):
    p = r.plan()
    assert p["stages"] == DEFAULT_STAGES
    assert (p["num_isosurfaces"], p["num_lights"], p["num_shadow_lights"]) == (1, 1, 0)
    assert (p["ao_samples"], p["num_clip_planes"], p["max_layers"]) == (0, 0, 1)
    assert p["secondary_rays_per_hit"] == 0
    return p


# ---- value types -------------------------------------------------------------------------
def test_light_and_isosurface_helpers():
    h = Light.headlight()
    assert h == Light() and h.type is LightType.HEADLIGHT and h.color == (1.0, 1.0, 1.0)
    d = Light.directional([0, 0, -2], color=(0.5, 0.5, 0.5), cast_shadows=1)
    assert d.type is LightType.DIRECTIONAL and d.vector == (0.0, 0.0, -2.0)
    assert d.cast_shadows is True
    p = Light.point((1, 2, 3))
    assert p.type is LightType.POINT and p.vector == (1.0, 2.0, 3.0) and not p.cast_shadows
    assert Light(type=99).type == 99                  # unknown: kept for the library to judge
    with pytest.raises(ValueError):
        Light.directional((1, 0))
    with pytest.raises(TypeError):
        Light(type=1.5)
    s = IsoSurface(0.5)
    assert s.color == isocast.DEFAULT_SURFACE_COLOR and s.opacity == 1.0
    assert IsoSurface(1, [0, 1, 0], 0.25) == IsoSurface(1.0, (0.0, 1.0, 0.0), 0.25)
    with pytest.raises(ValueError):
        IsoSurface(0.5, (1, 1))
    with pytest.raises(AttributeError):
        s.value = 2                                   # frozen
    assert isocast.stage_names(Stage.TRACE | Stage.AO | (1 << 20)) == ["TRACE", "AO", "BIT20"]
    assert isocast.stage_names(0) == []


# ---- staging and the plan ------------------------------------------------------------------
def test_set_lights_and_plan(renderer):
    r = renderer
    _default_plan(r)
    r.set_lights([Light.headlight((0.4, 0.4, 0.4)),
                  Light.directional((-1, -1, -1), cast_shadows=True),
                  {"type": LightType.POINT, "vector": (12, 12, 40)}])     # a mapping works too
    p = r.plan()
    assert p["num_lights"] == 3 and p["num_shadow_lights"] == 1
    assert p["stages"] == ["TRACE", "NORMALS", "SHADE", "LIGHTS", "SHADOWS"]
    assert p["stage_mask"] == (Stage.TRACE | Stage.NORMALS | Stage.SHADE | Stage.LIGHTS
                               | Stage.SHADOWS)
    assert p["secondary_rays_per_hit"] == 1
    r.set_lights([Light.headlight()] * 8)                                  # the maximum
    assert r.plan()["num_lights"] == 8
    r.set_lights([])                                                       # back to the headlight
    _default_plan(r)


def test_set_isosurfaces_and_plan(renderer):
    r = renderer
    r.set_isosurfaces([IsoSurface(0.3), IsoSurface(0.6)])
    p = r.plan()
    assert p["num_isosurfaces"] == 2 and p["max_layers"] == 1
    assert "MULTI_ISO" in p["stages"] and "LAYERS" not in p["stages"]
    assert r.get(Param.ISOVALUE) == 0.3                                    # the first one's value
    r.set_isosurfaces([IsoSurface(0.3, opacity=0.5), IsoSurface(0.6)])
    p = r.plan()
    assert "LAYERS" in p["stages"] and p["max_layers"] == 4               # MAX_LAYERS' default
    r.set(Param.MAX_LAYERS, 2)
    assert r.plan()["max_layers"] == 2
    r.set(Param.MAX_LAYERS, 1)                                             # one layer: no blending
    assert "LAYERS" not in r.plan()["stages"]
    r.set_isosurfaces([IsoSurface(0.1 * i) for i in range(1, 9)])
    assert r.plan()["num_isosurfaces"] == 8
    r.set_isosurfaces([IsoSurface(0.5)])
    assert r.plan()["stages"] == DEFAULT_STAGES and r.plan()["num_isosurfaces"] == 1
    r.set_isosurfaces([])
    r.set(Param.MAX_LAYERS, 4)
    _default_plan(r)


def test_set_clip_planes_and_plan(renderer):
    r = renderer
    r.set_clip_planes([(1, 0, 0, -5), [0, 0, -1, 20]])
    p = r.plan()
    assert p["num_clip_planes"] == 2 and {"CLIP", "CAP"} <= set(p["stages"])
    r.set(Param.CLIP_CAP, 0)
    assert "CLIP" in r.plan()["stages"] and "CAP" not in r.plan()["stages"]
    r.set(Param.CLIP_CAP, 1)
    r.set_clip_planes([(1, 0, 0, -float(i)) for i in range(6)])            # the maximum
    assert r.plan()["num_clip_planes"] == 6
    r.set_clip_planes([])
    _default_plan(r)
    r.set(Param.CLIP_BOX_MIN, (2, 2, 2))
    r.set(Param.CLIP_BOX_MAX, (20, 20, 12))
    r.set(Param.CLIP_BOX, 1)                                               # the box counts as CLIP
    p = r.plan()
    assert {"CLIP", "CAP"} <= set(p["stages"]) and p["num_clip_planes"] == 0
    assert r.get(Param.CLIP_BOX_MAX) == (20.0, 20.0, 12.0)


def test_effect_parameters_in_the_plan(renderer):
    r = renderer
    r.set(Param.SPECULAR, 0.5)
    r.set(Param.SHININESS, 64)
    assert r.get(Param.SHININESS) == 64.0 and "SPECULAR" in r.plan()["stages"]
    r.set(Param.AO_SAMPLES, 8)
    r.set(Param.AO_RADIUS, 3.5)
    r.set(Param.AO_SEED, 7)
    p = r.plan()
    assert "AO" in p["stages"] and p["ao_samples"] == 8 and p["secondary_rays_per_hit"] == 8
    r.set(Param.FOG_START, 10)
    r.set(Param.FOG_END, 60)
    r.set(Param.FOG_COLOR, (0.5, 0.5, 0.5))
    assert "FOG" in r.plan()["stages"]
    r.set(Param.BACKGROUND_BOTTOM, (0.1, 0.1, 0.3))
    r.set(Param.BACKGROUND_GRADIENT, 1)
    assert r.plan()["stages"] == ["TRACE", "NORMALS", "SHADE", "SPECULAR", "AO", "FOG",
                                  "GRADIENT"]
    r.render()
    color = r.read_bytes(Channel.COLOR)
    assert all(a == 255 for a in color[3::4])                              # an opaque gradient
    for p_, bad in ((Param.AO_SAMPLES, 257), (Param.MAX_LAYERS, 0), (Param.MAX_LAYERS, 17)):
        with pytest.raises(IsocastError) as e:
            r.set(p_, bad)
        _err(e, Status.INVALID_ARGUMENT)
    with pytest.raises(IsocastError) as e:
        r.set(Param.AO_RADIUS, 0)
    _err(e, Status.INVALID_ARGUMENT)


# ---- errors ------------------------------------------------------------------------------
def test_scene_errors_leave_the_scene_unchanged(renderer):
    r = renderer
    r.set_lights([Light.directional((0, 0, -1), cast_shadows=True)])
    r.set_isosurfaces([IsoSurface(0.3, opacity=0.5), IsoSurface(0.6)])
    r.set_clip_planes([(1, 0, 0, -5)])
    before = r.plan()
    cases = [
        (lambda: r.set_lights([Light.headlight()] * 9), "at most 8"),
        (lambda: r.set_lights([Light(type=99)]), "unknown type"),
        (lambda: r.set_lights([Light(type=0)]), "unknown type"),
        (lambda: r.set_lights([Light.directional((0, 0, 0))]), "bad vector"),
        (lambda: r.set_lights([Light.point((0, 0, float("inf")))]), "bad vector"),
        (lambda: r.set_lights([Light.headlight((-1, 0, 0))]), "colour"),
        (lambda: r.set_isosurfaces([IsoSurface(0.1 * i) for i in range(9)]), "at most 8"),
        (lambda: r.set_isosurfaces([IsoSurface(0.5, opacity=0)]), "opacity"),
        (lambda: r.set_isosurfaces([IsoSurface(0.5, opacity=1.5)]), "opacity"),
        (lambda: r.set_isosurfaces([IsoSurface(0.5, opacity=float("nan"))]), "opacity"),
        (lambda: r.set_isosurfaces([IsoSurface(0.5), IsoSurface(0.6, (2, 0, 0))]), "colour"),
        (lambda: r.set_isosurfaces([IsoSurface(float("nan"))]), "finite"),
        (lambda: r.set_clip_planes([(1, 0, 0, -float(i)) for i in range(7)]), "at most 6"),
        (lambda: r.set_clip_planes([(0, 0, 0, 1)]), "no normal"),
        (lambda: r.set_clip_planes([(1, 0, 0, float("nan"))]), "not finite"),
    ]
    for call, text in cases:
        with pytest.raises(IsocastError) as e:
            call()
        _err(e, Status.INVALID_ARGUMENT, text)
        assert r.plan() == before
    with pytest.raises(ValueError):
        r.set_clip_planes([(1, 0, 0)])                # 4 values per plane
    with pytest.raises(TypeError):
        r.set_lights([(1, (0, 0, 1), (1, 1, 1), 0)])  # a Light, a mapping or _ffi.Light
    with pytest.raises(TypeError):
        r.set_isosurfaces([0.5])
    assert r.plan() == before
    r.close()
    with pytest.raises(ValueError):
        r.plan()


# ---- frames ------------------------------------------------------------------------------
def _shaded_scene(r):
    """Two translucent isosurfaces, cut open by a plane, a headlight and a
    shadowing directional light, and ambient occlusion."""
    r.set_orbit(60, 30, 1)
    r.set_isosurfaces([IsoSurface(0.3, (0.2, 0.4, 0.9), 0.5),
                       IsoSurface(0.6, (0.9, 0.5, 0.2), 0.7)])
    r.set_clip_planes([(-1, 0, 0, 14)])                                    # keeps x <= 14
    r.set_lights([Light.headlight((0.5, 0.5, 0.5)),
                  Light.directional((-1, -0.5, -1), (0.8, 0.8, 0.8), cast_shadows=True)])
    r.set(Param.AO_SAMPLES, 4)
    r.set(Param.AO_RADIUS, 4.0)


SCENE_STAGES = ["TRACE", "MULTI_ISO", "LAYERS", "CLIP", "CAP", "NORMALS", "SHADE", "LIGHTS",
                "SHADOWS", "AO"]
IMAGE_CHANNELS = (Channel.COLOR, Channel.DEPTH, Channel.SURFACE_ID)


def test_scene_render_standard_equals_hybrid(renderer):
    np = pytest.importorskip("numpy")
    r = renderer
    _shaded_scene(r)
    p = r.plan()
    assert p["stages"] == SCENE_STAGES
    assert (p["num_isosurfaces"], p["num_lights"], p["num_shadow_lights"]) == (2, 2, 1)
    assert (p["ao_samples"], p["num_clip_planes"], p["max_layers"]) == (4, 1, 4)
    assert p["secondary_rays_per_hit"] == 4 + 1
    r.set(Param.CHANNELS, isocast.channel_mask(*Channel))
    images = {}
    for mode in RenderMode:
        r.set(Param.RENDER_MODE, mode)
        assert r.plan()["stages"] == SCENE_STAGES                          # the mode is no stage
        r.render()
        assert r.stats()["render_mode"] == mode
        images[mode] = {c: r.read(c) for c in Channel}
    std, hyb = images[RenderMode.STANDARD], images[RenderMode.HYBRID]
    for c in IMAGE_CHANNELS:
        assert std[c].tobytes() == hyb[c].tobytes(), c
    assert r.stats()["blocks_projected"] > 0                               # hybrid Phase I ran

    depth, sid, mask, pos = (std[Channel.DEPTH], std[Channel.SURFACE_ID], std[Channel.HIT_MASK],
                             std[Channel.POSITION])
    assert sid.dtype == np.int32 and sid.shape == (H, W)
    assert mask.dtype == np.uint8 and mask.shape == (H, W)
    assert pos.dtype == np.float32 and pos.shape == (H, W, 3)
    hit = np.isfinite(depth)
    assert hit.any() and (~hit).any()
    assert (mask == hit).all() and set(np.unique(mask)) <= {0, 1}
    assert set(np.unique(sid[hit])) == {0, 1} and (sid[~hit] == -1).all()  # both surfaces show
    assert (pos[~hit] == 0).all()
    assert (pos[hit][:, 0] <= 14 + 1e-3).all()                              # the clip plane holds
    eye = np.array(r.get(Param.CAMERA_EYE))
    assert np.allclose(np.linalg.norm(pos[hit] - eye, axis=1), depth[hit], rtol=1e-4, atol=1e-3)
    color = std[Channel.COLOR]
    assert (color[..., 3][~hit] == 0).all() and (color[..., 3][hit] > 0).all()

    # the shadows and AO do something: the same scene without them differs
    r.set_lights([Light.headlight((0.5, 0.5, 0.5)),
                  Light.directional((-1, -0.5, -1), (0.8, 0.8, 0.8))])
    r.set(Param.AO_SAMPLES, 0)
    assert "SHADOWS" not in r.plan()["stages"] and "AO" not in r.plan()["stages"]
    r.render()
    assert r.read(Channel.COLOR).tobytes() != color.tobytes()
    assert r.read(Channel.DEPTH).tobytes() == depth.tobytes()


def test_depth_only_frame(renderer):
    np = pytest.importorskip("numpy")
    r = renderer
    _shaded_scene(r)
    r.set(Param.CHANNELS, isocast.channel_mask(Channel.COLOR, Channel.DEPTH))
    r.render()
    shaded = r.read(Channel.DEPTH)
    assert np.isfinite(shaded).any()
    r.set(Param.CHANNELS, isocast.channel_mask(Channel.DEPTH))
    p = r.plan()
    assert "NORMALS" not in p["stages"] and "SHADE" not in p["stages"]
    assert not {"LAYERS", "LIGHTS", "SHADOWS", "AO"} & set(p["stages"])    # colour-only work
    assert p["stages"] == ["TRACE", "MULTI_ISO", "CLIP", "CAP"]
    assert p["secondary_rays_per_hit"] == 0
    for mode in RenderMode:
        r.set(Param.RENDER_MODE, mode)
        r.render()
        assert r.read(Channel.DEPTH).tobytes() == shaded.tobytes(), mode
    with pytest.raises(IsocastError) as e:
        r.read(Channel.COLOR)
    _err(e, Status.INVALID_OPERATION, "CHANNELS")


def test_new_channels_of_the_default_scene(renderer):
    np = pytest.importorskip("numpy")
    r = renderer
    r.set(Param.CHANNELS, isocast.channel_mask(Channel.DEPTH, Channel.POSITION,
                                               Channel.SURFACE_ID, Channel.HIT_MASK))
    r.render()
    depth = r.read(Channel.DEPTH)
    hit = np.isfinite(depth)
    sid = r.read(Channel.SURFACE_ID)
    assert (sid[hit] == 0).all() and (sid[~hit] == -1).all()
    assert (r.read(Channel.HIT_MASK) == hit).all()
    pos = r.read(Channel.POSITION)
    assert (pos[hit] >= -1e-3).all() and (pos[hit] <= 23 + 1e-3).all()    # inside the volume
    for c in (Channel.POSITION, Channel.SURFACE_ID, Channel.HIT_MASK):
        assert r.read_bytes(c) == r.read(c).tobytes()
        assert len(r.read_bytes(c)) == W * H * isocast.channel_pixel_size(c)
    with pytest.raises(IsocastError) as e:
        r.read(Channel.NORMAL)
    _err(e, Status.INVALID_OPERATION)
