//! [`Renderer`]: renders images of an index's isosurfaces.
use crate::error::check;
use crate::frame::{trampoline, Callback};
use crate::util::{arr3, c_path, count_u32, to_i32, vec3};
#[cfg(doc)]
use crate::ErrorKind;
use crate::{sys, Channel, Error, Flow, FramePlan, FrameStats, Index, IsoSurface, Light, Param, Progress};
use crate::{RenderMode, Result, ThreadStats};
use std::ffi::c_void;
use std::fmt;
use std::mem::size_of;
use std::panic;
use std::path::Path;
use std::ptr::{self, NonNull};

/// Renders images of an index's isosurface.  `Clone` adds a reference to the
/// same renderer (shared parameters and framebuffer).
pub struct Renderer(NonNull<sys::isocast_renderer>);

// The C contract: renderer functions may be called from any thread and are
// serialised internally.  Not Sync: `render` borrows the handle mutably for
// the whole frame, and one frame per renderer is in flight at a time.
unsafe impl Send for Renderer {}

impl Renderer {
    /// A renderer of `index` with the default parameters.
    pub fn new(index: &Index) -> Result<Renderer> {
        let mut out = ptr::null_mut();
        check(unsafe { sys::isocast_renderer_create(&mut out, index.as_ptr()) })?;
        Ok(Renderer(NonNull::new(out).expect("isocast returned OK and a NULL renderer")))
    }

    fn ptr(&self) -> *mut sys::isocast_renderer {
        self.0.as_ptr()
    }

    // ---- parameters: staged, snapshotted by each render -----------------------

    pub fn set_int(&mut self, p: Param, value: i32) -> Result<()> {
        check(unsafe { sys::isocast_renderer_set_int(self.ptr(), p.raw(), value) })
    }
    pub fn set_float(&mut self, p: Param, value: f32) -> Result<()> {
        check(unsafe { sys::isocast_renderer_set_float(self.ptr(), p.raw(), value) })
    }
    pub fn set_double(&mut self, p: Param, value: f64) -> Result<()> {
        check(unsafe { sys::isocast_renderer_set_double(self.ptr(), p.raw(), value) })
    }
    pub fn set_vec3(&mut self, p: Param, value: [f32; 3]) -> Result<()> {
        check(unsafe { sys::isocast_renderer_set_vec3(self.ptr(), p.raw(), vec3(value)) })
    }
    pub fn get_int(&self, p: Param) -> Result<i32> {
        let mut v = 0;
        check(unsafe { sys::isocast_renderer_get_int(self.ptr(), p.raw(), &mut v) })?;
        Ok(v)
    }
    pub fn get_float(&self, p: Param) -> Result<f32> {
        let mut v = 0.0;
        check(unsafe { sys::isocast_renderer_get_float(self.ptr(), p.raw(), &mut v) })?;
        Ok(v)
    }
    pub fn get_double(&self, p: Param) -> Result<f64> {
        let mut v = 0.0;
        check(unsafe { sys::isocast_renderer_get_double(self.ptr(), p.raw(), &mut v) })?;
        Ok(v)
    }
    pub fn get_vec3(&self, p: Param) -> Result<[f32; 3]> {
        let mut v = sys::isocast_vec3f::default();
        check(unsafe { sys::isocast_renderer_get_vec3(self.ptr(), p.raw(), &mut v) })?;
        Ok(arr3(v))
    }
    /// A vec3 parameter in double precision (`isocast_renderer_set_vec3d`).
    pub fn set_vec3d(&mut self, p: Param, value: [f64; 3]) -> Result<()> {
        check(unsafe { sys::isocast_renderer_set_vec3d(self.ptr(), p.raw(), value.as_ptr()) })
    }
    /// A vec3 parameter in double precision (`isocast_renderer_get_vec3d`).
    pub fn get_vec3d(&self, p: Param) -> Result<[f64; 3]> {
        let mut v = [0.0f64; 3];
        check(unsafe { sys::isocast_renderer_get_vec3d(self.ptr(), p.raw(), v.as_mut_ptr()) })?;
        Ok(v)
    }

    /// The paper's test views: the eye on a sphere around the volume centre at
    /// zenith `phi` and azimuth `theta` (degrees), `zoom` 1 frames the volume.
    pub fn set_orbit(&mut self, phi_deg: f32, theta_deg: f32, zoom: f32) -> Result<()> {
        check(unsafe { sys::isocast_renderer_set_orbit(self.ptr(), phi_deg, theta_deg, zoom) })
    }

