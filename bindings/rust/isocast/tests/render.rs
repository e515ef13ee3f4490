//! Renderers: parameters, frames, callbacks (progress, cancel, panic), every
//! output function, clones and threads, and standard vs hybrid.
mod common;
use common::{is_png, scene, TempFile};
use isocast::*;
use std::panic::{self, AssertUnwindSafe};
use std::sync::atomic::{AtomicUsize, Ordering};

#[test]
fn parameters_round_trip() {
    let (_v, _i, mut r) = scene(16, 64, 64);
    let fresh = Renderer::new(&_i).unwrap();
    assert_eq!(fresh.get_int(Param::ImageWidth).unwrap(), 512, "default width");
    assert_eq!(fresh.get_int(Param::ImageHeight).unwrap(), 512);
    assert!((fresh.get_float(Param::Ambient).unwrap() - 0.1).abs() < 1e-6);
    assert_eq!(fresh.get_double(Param::Isovalue).unwrap(), 0.5, "the volume's suggested isovalue");

    r.set_int(Param::ImageWidth, 320).unwrap();
    assert_eq!(r.get_int(Param::ImageWidth).unwrap(), 320);
    r.set_float(Param::Ambient, 0.25).unwrap();
    assert_eq!(r.get_float(Param::Ambient).unwrap(), 0.25);
    r.set_double(Param::Isovalue, 0.375).unwrap();
    assert_eq!(r.get_double(Param::Isovalue).unwrap(), 0.375);
    r.set_float(Param::Isovalue, 0.25).unwrap();
    assert_eq!(r.get_float(Param::Isovalue).unwrap(), 0.25, "isovalue is float or double");
    r.set_isovalue(0.5).unwrap();
    assert_eq!(r.get_double(Param::Isovalue).unwrap(), 0.5);
    r.set_vec3(Param::SurfaceColor, [0.25, 0.5, 0.75]).unwrap();
    assert_eq!(r.get_vec3(Param::SurfaceColor).unwrap(), [0.25, 0.5, 0.75]);
    r.set_mode(RenderMode::Hybrid).unwrap();
    assert_eq!(r.get_int(Param::RenderMode).unwrap(), RenderMode::Hybrid.raw());
    r.set_int(Param::Schedule, Schedule::Dynamic.raw()).unwrap();
    r.set_int(Param::TileCurve, Curve::Hilbert.raw()).unwrap();
    r.set_int(Param::NormalMethod, NormalMethod::Analytic.raw()).unwrap();
    r.set_int(Param::Accuracy, Accuracy::Exact.raw()).unwrap();
    r.set_int(Param::IntersectMethod, IntersectMethod::Marmitt.raw()).unwrap();
    r.set_int(Param::Precision, Precision::Double.raw()).unwrap();
    assert_eq!(r.get_int(Param::Precision).unwrap(), Precision::Double.raw());
    r.set_threads(3).unwrap();
    assert_eq!(r.get_int(Param::NumThreads).unwrap(), 3);
    r.set_size(40, 30).unwrap();
    assert_eq!((r.get_int(Param::ImageWidth).unwrap(), r.get_int(Param::ImageHeight).unwrap()), (40, 30));

    // set_orbit sets the camera.
    r.set_vec3(Param::CameraEye, [0.0; 3]).unwrap();
    r.set_float(Param::CameraFovy, 50.0).unwrap();
    r.set_orbit(60.0, 30.0, 1.0).unwrap();
    assert_ne!(r.get_vec3(Param::CameraEye).unwrap(), [0.0; 3]);
    assert_eq!(r.get_float(Param::CameraFovy).unwrap(), 30.0, "zoom 1: the 30 degree view");
    r.set_orbit(60.0, 30.0, 2.0).unwrap();
    let fovy = r.get_float(Param::CameraFovy).unwrap();
    assert!(fovy < 30.0, "zoom narrows the field of view: {fovy}");
    assert_eq!(r.get_int(Param::CameraProjection).unwrap(), Projection::Perspective.raw());
    assert_eq!(Param::from_raw(Param::Ambient.raw()), Some(Param::Ambient));
    assert_eq!(Param::from_raw(9999), None);
}

