//! Safe Rust bindings to libisocast, an isosurface ray tracer for 3D scalar
//! volumes.
//!
//! ```no_run
//! use isocast::{Generator, Index, Param, Renderer, Volume};
//! # fn main() -> isocast::Result<()> {
//! let volume = Volume::generate(Generator::MarschnerLobb, [64, 64, 64], 0)?;
//! let index = Index::build(&volume, 0, 0)?;          // 0, 0: the defaults
//! let mut r = Renderer::new(&index)?;
//! r.set_int(Param::ImageWidth, 512)?;
//! r.set_int(Param::ImageHeight, 512)?;
//! r.set_orbit(60.0, 30.0, 1.0)?;
//! r.render(|progress| { eprint!("\r{:3.0}%", 100.0 * progress); isocast::Flow::Continue })?;
//! r.write_png("out.png")?;
//! # Ok(()) }
//! ```
//!
//! Handles are reference counted by the library: `Clone` retains, `Drop`
//! releases, and a child keeps its parent alive (renderer -> index ->
//! volume), so they may be dropped in any order.  [`Volume`] and [`Index`] are
//! immutable and `Send + Sync`; [`Renderer`] is `Send` (the library
//! serialises calls on one renderer internally; clones share one renderer).
//!
//! Every fallible call returns [`Result`]; the [`Error`] carries the C status
//! code, its name and the library's message for the failure.
//!
//! The raw declarations are re-exported as [`sys`].
//!
//! A `Renderer` is `Send` but not `Sync`:
//! ```compile_fail
//! fn sync<T: Sync>() {}
//! sync::<isocast::Renderer>();
//! ```
use std::any::Any;
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::fmt;
use std::mem::size_of;
use std::panic::{self, AssertUnwindSafe};
use std::path::Path;
use std::ptr::{self, NonNull};
use std::sync::Arc;

pub use isocast_sys as sys;

mod formats;
pub use formats::{FileFormat, FileInfo, LoadOptions, VolumeFlags};

// ===================================================================== errors ==

/// A failed call: the C status code, its name (`"ISOCAST_ERR_IO"`) and the
/// library's message for it (read on the failing thread right after the call).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Error {
    pub code: i32,
    pub name: String,
    pub message: String,
}

/// The kind of an [`Error`], from its code.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum ErrorKind {
    InvalidArgument,
    OutOfMemory,
    InvalidOperation,
    Unsupported,
    Io,
    Cancelled,
    Timeout,
    AbiMismatch,
    Format,
    Internal,
    /// A code this crate does not know (a newer library).
    Other,
}

impl Error {
    pub fn kind(&self) -> ErrorKind {
        match self.code {
            sys::ISOCAST_ERR_INVALID_ARGUMENT => ErrorKind::InvalidArgument,
            sys::ISOCAST_ERR_OUT_OF_MEMORY => ErrorKind::OutOfMemory,
            sys::ISOCAST_ERR_INVALID_OPERATION => ErrorKind::InvalidOperation,
            sys::ISOCAST_ERR_UNSUPPORTED => ErrorKind::Unsupported,
            sys::ISOCAST_ERR_IO => ErrorKind::Io,
            sys::ISOCAST_ERR_CANCELLED => ErrorKind::Cancelled,
            sys::ISOCAST_ERR_TIMEOUT => ErrorKind::Timeout,
            sys::ISOCAST_ERR_ABI_MISMATCH => ErrorKind::AbiMismatch,
            sys::ISOCAST_ERR_FORMAT => ErrorKind::Format,
            sys::ISOCAST_ERR_INTERNAL => ErrorKind::Internal,
            _ => ErrorKind::Other,
        }
    }

    /// True for [`ErrorKind::Cancelled`]: the frame was cancelled.
    pub fn is_cancelled(&self) -> bool {
        self.kind() == ErrorKind::Cancelled
    }

    /// An error detected on the Rust side, before calling the library.
    fn local(code: i32, message: impl Into<String>) -> Error {
        Error { code, name: status_name(code).to_string(), message: message.into() }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.message.is_empty() {
            f.write_str(&self.name)
        } else {
            write!(f, "{}: {}", self.name, self.message)
        }
    }
}

impl std::error::Error for Error {}

pub type Result<T> = std::result::Result<T, Error>;

fn owned(p: *const c_char) -> String {
    if p.is_null() {
        return String::new();
    }
    unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
}

/// Turns a status into a Result, reading the thread's message at once (it is
/// only valid until the next failing call on this thread).
fn check(code: sys::isocast_status) -> Result<()> {
    if code >= 0 {
        return Ok(());
    }
    Err(Error {
        code,
        name: owned(unsafe { sys::isocast_status_name(code) }),
        message: owned(unsafe { sys::isocast_last_error_message() }),
    })
}

/// The static name of a status code, e.g. `"ISOCAST_ERR_IO"`.
pub fn status_name(code: i32) -> &'static str {
    // Static strings, never freed (the header's contract).
    let p = unsafe { sys::isocast_status_name(code) };
    if p.is_null() {
        return "";
    }
    unsafe { CStr::from_ptr(p) }.to_str().unwrap_or("")
}

