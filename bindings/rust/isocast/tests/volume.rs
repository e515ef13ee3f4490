//! Volumes and indices: every constructor, info, value, the borrowed-data
//! release path, drop order, error paths, and the library-level functions.
mod common;
use common::TempFile;
use isocast::*;
use std::sync::Arc;

fn samples(n: usize) -> Vec<f32> {
    (0..n).map(|i| i as f32 * 0.5 - 3.0).collect()
}

#[test]
fn version_and_status_names() {
    let n = version_number();
    assert_eq!(n / 10000, sys::ISOCAST_VERSION_MAJOR);
    assert!(n / 100 % 100 >= sys::ISOCAST_VERSION_MINOR);
    let s = version_string();
    assert_eq!(s, format!("{}.{}.{}", n / 10000, n / 100 % 100, n % 100));
    assert_eq!(status_name(0), "ISOCAST_OK");
    assert_eq!(status_name(-6), "ISOCAST_ERR_CANCELLED");
    assert_eq!(status_name(-99), "ISOCAST_ERR_INTERNAL");
    assert!(!status_name(-12345).is_empty(), "an unknown code still has a name");
}

#[test]
fn sizes() {
    let want =
        [(ScalarType::U8, 1), (ScalarType::U16, 2), (ScalarType::I16, 2), (ScalarType::F32, 4), (ScalarType::F64, 8)];
    for (t, n) in want {
        assert_eq!(t.size(), n, "{t:?}");
        assert_eq!(ScalarType::from_raw(t.raw()), Some(t));
    }
    assert_eq!(ScalarType::from_raw(0), None);
    let want = [
        (Channel::Color, 4),
        (Channel::Depth, 4),
        (Channel::Normal, 12),
        (Channel::Cell, 4),
        (Channel::Position, 12),
        (Channel::SurfaceId, 4),
        (Channel::HitMask, 1),
        (Channel::Position64, 24),
    ];
    assert_eq!(want.len(), Channel::ALL.len());
    for (c, n) in want {
        assert_eq!(c.pixel_size(), n, "{c:?}");
        assert_eq!(c.bit(), 1 << c.raw());
    }
    let bits: Vec<u32> = Stage::ALL.iter().map(|s| s.bit()).collect();
    assert_eq!(bits, (0..13).map(|b| 1u32 << b).collect::<Vec<_>>(), "one bit per stage, in order");
}

#[test]
fn error_carries_code_name_and_message() {
    // 8 samples for a 3x3x3 grid: data_size too small.
    let e = Volume::from_slice(&[0f32; 8], [3, 3, 3]).unwrap_err();
    assert_eq!(e.code, sys::ISOCAST_ERR_INVALID_ARGUMENT);
    assert_eq!(e.kind(), ErrorKind::InvalidArgument);
    assert_eq!(e.name, "ISOCAST_ERR_INVALID_ARGUMENT");
    assert!(!e.message.is_empty());
    assert_eq!(e.to_string(), format!("ISOCAST_ERR_INVALID_ARGUMENT: {}", e.message));
    assert!(!e.is_cancelled());
    assert_eq!(last_error_message(), e.message, "the thread's message is the one in the error");
    let boxed: Box<dyn std::error::Error> = Box::new(e.clone());
    assert_eq!(boxed.to_string(), e.to_string());
    // Zero dims.
    assert_eq!(Volume::from_slice(&[0u8; 1], [0, 1, 1]).unwrap_err().kind(), ErrorKind::InvalidArgument);
}