#[test]
fn parameter_errors() {
    let (_v, _i, mut r) = scene(16, 64, 64);
    // Wrong type: UNSUPPORTED.
    assert_eq!(r.set_float(Param::ImageWidth, 3.0).unwrap_err().kind(), ErrorKind::Unsupported);
    assert_eq!(r.get_vec3(Param::ImageWidth).unwrap_err().kind(), ErrorKind::Unsupported);
    assert_eq!(r.set_int(Param::SurfaceColor, 1).unwrap_err().kind(), ErrorKind::Unsupported);
    // Out of range: INVALID_ARGUMENT, and the staged value is unchanged.
    let e = r.set_int(Param::ImageWidth, 0).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::InvalidArgument);
    assert!(!e.message.is_empty());
    assert_eq!(r.get_int(Param::ImageWidth).unwrap(), 64);
    assert_eq!(r.set_int(Param::TileSize, 12).unwrap_err().kind(), ErrorKind::InvalidArgument);
    assert_eq!(r.set_float(Param::CameraFovy, 180.0).unwrap_err().kind(), ErrorKind::InvalidArgument);
    assert_eq!(r.set_orbit(0.0, 0.0, 0.0).unwrap_err().kind(), ErrorKind::InvalidArgument);
    assert_eq!(r.set_orbit(f32::NAN, 0.0, 1.0).unwrap_err().kind(), ErrorKind::InvalidArgument);
    // Checked in Rust before the call.
    assert_eq!(r.set_threads(u32::MAX).unwrap_err().kind(), ErrorKind::InvalidArgument);
    assert_eq!(r.set_size(1 << 31, 1).unwrap_err().kind(), ErrorKind::InvalidArgument);
}

#[test]
fn outputs_before_any_frame() {
    let (_v, _i, r) = scene(16, 32, 32);
    for e in [
        r.read_color().map(drop).unwrap_err(),
        r.read_depth().map(drop).unwrap_err(),
        r.stats().map(drop).unwrap_err(),
        r.thread_stats(0).map(drop).unwrap_err(),
        r.frame_size().map(drop).unwrap_err(),
        r.write_png(common::temp_path("never.png")).unwrap_err(),
        r.write_depth_png(common::temp_path("never.png")).unwrap_err(),
    ] {
        assert_eq!(e.kind(), ErrorKind::InvalidOperation, "{e}");
    }
}

#[test]
fn render_and_read_every_channel() {
    let (v, _i, mut r) = scene(24, 96, 64);
    r.render_simple().unwrap();
    let (w, h) = r.frame_size().unwrap();
    assert_eq!((w, h), (96, 64));
    let n = (w * h) as usize;
    let color = r.read_color().unwrap();
    assert_eq!(color.len(), n * 4);
    let depth = r.read_depth().unwrap();
    assert_eq!(depth.len(), n);
    let hits = depth.iter().filter(|d| d.is_finite()).count();
    assert!(hits > 0 && hits < n, "{hits} hits of {n}");
    for (p, d) in depth.iter().enumerate() {
        if d.is_finite() {
            assert!(*d > 0.0);
            assert_ne!(color[4 * p + 3], 0, "a hit pixel is opaque");
        } else {
            assert_eq!(*d, f32::INFINITY);
        }
    }
    // NORMAL and CELL are not rendered by default.
    assert_eq!(r.read_normal().unwrap_err().kind(), ErrorKind::InvalidOperation);
    assert_eq!(r.read_cell().unwrap_err().kind(), ErrorKind::InvalidOperation);

    r.set_channels(&[Channel::Color, Channel::Depth, Channel::Normal, Channel::Cell]).unwrap();
    assert_eq!(r.get_int(Param::Channels).unwrap(), 0b11110);
    // Staged parameters do not change the finished frame's size.
    r.set_size(50, 50).unwrap();
    assert_eq!(r.read_color().unwrap().len(), n * 4);
    r.set_size(96, 64).unwrap();
    r.render_simple().unwrap();
    assert_eq!(r.read_depth().unwrap(), depth, "the same frame again");
    let normal = r.read_normal().unwrap();
    let cell = r.read_cell().unwrap();
    assert_eq!((normal.len(), cell.len()), (n, n));
    let cells = 23u32 * 23 * 23;
    for p in 0..n {
        if depth[p].is_finite() {
            let len = normal[p].iter().map(|c| c * c).sum::<f32>().sqrt();
            assert!((len - 1.0).abs() < 1e-3, "pixel {p}: |n| = {len}");
            assert!(cell[p] < cells);
        } else {
            assert_eq!(normal[p], [0.0; 3]);
            assert_eq!(cell[p], u32::MAX);
        }
    }
    // Only COLOR: DEPTH is then unavailable, and so is the depth PNG.
    r.set_channels(&[Channel::Color]).unwrap();
    r.render_simple().unwrap();
    assert_eq!(r.read_depth().unwrap_err().kind(), ErrorKind::InvalidOperation);
    assert_eq!(r.write_depth_png(common::temp_path("d.png")).unwrap_err().kind(), ErrorKind::InvalidOperation);
    drop(v);
}

