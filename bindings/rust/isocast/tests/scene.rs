//! The scene API: lights, isosurfaces, clip planes, the frame plan, the effect
//! parameters and the Position / SurfaceId / HitMask channels.
mod common;
use common::scene;
use isocast::*;
use std::mem::size_of;

const DEFAULT_STAGES: [Stage; 3] = [Stage::Trace, Stage::Normals, Stage::Shade];

fn assert_default_plan(r: &Renderer) {
    let p = r.plan().unwrap();
    assert_eq!(p.stage_list(), DEFAULT_STAGES);
    assert_eq!((p.num_isosurfaces, p.num_lights, p.num_shadow_lights), (1, 1, 0));
    assert_eq!((p.ao_samples, p.num_clip_planes, p.max_layers, p.secondary_rays_per_hit), (0, 0, 1, 0));
}

fn invalid(result: Result<()>, text: &str) {
    let e = result.unwrap_err();
    assert_eq!(e.kind(), ErrorKind::InvalidArgument, "{e}");
    assert!(e.message.contains(text), "{e}: wanted {text:?}");
}

#[test]
fn light_and_isosurface_builders() {
    assert_eq!(Light::default(), Light::headlight());
    let d = Light::directional([0.0, 0.0, -2.0]).color([0.5; 3]).shadows(true);
    assert_eq!((d.kind, d.vector, d.color, d.cast_shadows), (LightType::Directional, [0.0, 0.0, -2.0], [0.5; 3], true));
    let p = Light::point([1.0, 2.0, 3.0]);
    assert_eq!((p.kind, p.color, p.cast_shadows), (LightType::Point, [1.0; 3], false));
    let s = IsoSurface::new(0.5);
    assert_eq!((s.color, s.opacity), (IsoSurface::DEFAULT_COLOR, 1.0));
    let s = s.color([0.0, 1.0, 0.0]).opacity(0.25);
    assert_eq!((s.value, s.color, s.opacity), (0.5, [0.0, 1.0, 0.0], 0.25));
    assert_eq!(size_of::<sys::isocast_light>(), 32);
    assert_eq!(size_of::<sys::isocast_isosurface>(), 24);
}

#[test]
fn set_lights_and_plan() {
    let (_v, _i, mut r) = scene(24, 48, 40);
    assert_default_plan(&r);
    r.set_lights(&[
        Light::headlight().color([0.4; 3]),
        Light::directional([-1.0, -1.0, -1.0]).shadows(true),
        Light::point([12.0, 12.0, 40.0]),
    ])
    .unwrap();
    let p = r.plan().unwrap();
    assert_eq!((p.num_lights, p.num_shadow_lights, p.secondary_rays_per_hit), (3, 1, 1));
    assert_eq!(p.stage_list(), [Stage::Trace, Stage::Normals, Stage::Shade, Stage::Lights, Stage::Shadows]);
    assert_eq!(p.stages, p.stage_list().iter().fold(0, |m, s| m | s.bit()));
    assert!(p.has(Stage::Shadows) && !p.has(Stage::Ao));
    r.set_lights(&[Light::headlight(); 8]).unwrap(); // the maximum
    assert_eq!(r.plan().unwrap().num_lights, 8);
    r.set_lights(&[]).unwrap(); // back to the headlight
    assert_default_plan(&r);
}