#[test]
fn from_slice_copies_every_type() {
    let grid = Grid::new([3, 2, 2]).spacing([0.5, 1.0, 2.0]).origin([1.0, -2.0, 3.0]);
    fn check<T: Scalar + Into<f64>>(data: &[T], grid: Grid) {
        let v = Volume::from_slice(data, grid).unwrap();
        let info = v.info();
        assert_eq!(info.dims, grid.dims);
        assert_eq!(info.scalar_type, Some(T::TYPE));
        assert_eq!(info.spacing, grid.spacing);
        assert_eq!(info.origin, grid.origin);
        assert!(!info.borrowed);
        assert_eq!(info.suggested_isovalue, None);
        assert_eq!(info.nonfinite_count, 0);
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for z in 0..2 {
            for y in 0..2 {
                for x in 0..3 {
                    let want: f64 = data[(x + 3 * (y + 2 * z)) as usize].into();
                    assert_eq!(v.value(x, y, z).unwrap(), want, "({x},{y},{z})");
                    lo = lo.min(want);
                    hi = hi.max(want);
                }
            }
        }
        assert_eq!((info.value_min, info.value_max), (lo, hi));
    }
    check(&(0..12u8).map(|i| i * 20).collect::<Vec<_>>(), grid);
    check(&(0..12u16).map(|i| i * 5000 + 1).collect::<Vec<_>>(), grid);
    check(&(0..12i16).map(|i| i * 2500 - 16000).collect::<Vec<_>>(), grid);
    check(&samples(12), grid);
    check(&(0..12).map(|i| i as f64 * 1e-3 + 1e6).collect::<Vec<_>>(), grid);
    // The copy is independent of the caller's buffer.
    let mut data = samples(8);
    let v = Volume::from_slice(&data, [2, 2, 2]).unwrap();
    data[0] = 1000.0;
    assert_eq!(v.value(0, 0, 0).unwrap(), -3.0);
}

#[test]
fn value_out_of_range() {
    let v = Volume::from_slice(&samples(8), [2, 2, 2]).unwrap();
    for (x, y, z) in [(2, 0, 0), (0, 2, 0), (0, 0, 2), (u32::MAX, 0, 0)] {
        assert_eq!(v.value(x, y, z).unwrap_err().kind(), ErrorKind::InvalidArgument);
    }
}

#[test]
fn nonfinite_samples() {
    let mut data = samples(8);
    data[3] = f32::NAN;
    data[5] = f32::INFINITY;
    let v = Volume::from_slice(&data, [2, 2, 2]).unwrap();
    assert_eq!(v.info().nonfinite_count, 2);
    assert!(v.value(1, 1, 0).unwrap().is_nan());
}

#[test]
fn from_vec_and_boxed_are_borrowed() {
    let v = Volume::from_vec(samples(27), [3, 3, 3]).unwrap();
    assert!(v.info().borrowed);
    assert_eq!(v.value(2, 2, 2).unwrap(), 26.0 * 0.5 - 3.0);
    let b = Volume::from_boxed(samples(27).into_boxed_slice(), [3, 3, 3]).unwrap();
    assert!(b.info().borrowed);
    assert_eq!(b.value(1, 0, 0).unwrap(), -2.5);
    let u = Volume::from_vec(vec![7u16; 8], Grid::new([2, 2, 2]).spacing([2.0; 3])).unwrap();
    assert_eq!(u.info().scalar_type, Some(ScalarType::U16));
    assert_eq!(u.info().spacing, [2.0; 3]);
}

#[test]
fn borrowed_data_is_released_after_the_last_reference() {
    let data: Arc<[f32]> = samples(64).into();
    let v = Volume::from_arc(data.clone(), [4, 4, 4]).unwrap();
    assert_eq!(Arc::strong_count(&data), 2, "the volume holds the samples");
    let v2 = v.clone();
    let index = Index::build(&v, 4, 1).unwrap();
    let r = Renderer::new(&index).unwrap();
    drop(v);
    drop(index);
    assert_eq!(Arc::strong_count(&data), 2, "a clone and the renderer keep it alive");
    drop(v2);
    assert_eq!(Arc::strong_count(&data), 2, "renderer -> index -> volume");
    drop(r);
    assert_eq!(Arc::strong_count(&data), 1, "release_fn ran exactly once");
}

#[test]
fn borrowed_data_is_returned_on_failure() {
    let data: Arc<[f32]> = samples(8).into();
    let e = Volume::from_arc(data.clone(), [3, 3, 3]).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::InvalidArgument);
    assert_eq!(Arc::strong_count(&data), 1, "a failed create does not keep the data");
    assert!(Volume::from_vec(vec![0u8; 3], [2, 2, 2]).is_err());
}