#[test]
fn stats_and_thread_stats() {
    let (_v, _i, mut r) = scene(24, 64, 64);
    r.render_simple().unwrap();
    let s = r.stats().unwrap();
    assert_eq!((s.width, s.height, s.num_threads), (64, 64, 2));
    assert_eq!(s.render_mode, Some(RenderMode::Hybrid));
    assert!(s.hits > 0 && s.rays_cast >= s.hits && s.cells_tested > 0 && s.traversal_steps > 0);
    assert!(s.time_total_ms >= s.time_phase2_ms && s.time_phase2_ms >= 0.0);
    let first = s.frame_id;
    r.render_simple().unwrap();
    assert_eq!(r.stats().unwrap().frame_id, first + 1);
    let mut hits = 0;
    for t in 0..s.num_threads {
        let ts = r.thread_stats(t).unwrap();
        assert!(ts.rays_cast >= ts.hits);
        hits += ts.hits;
    }
    assert_eq!(hits, s.hits, "the threads' hits add up");
    assert_eq!(r.thread_stats(s.num_threads).unwrap_err().kind(), ErrorKind::InvalidArgument);
    r.set_mode(RenderMode::Hybrid).unwrap();
    r.render_simple().unwrap();
    let s = r.stats().unwrap();
    assert_eq!(s.render_mode, Some(RenderMode::Hybrid));
    assert!(s.blocks_projected > 0);
}

#[test]
fn write_pngs() {
    let (_v, _i, mut r) = scene(16, 48, 40);
    r.render_simple().unwrap();
    let (c, d) = (TempFile::new("c.png"), TempFile::new("d.png"));
    r.write_png(&c.0).unwrap();
    r.write_depth_png(&d.0).unwrap();
    assert!(is_png(&std::fs::read(&c.0).unwrap()));
    assert!(is_png(&std::fs::read(&d.0).unwrap()));
    let nowhere = common::temp_path("no-such-dir").join("x.png");
    assert_eq!(r.write_png(&nowhere).unwrap_err().kind(), ErrorKind::Io);
    assert_eq!(r.write_depth_png(&nowhere).unwrap_err().kind(), ErrorKind::Io);
    assert_eq!(r.write_png("a\0b.png").unwrap_err().kind(), ErrorKind::InvalidArgument);
}

#[test]
fn progress_callback_borrows_local_state() {
    let (_v, _i, mut r) = scene(24, 256, 256);
    let mut seen = Vec::new();
    r.render(|p| {
        seen.push(p);
        Flow::Continue
    })
    .unwrap();
    assert!(!seen.is_empty(), "PROGRESS events arrived");
    assert!(seen.iter().all(|p| (0.0..=1.0).contains(p)), "{seen:?}");
    assert!(seen.windows(2).all(|w| w[0] <= w[1]), "monotone: {seen:?}");
    let mut reference = r.read_color().unwrap();
    // A callback-free frame gives the same image.
    r.render_simple().unwrap();
    assert_eq!(r.read_color().unwrap(), reference);
    reference.clear();
}