/// The detail of the last failure on the calling thread, `""` if none.
/// (Every [`Error`] already carries it; this is for completeness.)
pub fn last_error_message() -> String {
    owned(unsafe { sys::isocast_last_error_message() })
}

/// The runtime library version, `MAJOR * 10000 + MINOR * 100 + PATCH`.
pub fn version_number() -> u32 {
    unsafe { sys::isocast_version_number() }
}

/// The runtime library version as text, e.g. `"0.1.0"`.
pub fn version_string() -> &'static str {
    let p = unsafe { sys::isocast_version_string() };
    if p.is_null() {
        return "";
    }
    unsafe { CStr::from_ptr(p) }.to_str().unwrap_or("")
}

fn c_path(path: &Path) -> Result<CString> {
    #[cfg(unix)]
    let bytes = {
        use std::os::unix::ffi::OsStrExt;
        path.as_os_str().as_bytes().to_vec()
    };
    #[cfg(not(unix))]
    let bytes = path
        .to_str()
        .ok_or_else(|| Error::local(sys::ISOCAST_ERR_INVALID_ARGUMENT, "path is not valid Unicode"))?
        .as_bytes()
        .to_vec();
    CString::new(bytes).map_err(|_| {
        Error::local(sys::ISOCAST_ERR_INVALID_ARGUMENT, format!("path {} contains a NUL byte", path.display()))
    })
}

fn to_i32(v: u32, what: &str) -> Result<i32> {
    i32::try_from(v).map_err(|_| Error::local(sys::ISOCAST_ERR_INVALID_ARGUMENT, format!("{what} {v} is out of range")))
}

fn vec3(v: [f32; 3]) -> sys::isocast_vec3f {
    sys::isocast_vec3f { x: v[0], y: v[1], z: v[2] }
}

fn arr3(v: sys::isocast_vec3f) -> [f32; 3] {
    [v.x, v.y, v.z]
}

fn none_if_nan(v: f64) -> Option<f64> {
    if v.is_nan() {
        None
    } else {
        Some(v)
    }
}

// ====================================================================== enums ==

