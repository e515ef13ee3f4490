//! [`Index`]: the immutable acceleration structure over a volume.
use crate::error::{check, Error};
use crate::{sys, Accuracy, NormalMethod, Precision, Result, Volume};
use std::fmt;
use std::mem::size_of;
use std::ptr::{self, NonNull};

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

/// A world ray `org + t dir` for `t` in `[tnear, tfar]` (`isocast_ray`).
pub type Ray = sys::isocast_ray;
/// What a ray met (`isocast_ray_hit`): `t` is infinite and `cell` `u64::MAX`
/// where nothing was hit.
pub type RayHit = sys::isocast_ray_hit;

/// How [`Index::intersect`] traces (`isocast_query_desc`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QueryOptions {
    pub isovalue: f64,
    /// None: BALANCED.
    pub accuracy: Option<Accuracy>,
    /// None: FLOAT.
    pub precision: Option<Precision>,
    /// None: CENTRAL.
    pub normal_method: Option<NormalMethod>,
    /// Occlusion only: whether some crossing lies in the range (t unrefined, no normal).
    pub any_hit: bool,
    /// Compute the normals (off is cheaper).
    pub normals: bool,
}

impl QueryOptions {
    /// First hits against `isovalue` at the default level, with normals.
    pub fn new(isovalue: f64) -> QueryOptions {
        QueryOptions { isovalue, accuracy: None, precision: None, normal_method: None, any_hit: false, normals: true }
    }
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
        check(unsafe { sys::isocast_index_build(&mut out, volume.as_ptr(), &desc) })?;
        Ok(Index(NonNull::new(out).expect("isocast returned OK and a NULL index")))
    }

    /// [`Index::build`] with the defaults.
    pub fn new(volume: &Volume) -> Result<Index> {
        Index::build(volume, 0, 0)
    }

    /// Where each ray meets the isosurface (`isocast_index_intersect`): the
    /// hit a renderer frame finds for the same world ray.  `hits` must be as
    /// long as `rays`.  Thread-safe: threads may query one index at once.
    pub fn intersect(&self, opts: &QueryOptions, rays: &[Ray], hits: &mut [RayHit]) -> Result<()> {
        if rays.len() != hits.len() {
            return Err(Error::local(
                sys::ISOCAST_ERR_INVALID_ARGUMENT,
                format!("{} rays but room for {} hits", rays.len(), hits.len()),
            ));
        }
        let desc = sys::isocast_query_desc {
            size: size_of::<sys::isocast_query_desc>(),
            isovalue: opts.isovalue,
            accuracy: opts.accuracy.map_or(0, |a| a.raw()),
            precision: opts.precision.map_or(0, |p| p.raw()),
            normal_method: opts.normal_method.map_or(0, |n| n.raw()),
            flags: (if opts.any_hit { sys::ISOCAST_QUERY_ANY_HIT } else { 0 }
                | if opts.normals { 0 } else { sys::ISOCAST_QUERY_NO_NORMALS }) as u32,
            reserved: [0; 4],
        };
        check(unsafe {
            sys::isocast_index_intersect(self.0.as_ptr(), &desc, rays.as_ptr(), hits.as_mut_ptr(), rays.len())
        })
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