#[test]
fn callback_cancels_the_frame() {
    let (_v, _i, mut r) = scene(24, 256, 256);
    let calls = AtomicUsize::new(0);
    let e = r
        .render(|_| {
            calls.fetch_add(1, Ordering::Relaxed);
            Flow::Cancel
        })
        .unwrap_err();
    assert!(e.is_cancelled(), "{e}");
    assert_eq!(e.name, "ISOCAST_ERR_CANCELLED");
    assert!(calls.load(Ordering::Relaxed) >= 1);
    assert_eq!(r.read_color().unwrap_err().kind(), ErrorKind::InvalidOperation, "a cancelled frame is not readable");
    // The renderer is fine afterwards.
    r.render(|_| Flow::Continue).unwrap();
    assert_eq!(r.read_color().unwrap().len(), 256 * 256 * 4);
}

/// The default hook prints the deliberate panic (from a library thread); keep
/// the test log clean of it but print every other panic as usual.
fn quiet_expected_panics() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let previous = panic::take_hook();
        panic::set_hook(Box::new(move |info| {
            if info.payload().downcast_ref::<&str>() != Some(&"boom from the progress callback") {
                previous(info);
            }
        }));
    });
}

#[test]
fn panic_in_callback_cancels_and_resumes_in_the_caller() {
    let (_v, _i, mut r) = scene(24, 256, 256);
    r.render_simple().unwrap();
    let reference = r.read_color().unwrap();
    quiet_expected_panics();
    let calls = AtomicUsize::new(0);
    let caught = panic::catch_unwind(AssertUnwindSafe(|| {
        let _ = r.render(|_| {
            calls.fetch_add(1, Ordering::Relaxed);
            panic!("boom from the progress callback");
        });
        unreachable!("render must resume the panic");
    }))
    .unwrap_err();
    assert_eq!(caught.downcast_ref::<&str>(), Some(&"boom from the progress callback"));
    assert_eq!(calls.load(Ordering::Relaxed), 1, "the closure is not called again after it panicked");
    // The frame was cancelled, and the renderer still works.
    assert_eq!(r.read_color().unwrap_err().kind(), ErrorKind::InvalidOperation);
    r.render(|_| Flow::Continue).unwrap();
    assert_eq!(r.read_color().unwrap(), reference);
}

#[test]
fn render_with_reports_tiles_and_frame_ids() {
    let (_v, _i, mut r) = scene(24, 256, 128);
    let mut events = Vec::new();
    r.render_with(|p| {
        events.push(*p);
        Flow::Continue
    })
    .unwrap();
    assert!(!events.is_empty());
    let id = r.stats().unwrap().frame_id;
    for p in &events {
        assert_eq!((p.frame_id, p.width, p.height), (id, 256, 128));
        assert!(p.tiles_done <= p.tiles_total && p.tiles_total > 0);
        assert_eq!(p.fraction, p.tiles_done as f32 / p.tiles_total as f32);
    }
    // cancel() of a frame that is not in flight is OK and changes nothing.
    r.cancel(id).unwrap();
    r.cancel(id + 100).unwrap();
    assert_eq!(r.read_color().unwrap().len(), 256 * 128 * 4);
}

#[test]
fn cancel_from_another_thread() {
    let (_v, _i, mut r) = scene(24, 256, 256);
    let other = r.clone();
    let (tx, rx) = std::sync::mpsc::channel::<u64>();
    let (ack_tx, ack_rx) = std::sync::mpsc::channel::<()>();
    let canceller = std::thread::spawn(move || {
        let id = rx.recv().unwrap();
        other.cancel(id).unwrap();
        ack_tx.send(()).unwrap();
    });
    let mut sent = false;
    let e = r
        .render_with(move |p| {
            if !sent {
                sent = true;
                tx.send(p.frame_id).unwrap();
                // Hold this tile's progress event until the cancel is in.
                ack_rx.recv().unwrap();
            }
            Flow::Continue
        })
        .unwrap_err();
    canceller.join().unwrap();
    assert!(e.is_cancelled(), "{e}");
    r.render_simple().unwrap();
}

#[test]
fn calls_from_inside_the_callback() {
    let (_v, _i, mut r) = scene(24, 256, 256);
    let mut other = r.clone();
    type Inner = (Result<()>, Result<i32>, Result<Vec<u8>>);
    let mut inner: Option<Inner> = None;
    r.render(|_| {
        if inner.is_none() {
            inner = Some((other.render_simple(), other.get_int(Param::ImageWidth), other.read_color()));
        }
        Flow::Continue
    })
    .unwrap();
    let (render, width, read) = inner.expect("the callback ran");
    assert_eq!(render.unwrap_err().kind(), ErrorKind::InvalidOperation, "one frame per renderer in flight");
    assert_eq!(width.unwrap(), 256, "getters work inside the callback");
    assert_eq!(read.unwrap_err().kind(), ErrorKind::InvalidOperation, "no reading during a frame");
}