#[test]
fn borrowed_data_released_on_another_thread() {
    let data: Arc<[f32]> = samples(64).into();
    let v = Volume::from_arc(data.clone(), [4, 4, 4]).unwrap();
    std::thread::spawn(move || drop(v)).join().unwrap();
    assert_eq!(Arc::strong_count(&data), 1);
}

#[test]
fn generators() {
    for &g in Generator::ALL {
        let v = Volume::generate(g, [17, 18, 19], 42).unwrap();
        let info = v.info();
        assert_eq!(info.dims, [17, 18, 19], "{g:?}");
        let want = match g {
            Generator::Turbulence => ScalarType::U8,
            Generator::HeadPhantom => ScalarType::U16,
            _ => ScalarType::F32,
        };
        assert_eq!(info.scalar_type, Some(want), "{g:?}");
        assert!(info.suggested_isovalue.is_some(), "{g:?}");
        assert!(info.value_min <= info.value_max);
    }
    let ml = Volume::generate(Generator::MarschnerLobb, [16, 16, 16], 0).unwrap();
    assert_eq!(ml.info().suggested_isovalue, Some(0.5));
    // Deterministic for a given desc, and the seed matters for Turbulence.
    let a = Volume::generate(Generator::Turbulence, [16, 16, 16], 1).unwrap();
    let b = Volume::generate(Generator::Turbulence, [16, 16, 16], 1).unwrap();
    let c = Volume::generate(Generator::Turbulence, [16, 16, 16], 2).unwrap();
    let all = |v: &Volume| {
        (0..16).flat_map(|z| (0..16).map(move |x| (x, z))).map(|(x, z)| v.value(x, 7, z).unwrap()).collect::<Vec<_>>()
    };
    assert_eq!(all(&a), all(&b));
    assert_ne!(all(&a), all(&c));
}

#[test]
fn generate_with_options() {
    let mut d = GeneratorDesc::new(Generator::Sphere, [0, 0, 0]);
    d.scalar_type = Some(ScalarType::U16);
    d.num_threads = 2;
    let v = Volume::generate_with(&d).unwrap();
    let info = v.info();
    assert_eq!(info.dims, [64, 64, 64], "0 => 64");
    assert_eq!(info.scalar_type, Some(ScalarType::U16));
    assert!(info.sample_bytes >= 64 * 64 * 64 * 2);
}

#[test]
fn load_raw() {
    // 3x2x2 u16 big-endian after a 5-byte header.
    let values: Vec<u16> = (0..12).map(|i| i * 1000 + 7).collect();
    let mut bytes = b"HEADR".to_vec();
    for v in &values {
        bytes.extend_from_slice(&v.to_be_bytes());
    }
    let f = TempFile::new("vol.raw");
    std::fs::write(&f.0, &bytes).unwrap();
    let mut d = RawDesc::new([3, 2, 2], ScalarType::U16);
    d.endian = Endian::Big;
    d.header_offset = 5;
    d.spacing = [1.0, 2.0, 3.0];
    d.origin = [0.5, 0.5, 0.5];
    let v = Volume::load_raw(&f.0, &d).unwrap();
    let info = v.info();
    assert_eq!(
        (info.dims, info.scalar_type, info.spacing, info.origin),
        ([3, 2, 2], Some(ScalarType::U16), [1.0, 2.0, 3.0], [0.5; 3])
    );
    assert_eq!(v.value(2, 1, 1).unwrap(), 11007.0);
    assert_eq!(v.value(1, 0, 0).unwrap(), 1007.0);

    // Errors: too short (FORMAT), missing (IO), NUL in the path (INVALID_ARGUMENT).
    d.dims = [3, 2, 3];
    assert_eq!(Volume::load_raw(&f.0, &d).unwrap_err().kind(), ErrorKind::Format);
    let missing = common::temp_path("missing.raw");
    let e = Volume::load_raw(&missing, &d).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Io);
    assert!(!e.message.is_empty());
    assert_eq!(Volume::load_raw("a\0b", &d).unwrap_err().kind(), ErrorKind::InvalidArgument);
}

