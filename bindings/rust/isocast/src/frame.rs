//! What a frame reports: progress events, the callback that carries them, and statistics.
use crate::{sys, RenderMode};
#[cfg(doc)]
use crate::{ErrorKind, Renderer};
use std::any::Any;
use std::ffi::{c_int, c_void};
use std::panic::{self, AssertUnwindSafe};

/// What a progress callback tells the frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Flow {
    Continue,
    /// Cancel the frame (best effort): `render` returns an [`ErrorKind::Cancelled`] error.
    Cancel,
}

/// Statistics of the last finished frame (`isocast_frame_stats`).  Times in ms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameStats {
    pub frame_id: u64,
    pub width: u32,
    pub height: u32,
    pub num_threads: u32,
    pub render_mode: Option<RenderMode>,
    pub rays_cast: u64,
    pub traversal_steps: u64,
    pub cells_tested: u64,
    pub hits: u64,
    pub misses: u64,
    pub bono_nodes_visited: u64,
    pub blocks_projected: u64,
    pub lists_empty: u64,
    pub lists_partial: u64,
    pub lists_full: u64,
    pub miss_after_partial: u64,
    pub miss_after_full: u64,
    pub resumed: u64,
    pub time_phase1_ms: f64,
    pub time_schedule_ms: f64,
    pub time_phase2_ms: f64,
    pub time_total_ms: f64,
    pub evaluations: u64,
    /// The list bound the frame used (HYBRID_K, or less for huge lists); 0 in standard mode.
    pub hybrid_k: u32,
    /// Phase I: BONO nodes listed whole instead of their blocks (adaptive, far views).
    pub nodes_listed: u64,
}

/// One thread's share of the last finished frame (`isocast_thread_stats`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThreadStats {
    pub rays_cast: u64,
    pub traversal_steps: u64,
    pub cells_tested: u64,
    pub hits: u64,
    pub blocks_projected: u64,
    pub tasks: u64,
    pub time_phase1_ms: f64,
    pub time_phase2_ms: f64,
}

/// One PROGRESS event of a frame, for [`Renderer::render_with`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// The frame's id, for [`Renderer::cancel`] (e.g. from another thread).
    pub frame_id: u64,
    /// 0..1, the fraction of tiles finished.
    pub fraction: f32,
    pub tiles_done: u32,
    pub tiles_total: u32,
    pub width: u32,
    pub height: u32,
}

/// The state a frame's callback reaches through `user_data`.
pub(crate) struct Callback<'a> {
    pub(crate) f: &'a mut (dyn FnMut(&Progress) -> Flow + Send + 'a),
    pub(crate) panic: Option<Box<dyn Any + Send + 'static>>,
}

/// The frame callback: runs on a library thread, one call at a time, while the
/// caller of `render` is blocked in `isocast_renderer_wait`.
pub(crate) unsafe extern "C" fn trampoline(info: *const sys::isocast_frame_info, user_data: *mut c_void) -> c_int {
    let cb = &mut *(user_data as *mut Callback<'_>);
    if cb.panic.is_some() {
        return 1; // keep asking for cancellation
    }
    let info = &*info;
    if info.event != sys::ISOCAST_FRAME_PROGRESS {
        return 0;
    }
    let progress = Progress {
        frame_id: info.frame_id,
        fraction: info.progress,
        tiles_done: info.tiles_done,
        tiles_total: info.tiles_total,
        width: info.width,
        height: info.height,
    };
    match panic::catch_unwind(AssertUnwindSafe(|| (cb.f)(&progress))) {
        Ok(Flow::Continue) => 0,
        Ok(Flow::Cancel) => 1,
        Err(payload) => {
            // Never unwind into C: cancel the frame, re-raise after the wait.
            cb.panic = Some(payload);
            1
        }
    }
}
