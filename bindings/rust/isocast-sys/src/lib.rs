//! Raw FFI declarations for libisocast (`include/isocast/isocast.h`).
//!
//! Declarations only, no logic: opaque handle types, every public struct
//! mirrored field for field with `#[repr(C)]`, every C enum as a `c_int` type
//! alias with one `pub const` per enumerator (an unknown value coming from a
//! newer library must not be undefined behaviour), the callback types, and
//! one `extern "C"` declaration per `ISOCAST_API` function.
//!
//! `tests/drift.rs` parses the C header and this file and fails when they
//! disagree (function names and signatures, struct fields, enumerators, the
//! LP64 sizes and offsets).  Use the safe `isocast` crate unless you need the
//! raw interface.
#![no_std]
#![allow(non_camel_case_types, non_snake_case)]

use core::ffi::{c_char, c_int, c_void};
use core::marker::{PhantomData, PhantomPinned};

/// The library version these declarations were written for (`ISOCAST_VERSION_MAJOR`).
pub const ISOCAST_VERSION_MAJOR: u32 = 0;
/// `ISOCAST_VERSION_MINOR`; a library with the same major and at least this minor fits.
pub const ISOCAST_VERSION_MINOR: u32 = 1;

// ---- Opaque handles: zero-sized, !Send/!Sync/!Unpin until the safe crate decides.
macro_rules! opaque {
    ($($(#[$m:meta])* $name:ident),*) => {$(
        $(#[$m])*
        #[repr(C)]
        pub struct $name { _data: [u8; 0], _marker: PhantomData<(*mut u8, PhantomPinned)> }
    )*};
}
opaque!(
    /// An immutable, reference-counted volume of samples.
    isocast_volume,
    /// An immutable, reference-counted acceleration structure over a volume.
    isocast_index,
    /// A reference-counted renderer with its own thread pool.
    isocast_renderer
);

// ---- Status codes ------------------------------------------------------------
pub type isocast_status = c_int;
pub const ISOCAST_OK: isocast_status = 0;
pub const ISOCAST_ERR_INVALID_ARGUMENT: isocast_status = -1;
pub const ISOCAST_ERR_OUT_OF_MEMORY: isocast_status = -2;
pub const ISOCAST_ERR_INVALID_OPERATION: isocast_status = -3;
pub const ISOCAST_ERR_UNSUPPORTED: isocast_status = -4;
pub const ISOCAST_ERR_IO: isocast_status = -5;
pub const ISOCAST_ERR_CANCELLED: isocast_status = -6;
pub const ISOCAST_ERR_TIMEOUT: isocast_status = -7;
pub const ISOCAST_ERR_ABI_MISMATCH: isocast_status = -8;
pub const ISOCAST_ERR_FORMAT: isocast_status = -9;
pub const ISOCAST_ERR_INTERNAL: isocast_status = -99;

// ---- Plain value types -------------------------------------------------------
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct isocast_vec3f {
    pub x: f32,
    pub y: f32,
    pub z: f32,
}

pub type isocast_scalar_type = c_int;
pub const ISOCAST_SCALAR_U8: isocast_scalar_type = 1;
pub const ISOCAST_SCALAR_U16: isocast_scalar_type = 2;
pub const ISOCAST_SCALAR_I16: isocast_scalar_type = 3;
pub const ISOCAST_SCALAR_F32: isocast_scalar_type = 4;
pub const ISOCAST_SCALAR_F64: isocast_scalar_type = 5;

// ---- Volume -------------------------------------------------------------------
pub type isocast_release_fn = Option<unsafe extern "C" fn(user_data: *mut c_void, data: *const c_void)>;

/// Set `size` to `size_of::<isocast_volume_desc>()` (`ISOCAST_VOLUME_DESC_INIT`).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct isocast_volume_desc {
    pub size: usize,
    pub dims: [u32; 3],
    pub type_: isocast_scalar_type,
    pub spacing: isocast_vec3f,
    pub origin: isocast_vec3f,
    pub data: *const c_void,
    pub data_size: usize,
    pub release_fn: isocast_release_fn,
    pub release_user_data: *mut c_void,
    pub reserved: [u64; 4],
}

pub type isocast_endian = c_int;
pub const ISOCAST_ENDIAN_NATIVE: isocast_endian = 0;
pub const ISOCAST_ENDIAN_LITTLE: isocast_endian = 1;
pub const ISOCAST_ENDIAN_BIG: isocast_endian = 2;

/// Set `size` to `size_of::<isocast_raw_desc>()` (`ISOCAST_RAW_DESC_INIT`).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct isocast_raw_desc {
    pub size: usize,
    pub path: *const c_char,
    pub dims: [u32; 3],
    pub type_: isocast_scalar_type,
    pub endian: isocast_endian,
    pub header_offset: u64,
    pub spacing: isocast_vec3f,
    pub origin: isocast_vec3f,
    pub reserved: [u64; 4],
}