#[test]
fn load_nrrd() {
    let values: Vec<f32> = samples(9 * 5 * 6);
    let mut bytes = b"NRRD0004\n# written by the Rust tests\ntype: float\ndimension: 3\nsizes: 9 5 6\n\
encoding: raw\nendian: little\nspacings: 0.5 1 2\n\n"
        .to_vec();
    for v in &values {
        bytes.extend_from_slice(&v.to_le_bytes());
    }
    let f = TempFile::new("vol.nrrd");
    std::fs::write(&f.0, &bytes).unwrap();
    let v = Volume::load_nrrd(&f.0).unwrap();
    let info = v.info();
    assert_eq!((info.dims, info.scalar_type, info.spacing), ([9, 5, 6], Some(ScalarType::F32), [0.5, 1.0, 2.0]));
    assert_eq!(v.value(8, 4, 5).unwrap(), values[9 * 5 * 6 - 1] as f64);
    assert_eq!(v.value(3, 1, 0).unwrap(), values[3 + 9] as f64);

    let bad = TempFile::new("bad.nrrd");
    std::fs::write(&bad.0, b"NRRD0004\ntype: banana\ndimension: 3\nsizes: 1 1 1\nencoding: raw\n\n\0").unwrap();
    assert_eq!(Volume::load_nrrd(&bad.0).unwrap_err().kind(), ErrorKind::Format);
    std::fs::write(&bad.0, b"NRRD0004\ntype: float\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n\n\0\0").unwrap();
    assert_eq!(Volume::load_nrrd(&bad.0).unwrap_err().kind(), ErrorKind::Format, "truncated data");
    assert_eq!(Volume::load_nrrd(common::temp_path("missing.nrrd")).unwrap_err().kind(), ErrorKind::Io);
    assert_eq!(Volume::load_nrrd("x\0.nrrd").unwrap_err().kind(), ErrorKind::InvalidArgument);
}

#[test]
fn index_build_and_info() {
    let v = Volume::generate(Generator::Sphere, [33, 33, 33], 0).unwrap();
    for (bs, want) in [(0, 4), (4, 4), (8, 8)] {
        let i = Index::build(&v, bs, 2).unwrap();
        let info = i.info();
        assert_eq!(info.block_size, want);
        let per_axis = 32u32.div_ceil(want);
        assert_eq!(info.blocks, [per_axis; 3]);
        assert_eq!(info.num_blocks, (per_axis as u64).pow(3));
        assert!(info.num_bono_nodes > 0 && info.bono_depth > 0);
        assert!(info.index_bytes > 0);
        assert_eq!(info.sample_bytes, v.info().sample_bytes);
        assert!(info.build_ms >= 0.0);
    }
    assert!(Index::new(&v).is_ok());
    let e = Index::build(&v, 5, 0).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::InvalidArgument, "{e}");
    let clone = Index::new(&v).unwrap().clone();
    assert_eq!(clone.info().block_size, 4);
}