/// C enums cross as integers; each Rust enum lists the values this crate knows,
/// with `raw()` and `from_raw()` (None for a value from a newer library).
macro_rules! c_enum {
    ($(#[$m:meta])* pub enum $name:ident { $($(#[$vm:meta])* $v:ident = $c:path),* $(,)? }) => {
        $(#[$m])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        #[repr(i32)]
        #[non_exhaustive]
        pub enum $name { $($(#[$vm])* $v = $c),* }
        impl $name {
            /// Every value this crate knows, in declaration order.
            pub const ALL: &'static [$name] = &[$($name::$v),*];
            /// The C value.
            pub fn raw(self) -> i32 { self as i32 }
            /// The value for a C integer; None if this crate does not know it.
            pub fn from_raw(v: i32) -> Option<Self> {
                $(if v == $c { return Some($name::$v); })*
                None
            }
        }
    };
}

c_enum! {
    /// `isocast_scalar_type`: the type of the samples.
    pub enum ScalarType {
        U8 = sys::ISOCAST_SCALAR_U8, U16 = sys::ISOCAST_SCALAR_U16, I16 = sys::ISOCAST_SCALAR_I16,
        F32 = sys::ISOCAST_SCALAR_F32, F64 = sys::ISOCAST_SCALAR_F64,
    }
}

impl ScalarType {
    /// Bytes per sample (`isocast_scalar_size`).
    pub fn size(self) -> usize {
        unsafe { sys::isocast_scalar_size(self.raw()) }
    }
}

c_enum! {
    /// `isocast_endian`: the byte order of a raw file.
    pub enum Endian {
        Native = sys::ISOCAST_ENDIAN_NATIVE, Little = sys::ISOCAST_ENDIAN_LITTLE, Big = sys::ISOCAST_ENDIAN_BIG,
    }
}

c_enum! {
    /// `isocast_generator`: the built-in procedural volumes.
    pub enum Generator {
        /// fM = 6, alpha = 0.25 on [-1,1]^3; iso 0.5.
        MarschnerLobb = sys::ISOCAST_GEN_MARSCHNER_LOBB,
        /// R - |p - c| in voxels; iso 0.
        Sphere = sys::ISOCAST_GEN_SPHERE,
        /// r - distance to the core circle; iso 0.
        Torus = sys::ISOCAST_GEN_TORUS,
        /// 1 - |p - c| / R: each isovalue a sphere.
        NestedSpheres = sys::ISOCAST_GEN_NESTED_SPHERES,
        /// Mixing layer: a noise-displaced plane, 8-bit; uses the seed.
        Turbulence = sys::ISOCAST_GEN_TURBULENCE,
        /// A CT-like head, 16-bit: skin at 500, bone at 1500; uses the seed.
        HeadPhantom = sys::ISOCAST_GEN_HEAD_PHANTOM,
    }
}

c_enum! {
    /// `isocast_param`: the renderer's parameters, each with one type (see the header).
    pub enum Param {
        /// float or double.
        Isovalue = sys::ISOCAST_PARAM_ISOVALUE,
        /// int, 1..16384.
        ImageWidth = sys::ISOCAST_PARAM_IMAGE_WIDTH,
        /// int, 1..16384.
        ImageHeight = sys::ISOCAST_PARAM_IMAGE_HEIGHT,
        /// int, 0 = online CPUs.
        NumThreads = sys::ISOCAST_PARAM_NUM_THREADS,
        /// int, [`RenderMode`].
        RenderMode = sys::ISOCAST_PARAM_RENDER_MODE,
        /// int, bitmask of [`Channel::bit`].
        Channels = sys::ISOCAST_PARAM_CHANNELS,
        /// int, 8 or 16; 0 = the mode's default.
        TileSize = sys::ISOCAST_PARAM_TILE_SIZE,
        /// int, 1..1024.
        HybridK = sys::ISOCAST_PARAM_HYBRID_K,
        /// int, 1, 2 or 4.
        HybridPacket = sys::ISOCAST_PARAM_HYBRID_PACKET,
        /// int, 0 off, 1 auto.
        HybridAdaptive = sys::ISOCAST_PARAM_HYBRID_ADAPTIVE,
        /// int, [`Curve`].
        TileCurve = sys::ISOCAST_PARAM_TILE_CURVE,
        /// int, [`Schedule`].
        Schedule = sys::ISOCAST_PARAM_SCHEDULE,
        /// vec3, world.
        CameraEye = sys::ISOCAST_PARAM_CAMERA_EYE,
        /// vec3, world.
        CameraTarget = sys::ISOCAST_PARAM_CAMERA_TARGET,
        /// vec3, world.
        CameraUp = sys::ISOCAST_PARAM_CAMERA_UP,
        /// float, degrees, (0, 180).
        CameraFovy = sys::ISOCAST_PARAM_CAMERA_FOVY,
        /// int, [`Projection`].
        CameraProjection = sys::ISOCAST_PARAM_CAMERA_PROJECTION,
        /// float, > 0.
        CameraOrthoHeight = sys::ISOCAST_PARAM_CAMERA_ORTHO_HEIGHT,
        /// int, [`NormalMethod`].
        NormalMethod = sys::ISOCAST_PARAM_NORMAL_METHOD,
        /// vec3, linear 0..1.
        SurfaceColor = sys::ISOCAST_PARAM_SURFACE_COLOR,
        /// vec3, 0..1.
        BackgroundColor = sys::ISOCAST_PARAM_BACKGROUND_COLOR,
        /// float, 0..1.
        Ambient = sys::ISOCAST_PARAM_AMBIENT,
        /// int, [`Accuracy`]: sets IntersectMethod and IntersectSteps.
        Accuracy = sys::ISOCAST_PARAM_ACCURACY,
        /// int, [`IntersectMethod`].
        IntersectMethod = sys::ISOCAST_PARAM_INTERSECT_METHOD,
        /// int, 0..64.
        IntersectSteps = sys::ISOCAST_PARAM_INTERSECT_STEPS,
        /// int, [`Precision`].
        Precision = sys::ISOCAST_PARAM_PRECISION,
        /// float, Blinn-Phong strength, 0 = off.
        Specular = sys::ISOCAST_PARAM_SPECULAR,
        /// float, the specular exponent, default 32.
        Shininess = sys::ISOCAST_PARAM_SHININESS,
        /// int, 0 = off, else 1..256 ambient-occlusion rays per hit.
        AoSamples = sys::ISOCAST_PARAM_AO_SAMPLES,
        /// float, world length of the AO rays (> 0).
        AoRadius = sys::ISOCAST_PARAM_AO_RADIUS,
        /// int, seed of the stratified AO rays.
        AoSeed = sys::ISOCAST_PARAM_AO_SEED,
        /// int, 1..16: translucent layers composited front to back, default 4.
        MaxLayers = sys::ISOCAST_PARAM_MAX_LAYERS,
        /// int, 1 = clip to ClipBoxMin..ClipBoxMax.
        ClipBox = sys::ISOCAST_PARAM_CLIP_BOX,
        /// vec3, world.
        ClipBoxMin = sys::ISOCAST_PARAM_CLIP_BOX_MIN,
        /// vec3, world.
        ClipBoxMax = sys::ISOCAST_PARAM_CLIP_BOX_MAX,
        /// int, 1 (default) = show the cut face of the solid where a clip cuts it.
        ClipCap = sys::ISOCAST_PARAM_CLIP_CAP,
        /// float, world distance where depth cueing starts; off unless FogEnd > FogStart.
        FogStart = sys::ISOCAST_PARAM_FOG_START,
        /// float, world distance of full fog.
        FogEnd = sys::ISOCAST_PARAM_FOG_END,
        /// vec3, 0..1.
        FogColor = sys::ISOCAST_PARAM_FOG_COLOR,
        /// vec3: the bottom colour of the background gradient.
        BackgroundBottom = sys::ISOCAST_PARAM_BACKGROUND_BOTTOM,
        /// int, 0 (default) or 1: an opaque gradient behind the surfaces.
        BackgroundGradient = sys::ISOCAST_PARAM_BACKGROUND_GRADIENT,
    }
}

c_enum! {
    /// `isocast_render_mode`.
    pub enum RenderMode { Standard = sys::ISOCAST_MODE_STANDARD, Hybrid = sys::ISOCAST_MODE_HYBRID }
}

c_enum! {
    /// `isocast_schedule`: how the hybrid Phase II work is shared by threads.
    pub enum Schedule {
        Groups = sys::ISOCAST_SCHEDULE_GROUPS, Static = sys::ISOCAST_SCHEDULE_STATIC,
        Dynamic = sys::ISOCAST_SCHEDULE_DYNAMIC,
    }
}

c_enum! {
    /// `isocast_curve`: the order of the hybrid Phase II tiles.
    pub enum Curve { Morton = sys::ISOCAST_CURVE_MORTON, Hilbert = sys::ISOCAST_CURVE_HILBERT }
}

c_enum! {
    /// `isocast_projection`.
    pub enum Projection {
        Perspective = sys::ISOCAST_PROJECTION_PERSPECTIVE, Orthographic = sys::ISOCAST_PROJECTION_ORTHOGRAPHIC,
    }
}

c_enum! {
    /// `isocast_normal_method`.
    pub enum NormalMethod {
        Central = sys::ISOCAST_NORMAL_CENTRAL, Forward = sys::ISOCAST_NORMAL_FORWARD,
        Analytic = sys::ISOCAST_NORMAL_ANALYTIC, InterpCd = sys::ISOCAST_NORMAL_INTERP_CD,
    }
}

c_enum! {
    /// `isocast_accuracy`: named accuracy levels.
    pub enum Accuracy {
        Fast = sys::ISOCAST_ACCURACY_FAST, Balanced = sys::ISOCAST_ACCURACY_BALANCED,
        Exact = sys::ISOCAST_ACCURACY_EXACT,
    }
}

c_enum! {
    /// `isocast_intersect_method`.
    pub enum IntersectMethod {
        Linear = sys::ISOCAST_INTERSECT_LINEAR, Neubauer = sys::ISOCAST_INTERSECT_NEUBAUER,
        Marmitt = sys::ISOCAST_INTERSECT_MARMITT,
    }
}

c_enum! {
    /// `isocast_precision`.
    pub enum Precision { Float = sys::ISOCAST_PRECISION_FLOAT, Double = sys::ISOCAST_PRECISION_DOUBLE }
}

c_enum! {
    /// `isocast_channel`: the per-pixel outputs of a frame.
    pub enum Channel {
        /// RGBA8.
        Color = sys::ISOCAST_CHANNEL_COLOR,
        /// f32 ray distance, +inf: no hit.
        Depth = sys::ISOCAST_CHANNEL_DEPTH,
        /// 3 x f32 unit normal facing the eye, 0: no hit.
        Normal = sys::ISOCAST_CHANNEL_NORMAL,
        /// u32 linear cell index, u32::MAX: no hit.
        Cell = sys::ISOCAST_CHANNEL_CELL,
        /// 3 x f32 world position of the hit, 0: no hit.
        Position = sys::ISOCAST_CHANNEL_POSITION,
        /// i32 index of the isosurface hit first, -1: no hit.
        SurfaceId = sys::ISOCAST_CHANNEL_SURFACE_ID,
        /// u8, 1 where a surface was hit, else 0.
        HitMask = sys::ISOCAST_CHANNEL_HIT_MASK,
    }
}

impl Channel {
    /// The channel's bit in [`Param::Channels`] (`ISOCAST_CHANNEL_BIT`).
    pub fn bit(self) -> i32 {
        sys::ISOCAST_CHANNEL_BIT(self.raw())
    }
    /// Bytes per pixel (`isocast_channel_pixel_size`).
    pub fn pixel_size(self) -> usize {
        unsafe { sys::isocast_channel_pixel_size(self.raw()) }
    }
}

c_enum! {
    /// `isocast_light_type`: what a [`Light`]'s `vector` means.
    pub enum LightType {
        /// From the eye, along each ray (`vector` unused).
        Headlight = sys::ISOCAST_LIGHT_HEADLIGHT,
        /// `vector`: the direction the light travels.
        Directional = sys::ISOCAST_LIGHT_DIRECTIONAL,
        /// `vector`: the light's world position.
        Point = sys::ISOCAST_LIGHT_POINT,
    }
}

c_enum! {
    /// `isocast_stage`: one bit of [`FramePlan::stages`].
    pub enum Stage {
        /// Primary rays.
        Trace = sys::ISOCAST_STAGE_TRACE,
        /// The several-isovalue traversal.
        MultiIso = sys::ISOCAST_STAGE_MULTI_ISO,
        /// Translucent layers composited.
        Layers = sys::ISOCAST_STAGE_LAYERS,
        /// Clip planes or box.
        Clip = sys::ISOCAST_STAGE_CLIP,
        /// Capped cut faces.
        Cap = sys::ISOCAST_STAGE_CAP,
        /// Normals at hits.
        Normals = sys::ISOCAST_STAGE_NORMALS,
        /// Colour shading.
        Shade = sys::ISOCAST_STAGE_SHADE,
        /// Lights other than the one headlight.
        Lights = sys::ISOCAST_STAGE_LIGHTS,
        Specular = sys::ISOCAST_STAGE_SPECULAR,
        /// Shadow rays.
        Shadows = sys::ISOCAST_STAGE_SHADOWS,
        /// Ambient-occlusion rays.
        Ao = sys::ISOCAST_STAGE_AO,
        Fog = sys::ISOCAST_STAGE_FOG,
        /// Background gradient.
        Gradient = sys::ISOCAST_STAGE_GRADIENT,
    }
}

impl Stage {
    /// The stage's bit in [`FramePlan::stages`].
    pub fn bit(self) -> u32 {
        self.raw() as u32
    }
}

// ====================================================================== scene ==

/// One light of [`Renderer::set_lights`] (`isocast_light`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Light {
    pub kind: LightType,
    /// The direction the light travels ([`LightType::Directional`], need not
    /// be unit) or its world position ([`LightType::Point`]).
    pub vector: [f32; 3],
    /// Linear RGB intensity, each >= 0.
    pub color: [f32; 3],
    /// Hard shadows traced through the index.
    pub cast_shadows: bool,
}

impl Light {
    /// White light from the eye along each ray.
    pub fn headlight() -> Light {
        Light { kind: LightType::Headlight, vector: [0.0; 3], color: [1.0; 3], cast_shadows: false }
    }
    /// White light at infinity travelling along `direction`.
    pub fn directional(direction: [f32; 3]) -> Light {
        Light { kind: LightType::Directional, vector: direction, ..Light::headlight() }
    }
    /// White light at a world position.
    pub fn point(position: [f32; 3]) -> Light {
        Light { kind: LightType::Point, vector: position, ..Light::headlight() }
    }
    pub fn color(mut self, color: [f32; 3]) -> Light {
        self.color = color;
        self
    }
    pub fn shadows(mut self, cast_shadows: bool) -> Light {
        self.cast_shadows = cast_shadows;
        self
    }
    fn raw(&self) -> sys::isocast_light {
        sys::isocast_light {
            type_: self.kind.raw(),
            vector: vec3(self.vector),
            color: vec3(self.color),
            cast_shadows: self.cast_shadows as u32,
        }
    }
}

impl Default for Light {
    fn default() -> Light {
        Light::headlight()
    }
}

/// One isosurface of [`Renderer::set_isosurfaces`] (`isocast_isosurface`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IsoSurface {
    pub value: f64,
    /// 0..1.
    pub color: [f32; 3],
    /// (0, 1]: below 1 the surfaces behind show through ([`Param::MaxLayers`]).
    pub opacity: f32,
}

impl IsoSurface {
    /// [`Param::SurfaceColor`]'s default colour.
    pub const DEFAULT_COLOR: [f32; 3] = [0.9, 0.85, 0.75];

    /// An opaque isosurface of the default colour.
    pub fn new(value: f64) -> IsoSurface {
        IsoSurface { value, color: IsoSurface::DEFAULT_COLOR, opacity: 1.0 }
    }
    pub fn color(mut self, color: [f32; 3]) -> IsoSurface {
        self.color = color;
        self
    }
    pub fn opacity(mut self, opacity: f32) -> IsoSurface {
        self.opacity = opacity;
        self
    }
    fn raw(&self) -> sys::isocast_isosurface {
        sys::isocast_isosurface { value: self.value, color: vec3(self.color), opacity: self.opacity }
    }
}

/// What a frame with the staged settings will run (`isocast_frame_plan`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FramePlan {
    /// Bitmask of [`Stage::bit`]s (bits unknown to this crate included).
    pub stages: u32,
    pub num_isosurfaces: u32,
    pub num_lights: u32,
    pub num_shadow_lights: u32,
    pub ao_samples: u32,
    pub num_clip_planes: u32,
    pub max_layers: u32,
    /// Shadow + AO rays per shaded hit (at most).
    pub secondary_rays_per_hit: u32,
}

impl FramePlan {
    /// True if the plan runs `stage`.
    pub fn has(&self, stage: Stage) -> bool {
        self.stages & stage.bit() != 0
    }
    /// The stages this crate knows that the plan runs, lowest bit first.
    pub fn stage_list(&self) -> Vec<Stage> {
        Stage::ALL.iter().copied().filter(|&s| self.has(s)).collect()
    }
}

fn count_u32(n: usize, what: &str) -> Result<u32> {
    u32::try_from(n).map_err(|_| Error::local(sys::ISOCAST_ERR_INVALID_ARGUMENT, format!("{n} {what}: too many")))
}

// ===================================================================== volume ==

mod sealed {
    pub trait Sealed {}
}

/// The sample types a volume can hold.
pub trait Scalar: sealed::Sealed + Copy + Send + Sync + 'static {
    const TYPE: ScalarType;
}
macro_rules! scalar {
    ($($t:ty => $v:ident),*) => {$(
        impl sealed::Sealed for $t {}
        impl Scalar for $t { const TYPE: ScalarType = ScalarType::$v; }
    )*};
}
scalar!(u8 => U8, u16 => U16, i16 => I16, f32 => F32, f64 => F64);

/// The sample grid of a volume: sample (i,j,k) sits at origin + (i,j,k) * spacing.
/// `From<[u32; 3]>` gives spacing 1 and origin 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    /// Samples along x, y, z; each >= 1.  Samples are x-fastest.
    pub dims: [u32; 3],
    pub spacing: [f32; 3],
    pub origin: [f32; 3],
}