// ---- Volume files of any supported format (since 0.2) -------------------------
pub type isocast_file_format = c_int;
pub const ISOCAST_FORMAT_AUTO: isocast_file_format = 0;
pub const ISOCAST_FORMAT_NRRD: isocast_file_format = 1;
pub const ISOCAST_FORMAT_NIFTI: isocast_file_format = 2;
pub const ISOCAST_FORMAT_METAIMAGE: isocast_file_format = 3;
pub const ISOCAST_FORMAT_RAW: isocast_file_format = 4;

pub type isocast_load_flag = c_int;
pub const ISOCAST_LOAD_CONFINE_DATA_FILES: isocast_load_flag = 1 << 0;

/// Set `size` to `size_of::<isocast_load_desc>()` (`ISOCAST_LOAD_DESC_INIT`).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct isocast_load_desc {
    pub size: usize,
    pub format: isocast_file_format,
    pub flags: u32,
    pub reserved: [u64; 4],
}

pub type isocast_volume_flag = c_int;
pub const ISOCAST_VOLUME_ORIENTATION_DROPPED: isocast_volume_flag = 1 << 0;
pub const ISOCAST_VOLUME_AXES_FLIPPED: isocast_volume_flag = 1 << 1;
pub const ISOCAST_VOLUME_VALUES_SCALED: isocast_volume_flag = 1 << 2;
pub const ISOCAST_VOLUME_TYPE_CONVERTED: isocast_volume_flag = 1 << 3;

pub type isocast_generator = c_int;
pub const ISOCAST_GEN_MARSCHNER_LOBB: isocast_generator = 1;
pub const ISOCAST_GEN_SPHERE: isocast_generator = 2;
pub const ISOCAST_GEN_TORUS: isocast_generator = 3;
pub const ISOCAST_GEN_NESTED_SPHERES: isocast_generator = 4;
pub const ISOCAST_GEN_TURBULENCE: isocast_generator = 5;
pub const ISOCAST_GEN_HEAD_PHANTOM: isocast_generator = 6;

/// Set `size` to `size_of::<isocast_generator_desc>()` (`ISOCAST_GENERATOR_DESC_INIT`).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct isocast_generator_desc {
    pub size: usize,
    pub generator: isocast_generator,
    pub dims: [u32; 3],
    pub type_: isocast_scalar_type,
    pub seed: u64,
    pub params: [f64; 4],
    pub num_threads: u32,
    pub reserved32: u32,
    pub reserved: [u64; 3],
}

/// Set `size` to `size_of::<isocast_volume_info>()` (`ISOCAST_VOLUME_INFO_INIT`).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct isocast_volume_info {
    pub size: usize,
    pub dims: [u32; 3],
    pub type_: isocast_scalar_type,
    pub spacing: isocast_vec3f,
    pub origin: isocast_vec3f,
    pub value_min: f64,
    pub value_max: f64,
    pub suggested_isovalue: f64,
    pub sample_bytes: u64,
    pub borrowed: u32,
    pub nonfinite_count: u32,
    /// Since 0.2.
    pub flags: u32,
    pub format: isocast_file_format,
}