#[test]
fn clones_share_one_renderer() {
    let (_v, _i, mut r) = scene(16, 64, 64);
    let mut c = r.clone();
    c.set_int(Param::ImageWidth, 77).unwrap();
    assert_eq!(r.get_int(Param::ImageWidth).unwrap(), 77);
    c.render_simple().unwrap();
    assert_eq!(r.frame_size().unwrap(), (77, 64));
    drop(c);
    r.render_simple().unwrap();
}

#[test]
fn drop_order_does_not_matter() {
    let (v, i, mut r) = scene(16, 64, 64);
    drop(v);
    drop(i);
    r.render_simple().unwrap();
    assert_eq!(r.read_color().unwrap().len(), 64 * 64 * 4);
    let (v, i, r) = scene(16, 64, 64);
    drop(r);
    drop(v);
    drop(i);
}

#[test]
fn renderers_on_threads() {
    let (_v, index, mut r) = scene(24, 128, 128);
    r.render_simple().unwrap();
    let reference = r.read_color().unwrap();
    // Sent to another thread and back.
    let r = std::thread::spawn(move || {
        let mut r = r;
        r.render(|_| Flow::Continue).unwrap();
        r
    })
    .join()
    .unwrap();
    assert_eq!(r.read_color().unwrap(), reference);
    // Several renderers sharing one index, rendering at the same time.
    let images: Vec<Vec<u8>> = std::thread::scope(|s| {
        let hs: Vec<_> = (0..3)
            .map(|_| {
                s.spawn(|| {
                    let mut r = Renderer::new(&index).unwrap();
                    r.set_size(128, 128).unwrap();
                    r.set_threads(2).unwrap();
                    r.set_orbit(60.0, 30.0, 1.0).unwrap();
                    r.render_simple().unwrap();
                    r.read_color().unwrap()
                })
            })
            .collect();
        hs.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert!(images.iter().all(|im| *im == reference));
}

#[test]
fn standard_and_hybrid_give_identical_images() {
    let (_v, _i, mut r) = scene(32, 160, 120);
    r.set_channels(&[Channel::Color, Channel::Depth, Channel::Normal, Channel::Cell]).unwrap();
    for (phi, theta, zoom) in [(60.0, 30.0, 1.0), (45.0, 120.0, 4.0), (90.0, 0.0, 1.5)] {
        r.set_orbit(phi, theta, zoom).unwrap();
        let mut frames = Vec::new();
        for mode in [RenderMode::Standard, RenderMode::Hybrid] {
            r.set_mode(mode).unwrap();
            r.render_simple().unwrap();
            let depth: Vec<u32> = r.read_depth().unwrap().iter().map(|d| d.to_bits()).collect();
            let normal: Vec<[u32; 3]> = r.read_normal().unwrap().iter().map(|n| n.map(f32::to_bits)).collect();
            frames.push((r.read_color().unwrap(), depth, normal, r.read_cell().unwrap()));
        }
        assert!(frames[0].1.iter().any(|&d| f32::from_bits(d).is_finite()), "the view hits the surface");
        assert!(frames[0] == frames[1], "standard and hybrid differ at orbit ({phi}, {theta}, {zoom})");
    }
}

#[test]
fn isovalue_and_camera_change_the_image() {
    let (_v, _i, mut r) = scene(24, 64, 64);
    r.render_simple().unwrap();
    let a = r.read_color().unwrap();
    r.set_isovalue(0.3).unwrap();
    r.render_simple().unwrap();
    assert_ne!(r.read_color().unwrap(), a);
    r.set_int(Param::CameraProjection, Projection::Orthographic.raw()).unwrap();
    r.set_float(Param::CameraOrthoHeight, 40.0).unwrap();
    r.render_simple().unwrap();
    assert!(r.read_depth().unwrap().iter().any(|d| d.is_finite()));
}