impl Grid {
    pub fn new(dims: [u32; 3]) -> Grid {
        Grid { dims, spacing: [1.0; 3], origin: [0.0; 3] }
    }
    pub fn spacing(mut self, spacing: [f32; 3]) -> Grid {
        self.spacing = spacing;
        self
    }
    pub fn origin(mut self, origin: [f32; 3]) -> Grid {
        self.origin = origin;
        self
    }
    /// The number of samples, `dims[0] * dims[1] * dims[2]`.
    pub fn len(&self) -> u64 {
        self.dims.iter().map(|&d| d as u64).product()
    }
    /// True when a dimension is 0.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

impl From<[u32; 3]> for Grid {
    fn from(dims: [u32; 3]) -> Grid {
        Grid::new(dims)
    }
}

/// Options of [`Volume::generate_with`] (`isocast_generator_desc`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeneratorDesc {
    pub generator: Generator,
    /// Samples per axis; 0 => 64.
    pub dims: [u32; 3],
    /// None: the generator's natural type (F32, or U8 for Turbulence).
    pub scalar_type: Option<ScalarType>,
    /// Used by Turbulence.
    pub seed: u64,
    /// Generator-specific, 0 => default (see the README's generator table).
    pub params: [f64; 4],
    /// 0 => all CPUs.
    pub num_threads: u32,
}

