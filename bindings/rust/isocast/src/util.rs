//! Small conversions shared by the handle types.
use crate::{sys, Error, Result};
use std::ffi::CString;
use std::path::Path;

pub(crate) fn c_path(path: &Path) -> Result<CString> {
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

pub(crate) fn to_i32(v: u32, what: &str) -> Result<i32> {
    i32::try_from(v).map_err(|_| Error::local(sys::ISOCAST_ERR_INVALID_ARGUMENT, format!("{what} {v} is out of range")))
}

pub(crate) fn vec3(v: [f32; 3]) -> sys::isocast_vec3f {
    sys::isocast_vec3f { x: v[0], y: v[1], z: v[2] }
}

pub(crate) fn arr3(v: sys::isocast_vec3f) -> [f32; 3] {
    [v.x, v.y, v.z]
}

pub(crate) fn none_if_nan(v: f64) -> Option<f64> {
    if v.is_nan() {
        None
    } else {
        Some(v)
    }
}

pub(crate) fn count_u32(n: usize, what: &str) -> Result<u32> {
    u32::try_from(n).map_err(|_| Error::local(sys::ISOCAST_ERR_INVALID_ARGUMENT, format!("{n} {what}: too many")))
}