    /// [`Param::ImageWidth`] and [`Param::ImageHeight`].
    pub fn set_size(&mut self, width: u32, height: u32) -> Result<()> {
        self.set_int(Param::ImageWidth, to_i32(width, "width")?)?;
        self.set_int(Param::ImageHeight, to_i32(height, "height")?)
    }
    /// [`Param::RenderMode`].
    pub fn set_mode(&mut self, mode: RenderMode) -> Result<()> {
        self.set_int(Param::RenderMode, mode.raw())
    }
    /// [`Param::Isovalue`].
    pub fn set_isovalue(&mut self, isovalue: f64) -> Result<()> {
        self.set_double(Param::Isovalue, isovalue)
    }
    /// [`Param::NumThreads`]; 0 = online CPUs.
    pub fn set_threads(&mut self, threads: u32) -> Result<()> {
        self.set_int(Param::NumThreads, to_i32(threads, "thread count")?)
    }
    /// [`Param::Channels`]: the outputs the next frames produce.
    pub fn set_channels(&mut self, channels: &[Channel]) -> Result<()> {
        self.set_int(Param::Channels, channels.iter().fold(0, |m, c| m | c.bit()))
    }

    // ---- scene: staged like the parameters ----------------------------------------

    /// 1..8 lights; an empty slice restores the one headlight without shadows.
    /// More than 8, a bad vector or a negative colour: [`ErrorKind::InvalidArgument`].
    pub fn set_lights(&mut self, lights: &[Light]) -> Result<()> {
        let raw: Vec<sys::isocast_light> = lights.iter().map(Light::raw).collect();
        let n = count_u32(raw.len(), "lights")?;
        let p = if raw.is_empty() { ptr::null() } else { raw.as_ptr() };
        check(unsafe { sys::isocast_renderer_set_lights(self.ptr(), p, n, size_of::<sys::isocast_light>()) })
    }

    /// 1..8 isosurfaces drawn together (the first hit along a ray is the first
    /// crossing of any of them); an empty slice goes back to [`Param::Isovalue`]
    /// alone.  More than 8, a non-finite value, a colour outside 0..1 or an
    /// opacity outside (0, 1]: [`ErrorKind::InvalidArgument`].
    pub fn set_isosurfaces(&mut self, surfaces: &[IsoSurface]) -> Result<()> {
        let raw: Vec<sys::isocast_isosurface> = surfaces.iter().map(IsoSurface::raw).collect();
        let n = count_u32(raw.len(), "isosurfaces")?;
        let p = if raw.is_empty() { ptr::null() } else { raw.as_ptr() };
        check(unsafe { sys::isocast_renderer_set_isosurfaces(self.ptr(), p, n, size_of::<sys::isocast_isosurface>()) })
    }

    /// 0..6 world clip planes `[nx, ny, nz, d]`: points with n.p + d >= 0 are
    /// kept.  More than 6, a non-finite value or a zero normal:
    /// [`ErrorKind::InvalidArgument`].
    pub fn set_clip_planes(&mut self, planes: &[[f32; 4]]) -> Result<()> {
        let n = count_u32(planes.len(), "clip planes")?;
        let p = if planes.is_empty() { ptr::null() } else { planes.as_ptr().cast::<f32>() };
        check(unsafe { sys::isocast_renderer_set_clip_planes(self.ptr(), p, n) })
    }

    /// What a frame with the staged settings will run.
    pub fn plan(&self) -> Result<FramePlan> {
        let mut p: sys::isocast_frame_plan = unsafe { std::mem::zeroed() };
        p.size = size_of::<sys::isocast_frame_plan>();
        check(unsafe { sys::isocast_renderer_get_plan(self.ptr(), &mut p) })?;
        Ok(FramePlan {
            stages: p.stages,
            num_isosurfaces: p.num_isosurfaces,
            num_lights: p.num_lights,
            num_shadow_lights: p.num_shadow_lights,
            ao_samples: p.ao_samples,
            num_clip_planes: p.num_clip_planes,
            max_layers: p.max_layers,
            secondary_rays_per_hit: p.secondary_rays_per_hit,
        })
    }

    // ---- frames ----------------------------------------------------------------

