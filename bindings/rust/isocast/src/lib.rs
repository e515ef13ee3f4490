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

mod enums;
mod error;
mod frame;
mod index;
mod renderer;
mod scene;
mod util;
mod volume;

pub use isocast_sys as sys;

pub use enums::{
    Accuracy, Channel, Curve, Endian, Generator, IntersectMethod, LightType, NormalMethod, Param, ParamType, Precision,
    Projection, RenderMode, ScalarType, Schedule, Stage,
};
pub use error::{last_error_message, status_name, Error, ErrorKind, Result};
pub use frame::{Flow, FrameStats, Progress, ThreadStats};
pub use index::{Index, IndexInfo, QueryOptions, Ray, RayHit};
pub use renderer::Renderer;
pub use scene::{FramePlan, IsoSurface, Light};
pub use volume::{GeneratorDesc, Grid, RawDesc, Scalar, Volume, VolumeInfo};

mod formats;
pub use formats::{FileFormat, FileInfo, LoadOptions, VolumeFlags};

use std::ffi::CStr;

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