// ---- Index ----------------------------------------------------------------------
/// Set `size` to `size_of::<isocast_index_desc>()` (`ISOCAST_INDEX_DESC_INIT`).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct isocast_index_desc {
    pub size: usize,
    pub block_size: u32,
    pub num_threads: u32,
    pub reserved: [u64; 4],
}

/// Set `size` to `size_of::<isocast_query_desc>()` (`ISOCAST_QUERY_DESC_INIT`).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct isocast_query_desc {
    pub size: usize,
    pub isovalue: f64,
    pub accuracy: i32,
    pub precision: i32,
    pub normal_method: i32,
    pub flags: u32,
    pub reserved: [u64; 4],
}

pub type isocast_query_flag = c_int;
pub const ISOCAST_QUERY_ANY_HIT: isocast_query_flag = 1;
pub const ISOCAST_QUERY_NO_NORMALS: isocast_query_flag = 2;

#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct isocast_ray {
    pub org: [f64; 3],
    pub dir: [f64; 3],
    pub tnear: f64,
    pub tfar: f64,
}

#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct isocast_ray_hit {
    pub t: f64,
    pub error: f64,
    pub cell: u64,
    pub normal: [f32; 3],
    pub reserved32: u32,
}

/// Set `size` to `size_of::<isocast_index_info>()` (`ISOCAST_INDEX_INFO_INIT`).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct isocast_index_info {
    pub size: usize,
    pub block_size: u32,
    pub blocks: [u32; 3],
    pub num_blocks: u64,
    pub num_bono_nodes: u64,
    pub bono_depth: u32,
    pub reserved32: u32,
    pub index_bytes: u64,
    pub sample_bytes: u64,
    pub build_ms: f64,
}

// ---- Renderer parameters ----------------------------------------------------------
pub type isocast_param = c_int;
pub const ISOCAST_PARAM_ISOVALUE: isocast_param = 1;
pub const ISOCAST_PARAM_IMAGE_WIDTH: isocast_param = 2;
pub const ISOCAST_PARAM_IMAGE_HEIGHT: isocast_param = 3;
pub const ISOCAST_PARAM_NUM_THREADS: isocast_param = 4;
pub const ISOCAST_PARAM_RENDER_MODE: isocast_param = 5;
pub const ISOCAST_PARAM_CHANNELS: isocast_param = 6;
pub const ISOCAST_PARAM_TILE_SIZE: isocast_param = 7;
pub const ISOCAST_PARAM_HYBRID_K: isocast_param = 8;
pub const ISOCAST_PARAM_HYBRID_PACKET: isocast_param = 9;
pub const ISOCAST_PARAM_HYBRID_ADAPTIVE: isocast_param = 10;
pub const ISOCAST_PARAM_TILE_CURVE: isocast_param = 11;
pub const ISOCAST_PARAM_SCHEDULE: isocast_param = 12;
pub const ISOCAST_PARAM_CAMERA_EYE: isocast_param = 16;
pub const ISOCAST_PARAM_CAMERA_TARGET: isocast_param = 17;
pub const ISOCAST_PARAM_CAMERA_UP: isocast_param = 18;
pub const ISOCAST_PARAM_CAMERA_FOVY: isocast_param = 19;
pub const ISOCAST_PARAM_CAMERA_PROJECTION: isocast_param = 20;
pub const ISOCAST_PARAM_CAMERA_ORTHO_HEIGHT: isocast_param = 21;
pub const ISOCAST_PARAM_NORMAL_METHOD: isocast_param = 40;
pub const ISOCAST_PARAM_SURFACE_COLOR: isocast_param = 41;
pub const ISOCAST_PARAM_BACKGROUND_COLOR: isocast_param = 42;
pub const ISOCAST_PARAM_AMBIENT: isocast_param = 43;
pub const ISOCAST_PARAM_ACCURACY: isocast_param = 44;
pub const ISOCAST_PARAM_INTERSECT_METHOD: isocast_param = 45;
pub const ISOCAST_PARAM_INTERSECT_STEPS: isocast_param = 46;
pub const ISOCAST_PARAM_PRECISION: isocast_param = 47;
pub const ISOCAST_PARAM_SPECULAR: isocast_param = 48;
pub const ISOCAST_PARAM_SHININESS: isocast_param = 49;
pub const ISOCAST_PARAM_AO_SAMPLES: isocast_param = 50;
pub const ISOCAST_PARAM_AO_RADIUS: isocast_param = 51;
pub const ISOCAST_PARAM_AO_SEED: isocast_param = 52;
pub const ISOCAST_PARAM_MAX_LAYERS: isocast_param = 53;
pub const ISOCAST_PARAM_CLIP_BOX: isocast_param = 54;
pub const ISOCAST_PARAM_CLIP_BOX_MIN: isocast_param = 55;
pub const ISOCAST_PARAM_CLIP_BOX_MAX: isocast_param = 56;
pub const ISOCAST_PARAM_CLIP_CAP: isocast_param = 57;
pub const ISOCAST_PARAM_FOG_START: isocast_param = 58;
pub const ISOCAST_PARAM_FOG_END: isocast_param = 59;
pub const ISOCAST_PARAM_FOG_COLOR: isocast_param = 60;
pub const ISOCAST_PARAM_BACKGROUND_BOTTOM: isocast_param = 61;
pub const ISOCAST_PARAM_BACKGROUND_GRADIENT: isocast_param = 62;