#[test]
fn send_sync() {
    fn send_sync<T: Send + Sync>() {}
    fn send<T: Send>() {}
    send_sync::<Volume>();
    send_sync::<Index>();
    send::<Renderer>();
    send_sync::<Error>();
    // Immutable handles shared by reference across threads.
    let v = Volume::generate(Generator::Torus, [24, 24, 24], 0).unwrap();
    let infos: Vec<IndexInfo> = std::thread::scope(|s| {
        let hs: Vec<_> = (0..4).map(|_| s.spawn(|| Index::build(&v, 4, 1).unwrap().info())).collect();
        hs.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert!(infos.windows(2).all(|w| w[0].num_blocks == w[1].num_blocks));
}

#[test]
fn raw_handles_round_trip() {
    let v = Volume::generate(Generator::Sphere, [8, 8, 8], 0).unwrap();
    let raw = unsafe { sys::isocast_volume_retain(v.as_ptr()) };
    let w = unsafe { Volume::from_raw(std::ptr::NonNull::new(raw).unwrap()) };
    assert_eq!(w.info().dims, [8, 8, 8]);
    let i = Index::new(&w).unwrap();
    let raw = unsafe { sys::isocast_index_retain(i.as_ptr()) };
    let j = unsafe { Index::from_raw(std::ptr::NonNull::new(raw).unwrap()) };
    let r = Renderer::new(&j).unwrap();
    let raw = unsafe { sys::isocast_renderer_retain(r.as_ptr()) };
    let r2 = unsafe { Renderer::from_raw(std::ptr::NonNull::new(raw).unwrap()) };
    drop((v, w, i, j, r));
    assert_eq!(r2.get_int(Param::ImageWidth).unwrap(), 512);
    assert!(format!("{r2:?}").starts_with("Renderer"));
}

#[test]
fn debug_output() {
    let v = Volume::generate(Generator::Sphere, [8, 8, 8], 0).unwrap();
    assert!(format!("{v:?}").contains("[8, 8, 8]"));
    let i = Index::new(&v).unwrap();
    assert!(format!("{i:?}").contains("block_size: 4"));
}

/// Every enumerator of the raw crate has a variant in the safe enums (so a
/// constant added to isocast-sys without one fails here).
#[test]
fn safe_enums_cover_the_raw_constants() {
    let src = include_str!("../../isocast-sys/src/lib.rs");
    let mut checked = 0;
    for line in src.lines() {
        let Some(rest) = line.trim().strip_prefix("pub const ") else { continue };
        let Some((name, rest)) = rest.split_once(':') else { continue };
        let Some((ty, value)) = rest.split_once('=') else { continue };
        let (ty, value) = (ty.trim(), value.trim().trim_end_matches(';'));
        // A literal, or a shift `a << b` (the stage flags).
        let v = match value.split_once("<<") {
            Some((a, b)) => match (a.trim().parse::<i32>(), b.trim().parse::<u32>()) {
                (Ok(a), Ok(b)) => a << b,
                _ => continue,
            },
            None => match value.parse::<i32>() {
                Ok(v) => v,
                Err(_) => continue,
            },
        };
        if name.starts_with("ISOCAST_VERSION_") {
            continue;
        }
        let known = match ty {
            "isocast_scalar_type" => ScalarType::from_raw(v).is_some(),
            "isocast_endian" => Endian::from_raw(v).is_some(),
            "isocast_generator" => Generator::from_raw(v).is_some(),
            "isocast_param" => Param::from_raw(v).is_some(),
            "isocast_param_type" => ParamType::from_raw(v).is_some(),
            "isocast_render_mode" => RenderMode::from_raw(v).is_some(),
            "isocast_schedule" => Schedule::from_raw(v).is_some(),
            "isocast_curve" => Curve::from_raw(v).is_some(),
            "isocast_projection" => Projection::from_raw(v).is_some(),
            "isocast_normal_method" => NormalMethod::from_raw(v).is_some(),
            "isocast_accuracy" => Accuracy::from_raw(v).is_some(),
            "isocast_intersect_method" => IntersectMethod::from_raw(v).is_some(),
            "isocast_precision" => Precision::from_raw(v).is_some(),
            "isocast_channel" => Channel::from_raw(v).is_some(),
            "isocast_light_type" => LightType::from_raw(v).is_some(),
            "isocast_stage" => Stage::from_raw(v).is_some(),
            "isocast_file_format" => v == sys::ISOCAST_FORMAT_AUTO || FileFormat::from_raw(v).is_some(),
            "isocast_load_flag" => v == sys::ISOCAST_LOAD_CONFINE_DATA_FILES, // LoadOptions::confine_data_files
            "isocast_volume_flag" => [
                VolumeFlags::ORIENTATION_DROPPED,
                VolumeFlags::AXES_FLIPPED,
                VolumeFlags::VALUES_SCALED,
                VolumeFlags::TYPE_CONVERTED,
            ]
            .contains(&VolumeFlags(v as u32)),
            "isocast_frame_event" => true, // handled inside the callback trampoline
            "isocast_query_flag" => v == sys::ISOCAST_QUERY_ANY_HIT || v == sys::ISOCAST_QUERY_NO_NORMALS, // QueryOptions
            "isocast_status" => {
                v == 0 || (Error { code: v, name: String::new(), message: String::new() }).kind() != ErrorKind::Other
            }
            other => panic!("{name}: the safe crate has no enum for {other}"),
        };
        assert!(known, "{name} = {v} ({ty}) has no variant in the safe crate");
        checked += 1;
    }
    assert!(checked > 90, "only {checked} constants parsed");
}