    /// Renders one frame and blocks until it is done.  `progress` is called
    /// on a library thread with the fraction of tiles finished (PROGRESS
    /// events only) and may cancel the frame.  A panic in `progress` cancels
    /// the frame and is resumed here once the frame has finished; the renderer
    /// stays usable.
    pub fn render<F>(&mut self, mut progress: F) -> Result<()>
    where
        F: FnMut(f32) -> Flow + Send,
    {
        self.render_with(|p| progress(p.fraction))
    }

    /// [`Renderer::render`] with every field of the PROGRESS events.
    pub fn render_with<F>(&mut self, mut progress: F) -> Result<()>
    where
        F: FnMut(&Progress) -> Flow + Send,
    {
        let mut cb = Callback { f: &mut progress, panic: None };
        let user_data = &mut cb as *mut Callback<'_> as *mut c_void;
        let mut id = 0u64;
        check(unsafe { sys::isocast_renderer_render(self.ptr(), Some(trampoline), user_data, &mut id) })?;
        // `cb` must outlive the frame: wait(-1) returns only after the DONE
        // event's callback has returned.  (It fails early only when called
        // from this renderer's own frame callback, and then render above has
        // already failed with INVALID_OPERATION: a frame is in flight.)
        let result = check(unsafe { sys::isocast_renderer_wait(self.ptr(), id, -1) });
        if let Some(payload) = cb.panic.take() {
            panic::resume_unwind(payload);
        }
        result
    }

    /// Renders one frame without a callback and blocks until it is done.
    pub fn render_simple(&mut self) -> Result<()> {
        check(unsafe { sys::isocast_renderer_render_sync(self.ptr(), None, ptr::null_mut()) })
    }

    /// Requests cancellation of frame `frame_id` ([`Progress::frame_id`]) if
    /// it is in flight; OK otherwise too.  For use from another thread through
    /// a clone; inside the callback, returning [`Flow::Cancel`] is simpler.
    pub fn cancel(&self, frame_id: u64) -> Result<()> {
        check(unsafe { sys::isocast_renderer_cancel(self.ptr(), frame_id) })
    }

    // ---- output of the last finished frame -----------------------------------------

    /// Width and height of the last finished frame.
    pub fn frame_size(&self) -> Result<(u32, u32)> {
        let s = self.stats()?;
        Ok((s.width, s.height))
    }

    /// Copies a channel: the frame's size comes from its stats, and a frame
    /// finished by a clone in between is detected by its id.
    fn read<T: Copy + Default>(&self, channel: Channel, elems_per_pixel: usize) -> Result<Vec<T>> {
        debug_assert_eq!(size_of::<T>() * elems_per_pixel, channel.pixel_size());
        for _ in 0..8 {
            let before = self.stats()?;
            let n = before.width as usize * before.height as usize * elems_per_pixel;
            let mut v = vec![T::default(); n];
            check(unsafe {
                sys::isocast_renderer_read_channel(self.ptr(), channel.raw(), v.as_mut_ptr().cast(), n * size_of::<T>())
            })?;
            if self.stats()?.frame_id == before.frame_id {
                return Ok(v);
            }
        }
        Err(Error::local(sys::ISOCAST_ERR_INVALID_OPERATION, "frames kept finishing while reading a channel"))
    }

    /// RGBA8, width * height * 4 bytes, row 0 at the top.
    pub fn read_color(&self) -> Result<Vec<u8>> {
        self.read(Channel::Color, 4)
    }
    /// Ray distance per pixel, +inf where nothing was hit.
    pub fn read_depth(&self) -> Result<Vec<f32>> {
        self.read(Channel::Depth, 1)
    }
    /// Unit world normal per pixel, 0 where nothing was hit.  Needs
    /// [`Channel::Normal`] in [`Param::Channels`].
    pub fn read_normal(&self) -> Result<Vec<[f32; 3]>> {
        self.read(Channel::Normal, 1)
    }
    /// Linear index of the hit cell per pixel, u32::MAX where nothing was hit.
    /// Needs [`Channel::Cell`] in [`Param::Channels`].
    pub fn read_cell(&self) -> Result<Vec<u32>> {
        self.read(Channel::Cell, 1)
    }
    /// World position of the hit per pixel, 0 where nothing was hit.  Needs
    /// [`Channel::Position`] in [`Param::Channels`].
    pub fn read_position(&self) -> Result<Vec<[f32; 3]>> {
        self.read(Channel::Position, 1)
    }
    /// Index of the isosurface hit first per pixel (into the slice given to
    /// [`Renderer::set_isosurfaces`]; 0 for the default scene), -1 where nothing
    /// was hit.  Needs [`Channel::SurfaceId`] in [`Param::Channels`].
    pub fn read_surface_id(&self) -> Result<Vec<i32>> {
        self.read(Channel::SurfaceId, 1)
    }
    /// 1 where a surface was hit, else 0.  Needs [`Channel::HitMask`] in
    /// [`Param::Channels`].
    pub fn read_hit_mask(&self) -> Result<Vec<u8>> {
        self.read(Channel::HitMask, 1)
    }