impl GeneratorDesc {
    pub fn new(generator: Generator, dims: [u32; 3]) -> GeneratorDesc {
        GeneratorDesc { generator, dims, scalar_type: None, seed: 0, params: [0.0; 4], num_threads: 0 }
    }
}

/// The layout of a headerless sample file for [`Volume::load_raw`] (`isocast_raw_desc`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RawDesc {
    pub dims: [u32; 3],
    pub scalar_type: ScalarType,
    pub endian: Endian,
    /// Bytes skipped at the start of the file.
    pub header_offset: u64,
    pub spacing: [f32; 3],
    pub origin: [f32; 3],
}

impl RawDesc {
    pub fn new(dims: [u32; 3], scalar_type: ScalarType) -> RawDesc {
        RawDesc { dims, scalar_type, endian: Endian::Native, header_offset: 0, spacing: [1.0; 3], origin: [0.0; 3] }
    }
}

/// What [`Volume::info`] reports (`isocast_volume_info`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VolumeInfo {
    pub dims: [u32; 3],
    /// None only for a type this crate does not know (a newer library).
    pub scalar_type: Option<ScalarType>,
    pub spacing: [f32; 3],
    pub origin: [f32; 3],
    /// Over the finite samples; NaN if there are none.
    pub value_min: f64,
    pub value_max: f64,
    /// Set by the generators.
    pub suggested_isovalue: Option<f64>,
    /// Memory held for the samples.
    pub sample_bytes: u64,
    /// True when the samples are read in place from memory the caller gave.
    pub borrowed: bool,
    /// NaN/Inf samples (saturating).
    pub nonfinite_count: u32,
}

