//! [`Volume`]: an immutable, reference-counted volume of scalar samples.
use crate::error::check;
use crate::util::{arr3, c_path, none_if_nan, vec3};
use crate::{sys, Endian, Generator, Result, ScalarType};
use std::ffi::c_void;
use std::fmt;
use std::mem::size_of;
use std::panic::{self, AssertUnwindSafe};
use std::path::Path;
use std::ptr::{self, NonNull};
use std::sync::Arc;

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