#[test]
fn set_isosurfaces_and_plan() {
    let (_v, _i, mut r) = scene(24, 48, 40);
    r.set_isosurfaces(&[IsoSurface::new(0.3), IsoSurface::new(0.6)]).unwrap();
    let p = r.plan().unwrap();
    assert_eq!((p.num_isosurfaces, p.max_layers), (2, 1));
    assert!(p.has(Stage::MultiIso) && !p.has(Stage::Layers));
    assert_eq!(r.get_double(Param::Isovalue).unwrap(), 0.3, "the first one's value");
    r.set_isosurfaces(&[IsoSurface::new(0.3).opacity(0.5), IsoSurface::new(0.6)]).unwrap();
    let p = r.plan().unwrap();
    assert!(p.has(Stage::Layers));
    assert_eq!(p.max_layers, 4, "MaxLayers' default");
    r.set_int(Param::MaxLayers, 2).unwrap();
    assert_eq!(r.plan().unwrap().max_layers, 2);
    r.set_int(Param::MaxLayers, 1).unwrap(); // one layer: no blending
    assert!(!r.plan().unwrap().has(Stage::Layers));
    let eight: Vec<IsoSurface> = (1..=8).map(|i| IsoSurface::new(0.1 * i as f64)).collect();
    r.set_isosurfaces(&eight).unwrap();
    assert_eq!(r.plan().unwrap().num_isosurfaces, 8);
    r.set_isosurfaces(&[]).unwrap();
    r.set_int(Param::MaxLayers, 4).unwrap();
    assert_default_plan(&r);
}

#[test]
fn set_clip_planes_and_plan() {
    let (_v, _i, mut r) = scene(24, 48, 40);
    r.set_clip_planes(&[[1.0, 0.0, 0.0, -5.0], [0.0, 0.0, -1.0, 20.0]]).unwrap();
    let p = r.plan().unwrap();
    assert_eq!(p.num_clip_planes, 2);
    assert!(p.has(Stage::Clip) && p.has(Stage::Cap));
    r.set_int(Param::ClipCap, 0).unwrap();
    let p = r.plan().unwrap();
    assert!(p.has(Stage::Clip) && !p.has(Stage::Cap));
    r.set_int(Param::ClipCap, 1).unwrap();
    let six: Vec<[f32; 4]> = (0..6).map(|i| [1.0, 0.0, 0.0, -(i as f32)]).collect();
    r.set_clip_planes(&six).unwrap(); // the maximum
    assert_eq!(r.plan().unwrap().num_clip_planes, 6);
    r.set_clip_planes(&[]).unwrap();
    assert_default_plan(&r);
    r.set_vec3(Param::ClipBoxMin, [2.0; 3]).unwrap();
    r.set_vec3(Param::ClipBoxMax, [20.0, 20.0, 12.0]).unwrap();
    r.set_int(Param::ClipBox, 1).unwrap(); // the box counts as Clip
    let p = r.plan().unwrap();
    assert!(p.has(Stage::Clip) && p.has(Stage::Cap) && p.num_clip_planes == 0);
    assert_eq!(r.get_vec3(Param::ClipBoxMax).unwrap(), [20.0, 20.0, 12.0]);
}

