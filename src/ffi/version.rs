//! The library version, from the crate version (the header's `LOT_VERSION_*` macros are
//! generated from the same `Cargo.toml` field by `tests/header_fresh.rs`).

use std::ffi::{CStr, c_char};

const VERSION: &CStr =
    match CStr::from_bytes_with_nul(concat!(env!("CARGO_PKG_VERSION"), "\0").as_bytes()) {
        Ok(v) => v,
        Err(_) => panic!("the crate version contains a NUL byte"),
    };

/// Returns the version of the loaded library as a static NUL-terminated string, "MAJOR.MINOR.PATCH"
/// (never NULL). Compare it with `LOT_VERSION_STRING` to detect a header/library mismatch.
#[unsafe(no_mangle)]
pub extern "C" fn lot_version_string() -> *const c_char {
    super::panic::boundary_or(VERSION.as_ptr(), || VERSION.as_ptr())
}