pub type isocast_render_mode = c_int;
pub const ISOCAST_MODE_STANDARD: isocast_render_mode = 1;
pub const ISOCAST_MODE_HYBRID: isocast_render_mode = 2;

pub type isocast_schedule = c_int;
pub const ISOCAST_SCHEDULE_GROUPS: isocast_schedule = 0;
pub const ISOCAST_SCHEDULE_STATIC: isocast_schedule = 1;
pub const ISOCAST_SCHEDULE_DYNAMIC: isocast_schedule = 2;

pub type isocast_curve = c_int;
pub const ISOCAST_CURVE_MORTON: isocast_curve = 0;
pub const ISOCAST_CURVE_HILBERT: isocast_curve = 1;

pub type isocast_param_type = c_int;
pub const ISOCAST_PARAM_TYPE_INT: isocast_param_type = 1;
pub const ISOCAST_PARAM_TYPE_FLOAT: isocast_param_type = 2;
pub const ISOCAST_PARAM_TYPE_VEC3: isocast_param_type = 3;

pub type isocast_projection = c_int;
pub const ISOCAST_PROJECTION_PERSPECTIVE: isocast_projection = 1;
pub const ISOCAST_PROJECTION_ORTHOGRAPHIC: isocast_projection = 2;

pub type isocast_normal_method = c_int;
pub const ISOCAST_NORMAL_CENTRAL: isocast_normal_method = 1;
pub const ISOCAST_NORMAL_FORWARD: isocast_normal_method = 2;
pub const ISOCAST_NORMAL_ANALYTIC: isocast_normal_method = 3;
pub const ISOCAST_NORMAL_INTERP_CD: isocast_normal_method = 4;

pub type isocast_accuracy = c_int;
pub const ISOCAST_ACCURACY_FAST: isocast_accuracy = 1;
pub const ISOCAST_ACCURACY_BALANCED: isocast_accuracy = 2;
pub const ISOCAST_ACCURACY_EXACT: isocast_accuracy = 3;

pub type isocast_intersect_method = c_int;
pub const ISOCAST_INTERSECT_LINEAR: isocast_intersect_method = 1;
pub const ISOCAST_INTERSECT_NEUBAUER: isocast_intersect_method = 2;
pub const ISOCAST_INTERSECT_MARMITT: isocast_intersect_method = 3;

pub type isocast_precision = c_int;
pub const ISOCAST_PRECISION_FLOAT: isocast_precision = 1;
pub const ISOCAST_PRECISION_DOUBLE: isocast_precision = 2;

// ---- Scene: lights, isosurfaces, clip planes -------------------------------------------
pub type isocast_light_type = c_int;
pub const ISOCAST_LIGHT_HEADLIGHT: isocast_light_type = 1;
pub const ISOCAST_LIGHT_DIRECTIONAL: isocast_light_type = 2;
pub const ISOCAST_LIGHT_POINT: isocast_light_type = 3;