#[test]
fn effect_parameters_in_the_plan() {
    let (_v, _i, mut r) = scene(24, 48, 40);
    r.set_float(Param::Specular, 0.5).unwrap();
    r.set_float(Param::Shininess, 64.0).unwrap();
    assert_eq!(r.get_float(Param::Shininess).unwrap(), 64.0);
    assert!(r.plan().unwrap().has(Stage::Specular));
    r.set_int(Param::AoSamples, 8).unwrap();
    r.set_float(Param::AoRadius, 3.5).unwrap();
    r.set_int(Param::AoSeed, 7).unwrap();
    let p = r.plan().unwrap();
    assert!(p.has(Stage::Ao));
    assert_eq!((p.ao_samples, p.secondary_rays_per_hit), (8, 8));
    r.set_float(Param::FogStart, 10.0).unwrap();
    r.set_float(Param::FogEnd, 60.0).unwrap();
    r.set_vec3(Param::FogColor, [0.5; 3]).unwrap();
    assert!(r.plan().unwrap().has(Stage::Fog));
    r.set_vec3(Param::BackgroundBottom, [0.1, 0.1, 0.3]).unwrap();
    r.set_int(Param::BackgroundGradient, 1).unwrap();
    assert_eq!(
        r.plan().unwrap().stage_list(),
        [Stage::Trace, Stage::Normals, Stage::Shade, Stage::Specular, Stage::Ao, Stage::Fog, Stage::Gradient]
    );
    r.render_simple().unwrap();
    assert!(r.read_color().unwrap().chunks(4).all(|px| px[3] == 255), "an opaque gradient");
    for (p, bad) in [(Param::AoSamples, 257), (Param::MaxLayers, 0), (Param::MaxLayers, 17)] {
        assert_eq!(r.set_int(p, bad).unwrap_err().kind(), ErrorKind::InvalidArgument, "{p:?} = {bad}");
    }
    assert_eq!(r.set_float(Param::AoRadius, 0.0).unwrap_err().kind(), ErrorKind::InvalidArgument);
    // Each new parameter goes through the getter and setter of its type.
    for p in [Param::Specular, Param::Shininess, Param::AoRadius, Param::FogStart, Param::FogEnd] {
        r.set_float(p, r.get_float(p).unwrap()).unwrap();
    }
    for p in
        [Param::AoSamples, Param::AoSeed, Param::MaxLayers, Param::ClipBox, Param::ClipCap, Param::BackgroundGradient]
    {
        r.set_int(p, r.get_int(p).unwrap()).unwrap();
    }
    for p in [Param::ClipBoxMin, Param::ClipBoxMax, Param::FogColor, Param::BackgroundBottom] {
        r.set_vec3(p, r.get_vec3(p).unwrap()).unwrap();
    }
}

#[test]
fn scene_errors_leave_the_scene_unchanged() {
    let (_v, _i, mut r) = scene(24, 48, 40);
    r.set_lights(&[Light::directional([0.0, 0.0, -1.0]).shadows(true)]).unwrap();
    r.set_isosurfaces(&[IsoSurface::new(0.3).opacity(0.5), IsoSurface::new(0.6)]).unwrap();
    r.set_clip_planes(&[[1.0, 0.0, 0.0, -5.0]]).unwrap();
    let before = r.plan().unwrap();
    invalid(r.set_lights(&[Light::headlight(); 9]), "at most 8");
    invalid(r.set_lights(&[Light::directional([0.0; 3])]), "bad vector");
    invalid(r.set_lights(&[Light::point([0.0, 0.0, f32::INFINITY])]), "bad vector");
    invalid(r.set_lights(&[Light::headlight().color([-1.0, 0.0, 0.0])]), "colour");
    let nine: Vec<IsoSurface> = (0..9).map(|i| IsoSurface::new(0.1 * i as f64)).collect();
    invalid(r.set_isosurfaces(&nine), "at most 8");
    invalid(r.set_isosurfaces(&[IsoSurface::new(0.5).opacity(0.0)]), "opacity");
    invalid(r.set_isosurfaces(&[IsoSurface::new(0.5).opacity(1.5)]), "opacity");
    invalid(r.set_isosurfaces(&[IsoSurface::new(0.5).opacity(f32::NAN)]), "opacity");
    invalid(r.set_isosurfaces(&[IsoSurface::new(0.5), IsoSurface::new(0.6).color([2.0, 0.0, 0.0])]), "colour");
    invalid(r.set_isosurfaces(&[IsoSurface::new(f64::NAN)]), "finite");
    let seven: Vec<[f32; 4]> = (0..7).map(|i| [1.0, 0.0, 0.0, -(i as f32)]).collect();
    invalid(r.set_clip_planes(&seven), "at most 6");
    invalid(r.set_clip_planes(&[[0.0, 0.0, 0.0, 1.0]]), "no normal");
    invalid(r.set_clip_planes(&[[1.0, 0.0, 0.0, f32::NAN]]), "not finite");
    // A light type LightType cannot spell: through the raw call.
    for bad_type in [0, 99] {
        let light = sys::isocast_light {
            type_: bad_type,
            color: sys::isocast_vec3f { x: 1.0, y: 1.0, z: 1.0 },
            ..Default::default()
        };
        let st = unsafe { sys::isocast_renderer_set_lights(r.as_ptr(), &light, 1, size_of::<sys::isocast_light>()) };
        assert_eq!(st, sys::ISOCAST_ERR_INVALID_ARGUMENT);
        assert!(last_error_message().contains("unknown type"), "{}", last_error_message());
    }
    // A short element size is refused.
    let light = sys::isocast_light { type_: sys::ISOCAST_LIGHT_HEADLIGHT, ..Default::default() };
    let st = unsafe { sys::isocast_renderer_set_lights(r.as_ptr(), &light, 1, 4) };
    assert_eq!(st, sys::ISOCAST_ERR_INVALID_ARGUMENT);
    assert_eq!(r.plan().unwrap(), before);
}

