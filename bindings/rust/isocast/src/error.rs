//! The error type: a failed call's status code, name and message.
use crate::sys;
use std::ffi::{c_char, CStr};
use std::fmt;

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
    pub(crate) fn local(code: i32, message: impl Into<String>) -> Error {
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

pub(crate) fn owned(p: *const c_char) -> String {
    if p.is_null() {
        return String::new();
    }
    unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
}

/// Turns a status into a Result, reading the thread's message at once (it is
/// only valid until the next failing call on this thread).
pub(crate) fn check(code: sys::isocast_status) -> Result<()> {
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
