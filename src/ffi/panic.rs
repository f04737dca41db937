//! The one panic boundary every exported function runs in, and the one NULL check.
//!
//! A panic inside lot must never unwind into the host (undefined behaviour across `extern "C"`,
//! and since Rust 1.81 an abort of the host, losing the user's unsaved work). [`status_call`]
//! turns a panic into `LOT_STATUS_INTERNAL_ERROR` with the panic message as the detail;
//! [`boundary_or`] returns a fixed fallback for functions that return no status.

use super::status::{Failure, lot_status, set_last_detail};
use std::any::Any;
use std::panic::{AssertUnwindSafe, catch_unwind};

/// Runs `f` and returns its value, or `fallback` if it panicked (recording the panic as this
/// thread's last failure).
///
/// `AssertUnwindSafe` is sound here: after a panic we touch nothing `f` may have left half
/// updated; every export builds its results locally and publishes them only on success.
pub(crate) fn boundary_or<R>(fallback: R, f: impl FnOnce() -> R) -> R {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(payload) => {
            record_panic(payload);
            fallback
        }
    }
}

/// Runs a fallible export body: `Ok` becomes `LOT_STATUS_OK`, a [`Failure`] its status (its
/// detail kept for `lot_last_error_detail`), a panic `LOT_STATUS_INTERNAL_ERROR`.
pub(crate) fn status_call(f: impl FnOnce() -> Result<(), Failure>) -> lot_status {
    boundary_or(lot_status::InternalError, || match f() {
        Ok(()) => lot_status::Ok,
        Err(failure) => {
            set_last_detail(&failure.detail);
            failure.status
        }
    })
}

/// The one NULL check: `Ok(p)` when `p` is not NULL, else a `LOT_STATUS_NULL_ARGUMENT` failure
/// naming the argument.
pub(crate) fn non_null<T>(p: *const T, name: &str) -> Result<*const T, Failure> {
    if p.is_null() {
        Err(Failure::new(
            lot_status::NullArgument,
            format!("argument `{name}` is NULL"),
        ))
    } else {
        Ok(p)
    }
}

/// [`non_null`] for mutable pointers.
pub(crate) fn non_null_mut<T>(p: *mut T, name: &str) -> Result<*mut T, Failure> {
    non_null(p.cast_const(), name).map(|p| p.cast_mut())
}

fn record_panic(payload: Box<dyn Any + Send>) {
    // Building the message allocates and could itself panic (or the payload's destructor
    // could): guard it too, and give up quietly rather than unwind.
    let _ = catch_unwind(AssertUnwindSafe(move || {
        let what = payload
            .downcast_ref::<&str>()
            .copied()
            .or_else(|| payload.downcast_ref::<String>().map(String::as_str))
            .unwrap_or("(no message)");
        set_last_detail(&format!(
            "internal error (a bug in lot): a panic was caught at the C boundary: {what}"
        ));
        drop(payload);
    }));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn panic_becomes_internal_error_with_detail() {
        let status = status_call(|| panic!("boom {}", 42));
        assert_eq!(status, lot_status::InternalError);
        let mut buf = [0 as std::ffi::c_char; 256];
        // SAFETY: `buf` has 256 writable bytes.
        let n = unsafe { super::super::lot_last_error_detail(buf.as_mut_ptr(), buf.len()) };
        // SAFETY: lot_last_error_detail NUL-terminated the buffer.
        let s = unsafe { std::ffi::CStr::from_ptr(buf.as_ptr()) }
            .to_str()
            .unwrap();
        assert_eq!(n, s.len());
        assert!(s.ends_with("boom 42"), "{s}");
    }

    #[test]
    fn panic_in_value_function_gives_fallback() {
        assert_eq!(boundary_or(7usize, || panic!("x")), 7);
    }

    #[test]
    fn failure_sets_detail_and_status() {
        let status = status_call(|| Err(Failure::new(lot_status::BufferTooSmall, "tiny")));
        assert_eq!(status, lot_status::BufferTooSmall);
        let mut buf = [0 as std::ffi::c_char; 3];
        // SAFETY: `buf` has 3 writable bytes.
        let n = unsafe { super::super::lot_last_error_detail(buf.as_mut_ptr(), buf.len()) };
        assert_eq!(n, 4);
        assert_eq!(
            buf[..3],
            [b't' as std::ffi::c_char, b'i' as std::ffi::c_char, 0]
        );
    }
}