/// Two translucent isosurfaces, cut open by a plane that keeps x <= 14, a
/// headlight and a shadowing directional light, and ambient occlusion.
fn shaded_scene(r: &mut Renderer) {
    r.set_isosurfaces(&[
        IsoSurface::new(0.3).color([0.2, 0.4, 0.9]).opacity(0.5),
        IsoSurface::new(0.6).color([0.9, 0.5, 0.2]).opacity(0.7),
    ])
    .unwrap();
    r.set_clip_planes(&[[-1.0, 0.0, 0.0, 14.0]]).unwrap();
    r.set_lights(&[
        Light::headlight().color([0.5; 3]),
        Light::directional([-1.0, -0.5, -1.0]).color([0.8; 3]).shadows(true),
    ])
    .unwrap();
    r.set_int(Param::AoSamples, 4).unwrap();
    r.set_float(Param::AoRadius, 4.0).unwrap();
}

const SCENE_STAGES: [Stage; 10] = [
    Stage::Trace,
    Stage::MultiIso,
    Stage::Layers,
    Stage::Clip,
    Stage::Cap,
    Stage::Normals,
    Stage::Shade,
    Stage::Lights,
    Stage::Shadows,
    Stage::Ao,
];

#[test]
fn scene_render_standard_equals_hybrid() {
    let (_v, _i, mut r) = scene(24, 48, 40);
    shaded_scene(&mut r);
    let p = r.plan().unwrap();
    assert_eq!(p.stage_list(), SCENE_STAGES);
    assert_eq!((p.num_isosurfaces, p.num_lights, p.num_shadow_lights), (2, 2, 1));
    assert_eq!((p.ao_samples, p.num_clip_planes, p.max_layers), (4, 1, 4));
    assert_eq!(p.secondary_rays_per_hit, 4 + 1);
    r.set_channels(Channel::ALL).unwrap();
    let mut frames = Vec::new();
    for mode in [RenderMode::Standard, RenderMode::Hybrid] {
        r.set_mode(mode).unwrap();
        assert_eq!(r.plan().unwrap().stage_list(), SCENE_STAGES, "the mode is no stage");
        r.render_simple().unwrap();
        assert_eq!(r.stats().unwrap().render_mode, Some(mode));
        let depth: Vec<u32> = r.read_depth().unwrap().iter().map(|d| d.to_bits()).collect();
        frames.push((r.read_color().unwrap(), depth, r.read_surface_id().unwrap()));
    }
    assert!(frames[0] == frames[1], "standard and hybrid differ (COLOR, DEPTH or SURFACE_ID)");
    assert!(r.stats().unwrap().blocks_projected > 0, "hybrid Phase I ran");

    let (color, _, sid) = &frames[0];
    let depth = r.read_depth().unwrap();
    let mask = r.read_hit_mask().unwrap();
    let pos = r.read_position().unwrap();
    let n = 48 * 40;
    assert_eq!((depth.len(), mask.len(), pos.len(), sid.len()), (n, n, n, n));
    let eye = r.get_vec3(Param::CameraEye).unwrap();
    let (mut hits, mut seen) = (0, [false; 2]);
    for p in 0..n {
        if depth[p].is_finite() {
            hits += 1;
            assert_eq!(mask[p], 1);
            assert!(sid[p] == 0 || sid[p] == 1, "pixel {p}: surface {}", sid[p]);
            seen[sid[p] as usize] = true;
            assert!(pos[p][0] <= 14.0 + 1e-3, "pixel {p}: x = {} beyond the clip plane", pos[p][0]);
            let dist = (0..3).map(|a| (pos[p][a] - eye[a]).powi(2)).sum::<f32>().sqrt();
            assert!((dist - depth[p]).abs() <= 1e-3 + 1e-4 * depth[p], "pixel {p}: |pos - eye| {dist} vs {}", depth[p]);
            assert_ne!(color[4 * p + 3], 0);
        } else {
            assert_eq!((mask[p], sid[p], pos[p], color[4 * p + 3]), (0, -1, [0.0; 3], 0), "pixel {p}");
        }
    }
    assert!(hits > 0 && hits < n, "{hits} hits of {n}");
    assert_eq!(seen, [true, true], "both surfaces show");

    // The shadows and AO do something: the same scene without them differs.
    r.set_lights(&[Light::headlight().color([0.5; 3]), Light::directional([-1.0, -0.5, -1.0]).color([0.8; 3])])
        .unwrap();
    r.set_int(Param::AoSamples, 0).unwrap();
    let p = r.plan().unwrap();
    assert!(!p.has(Stage::Shadows) && !p.has(Stage::Ao));
    r.render_simple().unwrap();
    assert!(&r.read_color().unwrap() != color);
    assert_eq!(r.read_depth().unwrap(), depth);
}