/// An array element of `isocast_renderer_set_lights` (pass
/// `size_of::<isocast_light>()` as its element size).  `vector`: the direction
/// the light travels (DIRECTIONAL) or its world position (POINT).
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct isocast_light {
    pub type_: isocast_light_type,
    pub vector: isocast_vec3f,
    pub color: isocast_vec3f,
    pub cast_shadows: u32,
}

/// An array element of `isocast_renderer_set_isosurfaces` (element size
/// `size_of::<isocast_isosurface>()`); `opacity` in (0, 1].
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct isocast_isosurface {
    pub value: f64,
    pub color: isocast_vec3f,
    pub opacity: f32,
}

/// Bit flags of `isocast_frame_plan::stages`.
pub type isocast_stage = c_int;
pub const ISOCAST_STAGE_TRACE: isocast_stage = 1 << 0;
pub const ISOCAST_STAGE_MULTI_ISO: isocast_stage = 1 << 1;
pub const ISOCAST_STAGE_LAYERS: isocast_stage = 1 << 2;
pub const ISOCAST_STAGE_CLIP: isocast_stage = 1 << 3;
pub const ISOCAST_STAGE_CAP: isocast_stage = 1 << 4;
pub const ISOCAST_STAGE_NORMALS: isocast_stage = 1 << 5;
pub const ISOCAST_STAGE_SHADE: isocast_stage = 1 << 6;
pub const ISOCAST_STAGE_LIGHTS: isocast_stage = 1 << 7;
pub const ISOCAST_STAGE_SPECULAR: isocast_stage = 1 << 8;
pub const ISOCAST_STAGE_SHADOWS: isocast_stage = 1 << 9;
pub const ISOCAST_STAGE_AO: isocast_stage = 1 << 10;
pub const ISOCAST_STAGE_FOG: isocast_stage = 1 << 11;
pub const ISOCAST_STAGE_GRADIENT: isocast_stage = 1 << 12;

/// Set `size` to `size_of::<isocast_frame_plan>()` (`ISOCAST_FRAME_PLAN_INIT`).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct isocast_frame_plan {
    pub size: usize,
    pub stages: u32,
    pub num_isosurfaces: u32,
    pub num_lights: u32,
    pub num_shadow_lights: u32,
    pub ao_samples: u32,
    pub num_clip_planes: u32,
    pub max_layers: u32,
    pub secondary_rays_per_hit: u32,
}

// ---- Frames ---------------------------------------------------------------------------
pub type isocast_frame_event = c_int;
pub const ISOCAST_FRAME_PROGRESS: isocast_frame_event = 1;
pub const ISOCAST_FRAME_DONE: isocast_frame_event = 2;

/// Set `size` to `size_of::<isocast_frame_stats>()` (`ISOCAST_FRAME_STATS_INIT`).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct isocast_frame_stats {
    pub size: usize,
    pub frame_id: u64,
    pub width: u32,
    pub height: u32,
    pub num_threads: u32,
    pub render_mode: u32,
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
    pub hybrid_k: u32,
    pub reserved32: u32,
    pub nodes_listed: u64,
}

/// Set `size` to `size_of::<isocast_thread_stats>()` (`ISOCAST_THREAD_STATS_INIT`).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct isocast_thread_stats {
    pub size: usize,
    pub rays_cast: u64,
    pub traversal_steps: u64,
    pub cells_tested: u64,
    pub hits: u64,
    pub blocks_projected: u64,
    pub tasks: u64,
    pub time_phase1_ms: f64,
    pub time_phase2_ms: f64,
}

/// Filled by the library (`size` is the library's own size and may exceed ours:
/// read only the fields declared here).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct isocast_frame_info {
    pub size: usize,
    pub frame_id: u64,
    pub event: isocast_frame_event,
    pub status: isocast_status,
    pub progress: f32,
    pub tiles_done: u32,
    pub tiles_total: u32,
    pub width: u32,
    pub height: u32,
    pub rgba8: *const u8,
    pub depth: *const f32,
    pub stats: *const isocast_frame_stats,
}