/// An immutable volume of scalar samples.  `Clone` adds a reference.
pub struct Volume(NonNull<sys::isocast_volume>);

// The C contract: volumes are immutable after creation and may be used from
// any number of threads; retain/release are thread-safe.
unsafe impl Send for Volume {}
unsafe impl Sync for Volume {}

/// Calls drop on the owner of borrowed samples: the `release_fn` of a volume
/// made by [`Volume::from_vec`] and friends.  May run on any thread.
unsafe extern "C" fn release_owner<O>(user_data: *mut c_void, _data: *const c_void) {
    let owner = user_data as *mut O;
    // A panic must not unwind into C; a panicking drop leaks what it leaked.
    let _ = panic::catch_unwind(AssertUnwindSafe(|| drop(Box::from_raw(owner))));
}

impl Volume {
    fn from_out(st: sys::isocast_status, out: *mut sys::isocast_volume) -> Result<Volume> {
        check(st)?;
        Ok(Volume(NonNull::new(out).expect("isocast returned OK and a NULL volume")))
    }

    fn desc(grid: &Grid, ty: ScalarType, data: *const c_void, bytes: usize) -> sys::isocast_volume_desc {
        sys::isocast_volume_desc {
            size: size_of::<sys::isocast_volume_desc>(),
            dims: grid.dims,
            type_: ty.raw(),
            spacing: vec3(grid.spacing),
            origin: vec3(grid.origin),
            data,
            data_size: bytes,
            release_fn: None,
            release_user_data: ptr::null_mut(),
            reserved: [0; 4],
        }
    }

    fn create(desc: &sys::isocast_volume_desc) -> Result<Volume> {
        let mut out = ptr::null_mut();
        let st = unsafe { sys::isocast_volume_create(&mut out, desc) };
        Volume::from_out(st, out)
    }

    /// Copies the samples (x fastest) into the library's own layout.
    pub fn from_slice<T: Scalar>(data: &[T], grid: impl Into<Grid>) -> Result<Volume> {
        let grid = grid.into();
        Volume::create(&Volume::desc(&grid, T::TYPE, data.as_ptr().cast(), std::mem::size_of_val(data)))
    }

    /// Takes the samples without copying: the library reads them in place and
    /// drops the Vec after the last reference to the volume is gone.
    pub fn from_vec<T: Scalar>(data: Vec<T>, grid: impl Into<Grid>) -> Result<Volume> {
        Volume::borrow_owner(data, grid.into())
    }

