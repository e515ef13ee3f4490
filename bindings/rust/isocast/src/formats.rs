//! Volume files of any supported format (`isocast_volume_load`, since 0.2):
//! NRRD, NIfTI-1 and MetaImage, told apart by their content.
//!
//! ```no_run
//! use isocast::{FileFormat, LoadOptions, Volume};
//! # fn main() -> isocast::Result<()> {
//! let head = Volume::load("head.nii.gz")?;
//! assert_eq!(head.file_info().format, Some(FileFormat::Nifti));
//! // Files from elsewhere: keep their data files next to the header.
//! let scan = Volume::load_with("scan.mhd", &LoadOptions { confine_data_files: true, ..Default::default() })?;
//! # let _ = scan; Ok(()) }
//! ```
//!
//! This module uses only the crate's public items, so it does not depend on
//! how the rest of the crate is laid out.
use std::ffi::{CStr, CString};
use std::mem::size_of;
use std::path::Path;
use std::ptr::{self, NonNull};

use crate::{sys, Error, Result, Volume};

/// `isocast_file_format`: the format of a volume file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum FileFormat {
    Nrrd,
    Nifti,
    MetaImage,
    /// Only reported, for [`Volume::load_raw`]: raw files need their layout.
    Raw,
}

impl FileFormat {
    /// Every value this crate knows.
    pub const ALL: &'static [FileFormat] =
        &[FileFormat::Nrrd, FileFormat::Nifti, FileFormat::MetaImage, FileFormat::Raw];

    /// The C value.
    pub fn raw(self) -> i32 {
        match self {
            FileFormat::Nrrd => sys::ISOCAST_FORMAT_NRRD,
            FileFormat::Nifti => sys::ISOCAST_FORMAT_NIFTI,
            FileFormat::MetaImage => sys::ISOCAST_FORMAT_METAIMAGE,
            FileFormat::Raw => sys::ISOCAST_FORMAT_RAW,
        }
    }

    /// The format of a C value; None for `ISOCAST_FORMAT_AUTO` (not read from
    /// a file) and for a value this crate does not know.
    pub fn from_raw(v: i32) -> Option<FileFormat> {
        FileFormat::ALL.iter().copied().find(|f| f.raw() == v)
    }
}

/// How [`Volume::load_with`] reads a file (`isocast_load_desc`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct LoadOptions {
    /// None: tell the format from the file.
    pub format: Option<FileFormat>,
    /// `ISOCAST_LOAD_CONFINE_DATA_FILES`: data files named by a header must
    /// lie inside the header's directory (no absolute names, no `..`, no
    /// symbolic link leading out).
    pub confine_data_files: bool,
}

/// `isocast_volume_flag` bits: what loading did to fit a file into a volume.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash)]
pub struct VolumeFlags(pub u32);

impl VolumeFlags {
    /// The file's axes were rotated, sheared or permuted: dropped.
    pub const ORIENTATION_DROPPED: VolumeFlags = VolumeFlags(sys::ISOCAST_VOLUME_ORIENTATION_DROPPED as u32);
    /// An axis along -world was reversed so that the spacing stays positive.
    pub const AXES_FLIPPED: VolumeFlags = VolumeFlags(sys::ISOCAST_VOLUME_AXES_FLIPPED as u32);
    /// NIfTI's scl_slope / scl_inter were applied.
    pub const VALUES_SCALED: VolumeFlags = VolumeFlags(sys::ISOCAST_VOLUME_VALUES_SCALED as u32);
    /// The file's sample type is not the volume's.
    pub const TYPE_CONVERTED: VolumeFlags = VolumeFlags(sys::ISOCAST_VOLUME_TYPE_CONVERTED as u32);

    pub fn contains(self, other: VolumeFlags) -> bool {
        self.0 & other.0 == other.0
    }

    pub fn is_empty(self) -> bool {
        self.0 == 0
    }
}

impl std::ops::BitOr for VolumeFlags {
    type Output = VolumeFlags;
    fn bitor(self, rhs: VolumeFlags) -> VolumeFlags {
        VolumeFlags(self.0 | rhs.0)
    }
}

/// Where a volume came from ([`Volume::file_info`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FileInfo {
    /// None when the volume was not read from a file.
    pub format: Option<FileFormat>,
    pub flags: VolumeFlags,
}

fn status_error(code: sys::isocast_status) -> Result<()> {
    if code >= 0 {
        return Ok(());
    }
    let text = |p: *const std::ffi::c_char| {
        if p.is_null() {
            String::new()
        } else {
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    Err(Error {
        code,
        name: text(unsafe { sys::isocast_status_name(code) }),
        message: text(unsafe { sys::isocast_last_error_message() }),
    })
}

fn path_cstring(path: &Path) -> Result<CString> {
    #[cfg(unix)]
    let bytes = {
        use std::os::unix::ffi::OsStrExt;
        path.as_os_str().as_bytes().to_vec()
    };
    #[cfg(not(unix))]
    let bytes = path.to_string_lossy().into_owned().into_bytes();
    CString::new(bytes).map_err(|_| Error {
        code: sys::ISOCAST_ERR_INVALID_ARGUMENT,
        name: "ISOCAST_ERR_INVALID_ARGUMENT".to_string(),
        message: format!("path {} contains a NUL byte", path.display()),
    })
}

impl Volume {
    /// Reads a NRRD, NIfTI-1 or MetaImage file, its format told from its content.
    pub fn load(path: impl AsRef<Path>) -> Result<Volume> {
        Volume::load_with(path, &LoadOptions::default())
    }

    /// Reads a volume file with options.  [`FileFormat::Raw`] is refused
    /// (INVALID_ARGUMENT): use [`Volume::load_raw`].
    pub fn load_with(path: impl AsRef<Path>, options: &LoadOptions) -> Result<Volume> {
        let path = path_cstring(path.as_ref())?;
        let desc = sys::isocast_load_desc {
            size: size_of::<sys::isocast_load_desc>(),
            format: options.format.map_or(sys::ISOCAST_FORMAT_AUTO, FileFormat::raw),
            flags: if options.confine_data_files { sys::ISOCAST_LOAD_CONFINE_DATA_FILES as u32 } else { 0 },
            reserved: [0; 4],
        };
        let mut out = ptr::null_mut();
        status_error(unsafe { sys::isocast_volume_load(&mut out, path.as_ptr(), &desc) })?;
        let p = NonNull::new(out).expect("isocast returned OK and a NULL volume");
        // The one reference the library handed out is ours.
        Ok(unsafe { Volume::from_raw(p) })
    }

    /// The file format this volume was read from and what loading did
    /// (`isocast_volume_info`'s `format` and `flags`).
    pub fn file_info(&self) -> FileInfo {
        let mut i: sys::isocast_volume_info = unsafe { std::mem::zeroed() };
        i.size = size_of::<sys::isocast_volume_info>();
        // Fails only for NULL or a bad size field, neither possible here.
        status_error(unsafe { sys::isocast_volume_get_info(self.as_ptr(), &mut i) }).expect("isocast_volume_get_info");
        FileInfo { format: FileFormat::from_raw(i.format), flags: VolumeFlags(i.flags) }
    }
}