/// Return 0 to continue, non-zero to cancel the frame.  Runs on a library thread.
pub type isocast_frame_fn =
    Option<unsafe extern "C" fn(info: *const isocast_frame_info, user_data: *mut c_void) -> c_int>;

// ---- Output channels -------------------------------------------------------------------
pub type isocast_channel = c_int;
pub const ISOCAST_CHANNEL_COLOR: isocast_channel = 1;
pub const ISOCAST_CHANNEL_DEPTH: isocast_channel = 2;
pub const ISOCAST_CHANNEL_NORMAL: isocast_channel = 3;
pub const ISOCAST_CHANNEL_CELL: isocast_channel = 4;
pub const ISOCAST_CHANNEL_POSITION: isocast_channel = 5;
pub const ISOCAST_CHANNEL_SURFACE_ID: isocast_channel = 6;
pub const ISOCAST_CHANNEL_HIT_MASK: isocast_channel = 7;
pub const ISOCAST_CHANNEL_POSITION64: isocast_channel = 9;

/// `ISOCAST_CHANNEL_BIT(c)`: the bit of a channel in `ISOCAST_PARAM_CHANNELS`.
pub const fn ISOCAST_CHANNEL_BIT(c: isocast_channel) -> c_int {
    1 << c
}

// ---- Functions: one declaration per ISOCAST_API function, in header order ----------------
extern "C" {
    pub fn isocast_status_name(status: isocast_status) -> *const c_char;
    pub fn isocast_last_error_message() -> *const c_char;
    pub fn isocast_version_number() -> u32;
    pub fn isocast_version_string() -> *const c_char;
    pub fn isocast_scalar_size(type_: isocast_scalar_type) -> usize;

    pub fn isocast_volume_create(out: *mut *mut isocast_volume, desc: *const isocast_volume_desc) -> isocast_status;
    pub fn isocast_volume_retain(volume: *mut isocast_volume) -> *mut isocast_volume;
    pub fn isocast_volume_release(volume: *mut isocast_volume);
    pub fn isocast_volume_load_raw(out: *mut *mut isocast_volume, desc: *const isocast_raw_desc) -> isocast_status;
    pub fn isocast_volume_load_nrrd(out: *mut *mut isocast_volume, path: *const c_char) -> isocast_status;
    pub fn isocast_volume_load(
        out: *mut *mut isocast_volume,
        path: *const c_char,
        desc: *const isocast_load_desc,
    ) -> isocast_status;
    pub fn isocast_volume_generate(
        out: *mut *mut isocast_volume,
        desc: *const isocast_generator_desc,
    ) -> isocast_status;
    pub fn isocast_volume_get_info(volume: *const isocast_volume, out: *mut isocast_volume_info) -> isocast_status;
    pub fn isocast_volume_get_value(
        volume: *const isocast_volume,
        x: u32,
        y: u32,
        z: u32,
        out: *mut f64,
    ) -> isocast_status;

    pub fn isocast_index_build(
        out: *mut *mut isocast_index,
        volume: *mut isocast_volume,
        desc: *const isocast_index_desc,
    ) -> isocast_status;
    pub fn isocast_index_retain(index: *mut isocast_index) -> *mut isocast_index;
    pub fn isocast_index_release(index: *mut isocast_index);
    pub fn isocast_index_get_info(index: *const isocast_index, out: *mut isocast_index_info) -> isocast_status;
    pub fn isocast_index_intersect(
        index: *const isocast_index,
        desc: *const isocast_query_desc,
        rays: *const isocast_ray,
        hits: *mut isocast_ray_hit,
        count: usize,
    ) -> isocast_status;

    pub fn isocast_renderer_create(out: *mut *mut isocast_renderer, index: *mut isocast_index) -> isocast_status;
    pub fn isocast_renderer_retain(r: *mut isocast_renderer) -> *mut isocast_renderer;
    pub fn isocast_renderer_release(r: *mut isocast_renderer);
    pub fn isocast_renderer_set_int(r: *mut isocast_renderer, p: isocast_param, value: i32) -> isocast_status;
    pub fn isocast_renderer_set_float(r: *mut isocast_renderer, p: isocast_param, value: f32) -> isocast_status;
    pub fn isocast_renderer_set_double(r: *mut isocast_renderer, p: isocast_param, value: f64) -> isocast_status;
    pub fn isocast_renderer_set_vec3(
        r: *mut isocast_renderer,
        p: isocast_param,
        value: isocast_vec3f,
    ) -> isocast_status;
    pub fn isocast_renderer_get_int(r: *mut isocast_renderer, p: isocast_param, out: *mut i32) -> isocast_status;
    pub fn isocast_renderer_get_float(r: *mut isocast_renderer, p: isocast_param, out: *mut f32) -> isocast_status;
    pub fn isocast_renderer_get_double(r: *mut isocast_renderer, p: isocast_param, out: *mut f64) -> isocast_status;
    pub fn isocast_renderer_get_vec3(
        r: *mut isocast_renderer,
        p: isocast_param,
        out: *mut isocast_vec3f,
    ) -> isocast_status;
    pub fn isocast_renderer_set_vec3d(r: *mut isocast_renderer, p: isocast_param, value: *const f64) -> isocast_status;
    pub fn isocast_renderer_get_vec3d(r: *mut isocast_renderer, p: isocast_param, out: *mut f64) -> isocast_status;
    pub fn isocast_renderer_set_orbit(
        r: *mut isocast_renderer,
        phi_deg: f32,
        theta_deg: f32,
        zoom: f32,
    ) -> isocast_status;

    pub fn isocast_renderer_set_lights(
        r: *mut isocast_renderer,
        lights: *const isocast_light,
        count: u32,
        element_size: usize,
    ) -> isocast_status;
    pub fn isocast_renderer_set_isosurfaces(
        r: *mut isocast_renderer,
        surfaces: *const isocast_isosurface,
        count: u32,
        element_size: usize,
    ) -> isocast_status;
    pub fn isocast_renderer_set_clip_planes(r: *mut isocast_renderer, planes: *const f32, count: u32)
        -> isocast_status;
    pub fn isocast_renderer_get_plan(r: *mut isocast_renderer, out: *mut isocast_frame_plan) -> isocast_status;
    pub fn isocast_param_info(
        param: isocast_param,
        type_: *mut isocast_param_type,
        min: *mut f64,
        max: *mut f64,
    ) -> isocast_status;

    pub fn isocast_renderer_render(
        r: *mut isocast_renderer,
        fn_: isocast_frame_fn,
        user_data: *mut c_void,
        frame_id_out: *mut u64,
    ) -> isocast_status;
    pub fn isocast_renderer_wait(r: *mut isocast_renderer, frame_id: u64, timeout_ms: i32) -> isocast_status;
    pub fn isocast_renderer_cancel(r: *mut isocast_renderer, frame_id: u64) -> isocast_status;
    pub fn isocast_renderer_render_sync(
        r: *mut isocast_renderer,
        fn_: isocast_frame_fn,
        user_data: *mut c_void,
    ) -> isocast_status;

    pub fn isocast_channel_pixel_size(channel: isocast_channel) -> usize;
    pub fn isocast_renderer_read_channel(
        r: *mut isocast_renderer,
        channel: isocast_channel,
        dst: *mut c_void,
        dst_size: usize,
    ) -> isocast_status;
    pub fn isocast_renderer_write_png(r: *mut isocast_renderer, path: *const c_char) -> isocast_status;
    pub fn isocast_renderer_write_depth_png(r: *mut isocast_renderer, path: *const c_char) -> isocast_status;
    pub fn isocast_renderer_get_stats(r: *mut isocast_renderer, out: *mut isocast_frame_stats) -> isocast_status;
    pub fn isocast_renderer_get_thread_stats(
        r: *mut isocast_renderer,
        thread: u32,
        out: *mut isocast_thread_stats,
    ) -> isocast_status;
}