    /// Like [`Volume::from_vec`], for a boxed slice.
    pub fn from_boxed<T: Scalar>(data: Box<[T]>, grid: impl Into<Grid>) -> Result<Volume> {
        Volume::borrow_owner(data, grid.into())
    }

    /// Like [`Volume::from_vec`], sharing the samples: the volume holds one
    /// reference to the Arc until it is released.
    pub fn from_arc<T: Scalar>(data: Arc<[T]>, grid: impl Into<Grid>) -> Result<Volume> {
        Volume::borrow_owner(data, grid.into())
    }

    /// `O` owns the samples and hands out the same, unchanging slice for as
    /// long as it lives (true of Vec, Box<[T]> and Arc<[T]>, the only callers).
    fn borrow_owner<T: Scalar, O: std::ops::Deref<Target = [T]> + Send + 'static>(
        owner: O,
        grid: Grid,
    ) -> Result<Volume> {
        let owner = Box::new(owner); // a stable address for the owner; the samples do not move
        let (data, bytes) = (owner.as_ptr(), std::mem::size_of_val(&**owner));
        let user_data = Box::into_raw(owner);
        let mut desc = Volume::desc(&grid, T::TYPE, data.cast(), bytes);
        desc.release_fn = Some(release_owner::<O>);
        desc.release_user_data = user_data.cast();
        Volume::create(&desc).inspect_err(|_| {
            // On failure the library does not call release_fn: the data is still ours.
            drop(unsafe { Box::from_raw(user_data) });
        })
    }

    /// A built-in procedural volume of the generator's natural type.
    pub fn generate(generator: Generator, dims: [u32; 3], seed: u64) -> Result<Volume> {
        let mut desc = GeneratorDesc::new(generator, dims);
        desc.seed = seed;
        Volume::generate_with(&desc)
    }

    /// A built-in procedural volume with every option.
    pub fn generate_with(desc: &GeneratorDesc) -> Result<Volume> {
        let d = sys::isocast_generator_desc {
            size: size_of::<sys::isocast_generator_desc>(),
            generator: desc.generator.raw(),
            dims: desc.dims,
            type_: desc.scalar_type.map_or(0, ScalarType::raw),
            seed: desc.seed,
            params: desc.params,
            num_threads: desc.num_threads,
            reserved32: 0,
            reserved: [0; 3],
        };
        let mut out = ptr::null_mut();
        let st = unsafe { sys::isocast_volume_generate(&mut out, &d) };
        Volume::from_out(st, out)
    }

    /// Reads a headerless file of samples, x fastest.
    pub fn load_raw(path: impl AsRef<Path>, desc: &RawDesc) -> Result<Volume> {
        let path = c_path(path.as_ref())?;
        let d = sys::isocast_raw_desc {
            size: size_of::<sys::isocast_raw_desc>(),
            path: path.as_ptr(),
            dims: desc.dims,
            type_: desc.scalar_type.raw(),
            endian: desc.endian.raw(),
            header_offset: desc.header_offset,
            spacing: vec3(desc.spacing),
            origin: vec3(desc.origin),
            reserved: [0; 4],
        };
        let mut out = ptr::null_mut();
        let st = unsafe { sys::isocast_volume_load_raw(&mut out, &d) };
        Volume::from_out(st, out)
    }

    /// Reads a NRRD file (attached `.nrrd` or detached `.nhdr` header).
    pub fn load_nrrd(path: impl AsRef<Path>) -> Result<Volume> {
        let path = c_path(path.as_ref())?;
        let mut out = ptr::null_mut();
        let st = unsafe { sys::isocast_volume_load_nrrd(&mut out, path.as_ptr()) };
        Volume::from_out(st, out)
    }

    pub fn info(&self) -> VolumeInfo {
        let mut i: sys::isocast_volume_info = unsafe { std::mem::zeroed() };
        i.size = size_of::<sys::isocast_volume_info>();
        // Fails only for NULL or a bad size field, neither possible here.
        check(unsafe { sys::isocast_volume_get_info(self.0.as_ptr(), &mut i) }).expect("isocast_volume_get_info");
        VolumeInfo {
            dims: i.dims,
            scalar_type: ScalarType::from_raw(i.type_),
            spacing: arr3(i.spacing),
            origin: arr3(i.origin),
            value_min: i.value_min,
            value_max: i.value_max,
            suggested_isovalue: none_if_nan(i.suggested_isovalue),
            sample_bytes: i.sample_bytes,
            borrowed: i.borrowed != 0,
            nonfinite_count: i.nonfinite_count,
        }
    }

    /// Sample (x, y, z) as a double.
    pub fn value(&self, x: u32, y: u32, z: u32) -> Result<f64> {
        let mut v = 0.0;
        check(unsafe { sys::isocast_volume_get_value(self.0.as_ptr(), x, y, z, &mut v) })?;
        Ok(v)
    }

    /// The raw handle, still owned by `self`.
    pub fn as_ptr(&self) -> *mut sys::isocast_volume {
        self.0.as_ptr()
    }

    /// Takes over one reference to a raw handle.
    ///
    /// # Safety
    /// `ptr` must be a live volume handle whose reference the caller owns.
    pub unsafe fn from_raw(ptr: NonNull<sys::isocast_volume>) -> Volume {
        Volume(ptr)
    }
}