#[test]
fn depth_only_frame() {
    let (_v, _i, mut r) = scene(24, 48, 40);
    shaded_scene(&mut r);
    r.set_channels(&[Channel::Color, Channel::Depth]).unwrap();
    r.render_simple().unwrap();
    let shaded: Vec<u32> = r.read_depth().unwrap().iter().map(|d| d.to_bits()).collect();
    assert!(shaded.iter().any(|&d| f32::from_bits(d).is_finite()));
    r.set_channels(&[Channel::Depth]).unwrap();
    let p = r.plan().unwrap();
    assert!(!p.has(Stage::Normals) && !p.has(Stage::Shade));
    assert_eq!(p.stage_list(), [Stage::Trace, Stage::MultiIso, Stage::Clip, Stage::Cap], "no colour-only work");
    assert_eq!(p.secondary_rays_per_hit, 0);
    for mode in [RenderMode::Standard, RenderMode::Hybrid] {
        r.set_mode(mode).unwrap();
        r.render_simple().unwrap();
        let depth: Vec<u32> = r.read_depth().unwrap().iter().map(|d| d.to_bits()).collect();
        assert!(depth == shaded, "{mode:?}: the depth-only frame's depth differs");
    }
    assert_eq!(r.read_color().unwrap_err().kind(), ErrorKind::InvalidOperation);
}

#[test]
fn new_channels_of_the_default_scene() {
    let (_v, _i, mut r) = scene(24, 48, 40);
    r.set_channels(&[Channel::Depth, Channel::Position, Channel::SurfaceId, Channel::HitMask]).unwrap();
    r.render_simple().unwrap();
    let depth = r.read_depth().unwrap();
    let (pos, sid, mask) = (r.read_position().unwrap(), r.read_surface_id().unwrap(), r.read_hit_mask().unwrap());
    for p in 0..depth.len() {
        let hit = depth[p].is_finite();
        assert_eq!(sid[p], if hit { 0 } else { -1 });
        assert_eq!(mask[p], hit as u8);
        if hit {
            assert!(pos[p].iter().all(|&c| (-1e-3..=23.0 + 1e-3).contains(&c)), "inside the volume: {:?}", pos[p]);
        }
    }
    assert_eq!(r.read_normal().unwrap_err().kind(), ErrorKind::InvalidOperation);
}