    /// The colour as an 8-bit RGBA PNG.
    pub fn write_png(&self, path: impl AsRef<Path>) -> Result<()> {
        let path = c_path(path.as_ref())?;
        check(unsafe { sys::isocast_renderer_write_png(self.ptr(), path.as_ptr()) })
    }
    /// The depth as a 16-bit grey PNG: near..far hits 65535..1, no hit 0.
    pub fn write_depth_png(&self, path: impl AsRef<Path>) -> Result<()> {
        let path = c_path(path.as_ref())?;
        check(unsafe { sys::isocast_renderer_write_depth_png(self.ptr(), path.as_ptr()) })
    }

    pub fn stats(&self) -> Result<FrameStats> {
        let mut s: sys::isocast_frame_stats = unsafe { std::mem::zeroed() };
        s.size = size_of::<sys::isocast_frame_stats>();
        check(unsafe { sys::isocast_renderer_get_stats(self.ptr(), &mut s) })?;
        Ok(FrameStats {
            frame_id: s.frame_id,
            width: s.width,
            height: s.height,
            num_threads: s.num_threads,
            render_mode: RenderMode::from_raw(s.render_mode as i32),
            rays_cast: s.rays_cast,
            traversal_steps: s.traversal_steps,
            cells_tested: s.cells_tested,
            hits: s.hits,
            misses: s.misses,
            bono_nodes_visited: s.bono_nodes_visited,
            blocks_projected: s.blocks_projected,
            lists_empty: s.lists_empty,
            lists_partial: s.lists_partial,
            lists_full: s.lists_full,
            miss_after_partial: s.miss_after_partial,
            miss_after_full: s.miss_after_full,
            resumed: s.resumed,
            time_phase1_ms: s.time_phase1_ms,
            time_schedule_ms: s.time_schedule_ms,
            time_phase2_ms: s.time_phase2_ms,
            time_total_ms: s.time_total_ms,
            evaluations: s.evaluations,
            hybrid_k: s.hybrid_k,
            nodes_listed: s.nodes_listed,
        })
    }

    /// Thread `thread` (0..stats().num_threads) of the last finished frame.
    pub fn thread_stats(&self, thread: u32) -> Result<ThreadStats> {
        let mut s: sys::isocast_thread_stats = unsafe { std::mem::zeroed() };
        s.size = size_of::<sys::isocast_thread_stats>();
        check(unsafe { sys::isocast_renderer_get_thread_stats(self.ptr(), thread, &mut s) })?;
        Ok(ThreadStats {
            rays_cast: s.rays_cast,
            traversal_steps: s.traversal_steps,
            cells_tested: s.cells_tested,
            hits: s.hits,
            blocks_projected: s.blocks_projected,
            tasks: s.tasks,
            time_phase1_ms: s.time_phase1_ms,
            time_phase2_ms: s.time_phase2_ms,
        })
    }

    /// The raw handle, still owned by `self`.
    pub fn as_ptr(&self) -> *mut sys::isocast_renderer {
        self.ptr()
    }

    /// Takes over one reference to a raw handle.
    ///
    /// # Safety
    /// `ptr` must be a live renderer handle whose reference the caller owns.
    pub unsafe fn from_raw(ptr: NonNull<sys::isocast_renderer>) -> Renderer {
        Renderer(ptr)
    }
}

impl Clone for Renderer {
    fn clone(&self) -> Renderer {
        let p = unsafe { sys::isocast_renderer_retain(self.ptr()) };
        Renderer(NonNull::new(p).expect("isocast_renderer_retain returned NULL"))
    }
}

impl Drop for Renderer {
    fn drop(&mut self) {
        unsafe { sys::isocast_renderer_release(self.ptr()) }
    }
}

impl fmt::Debug for Renderer {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Renderer").field("ptr", &self.0).finish()
    }
}