impl Clone for Volume {
    fn clone(&self) -> Volume {
        let p = unsafe { sys::isocast_volume_retain(self.0.as_ptr()) };
        Volume(NonNull::new(p).expect("isocast_volume_retain returned NULL"))
    }
}

impl Drop for Volume {
    fn drop(&mut self) {
        unsafe { sys::isocast_volume_release(self.0.as_ptr()) }
    }
}

impl fmt::Debug for Volume {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let i = self.info();
        f.debug_struct("Volume").field("ptr", &self.0).field("dims", &i.dims).field("type", &i.scalar_type).finish()
    }
}

// ====================================================================== index ==

/// What [`Index::info`] reports (`isocast_index_info`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IndexInfo {
    pub block_size: u32,
    pub blocks: [u32; 3],
    pub num_blocks: u64,
    /// Interior BONO nodes (the blocks are its leaves).
    pub num_bono_nodes: u64,
    pub bono_depth: u32,
    /// The index's own memory, samples excluded.
    pub index_bytes: u64,
    pub sample_bytes: u64,
    /// Wall time of the build.
    pub build_ms: f64,
}

/// The immutable acceleration structure over a volume; keeps the volume alive
/// and serves every isovalue.  `Clone` adds a reference.
pub struct Index(NonNull<sys::isocast_index>);

// The C contract: immutable once built; any number of threads and renderers.
unsafe impl Send for Index {}
unsafe impl Sync for Index {}

impl Index {
    /// Builds the index: `block_size` cells per block edge (4 or 8; 0 => 4),
    /// on `num_threads` threads (0 => all CPUs).
    pub fn build(volume: &Volume, block_size: u32, num_threads: u32) -> Result<Index> {
        let desc = sys::isocast_index_desc {
            size: size_of::<sys::isocast_index_desc>(),
            block_size,
            num_threads,
            reserved: [0; 4],
        };
        let mut out = ptr::null_mut();
        check(unsafe { sys::isocast_index_build(&mut out, volume.0.as_ptr(), &desc) })?;
        Ok(Index(NonNull::new(out).expect("isocast returned OK and a NULL index")))
    }

    /// [`Index::build`] with the defaults.
    pub fn new(volume: &Volume) -> Result<Index> {
        Index::build(volume, 0, 0)
    }

    pub fn info(&self) -> IndexInfo {
        let mut i: sys::isocast_index_info = unsafe { std::mem::zeroed() };
        i.size = size_of::<sys::isocast_index_info>();
        check(unsafe { sys::isocast_index_get_info(self.0.as_ptr(), &mut i) }).expect("isocast_index_get_info");
        IndexInfo {
            block_size: i.block_size,
            blocks: i.blocks,
            num_blocks: i.num_blocks,
            num_bono_nodes: i.num_bono_nodes,
            bono_depth: i.bono_depth,
            index_bytes: i.index_bytes,
            sample_bytes: i.sample_bytes,
            build_ms: i.build_ms,
        }
    }

    /// The raw handle, still owned by `self`.
    pub fn as_ptr(&self) -> *mut sys::isocast_index {
        self.0.as_ptr()
    }

    /// Takes over one reference to a raw handle.
    ///
    /// # Safety
    /// `ptr` must be a live index handle whose reference the caller owns.
    pub unsafe fn from_raw(ptr: NonNull<sys::isocast_index>) -> Index {
        Index(ptr)
    }
}

impl Clone for Index {
    fn clone(&self) -> Index {
        let p = unsafe { sys::isocast_index_retain(self.0.as_ptr()) };
        Index(NonNull::new(p).expect("isocast_index_retain returned NULL"))
    }
}

impl Drop for Index {
    fn drop(&mut self) {
        unsafe { sys::isocast_index_release(self.0.as_ptr()) }
    }
}

impl fmt::Debug for Index {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let i = self.info();
        f.debug_struct("Index")
            .field("ptr", &self.0)
            .field("block_size", &i.block_size)
            .field("blocks", &i.blocks)
            .finish()
    }
}

// =================================================================== renderer ==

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

/// Renders images of an index's isosurface.  `Clone` adds a reference to the
/// same renderer (shared parameters and framebuffer).
pub struct Renderer(NonNull<sys::isocast_renderer>);

// The C contract: renderer functions may be called from any thread and are
// serialised internally.  Not Sync: `render` borrows the handle mutably for
// the whole frame, and one frame per renderer is in flight at a time.
unsafe impl Send for Renderer {}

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
struct Callback<'a> {
    f: &'a mut (dyn FnMut(&Progress) -> Flow + Send + 'a),
    panic: Option<Box<dyn Any + Send + 'static>>,
}

/// The frame callback: runs on a library thread, one call at a time, while the
/// caller of `render` is blocked in `isocast_renderer_wait`.
unsafe extern "C" fn trampoline(info: *const sys::isocast_frame_info, user_data: *mut c_void) -> c_int {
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

impl Renderer {
    /// A renderer of `index` with the default parameters.
    pub fn new(index: &Index) -> Result<Renderer> {
        let mut out = ptr::null_mut();
        check(unsafe { sys::isocast_renderer_create(&mut out, index.0.as_ptr()) })?;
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
