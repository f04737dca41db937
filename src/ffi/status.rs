//! Status codes, their messages, and the per-thread detail of the last failure.

use std::cell::RefCell;
use std::ffi::c_char;

/// The result of a fallible `lot_` function. The numeric values are part of the ABI: they never
/// change and are never reused; new codes are appended.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum lot_status {
    /// Success; out-parameters were written.
    Ok = 0,
    /// A pointer argument that must not be NULL was NULL. The detail names it.
    NullArgument = 1,
    /// A `lot_params` field or another argument is out of range. The detail names it and says
    /// why.
    InvalidParameter = 2,
    /// A point has a NaN or infinite coordinate. The detail gives its index and axis.
    NonFinite = 3,
    /// Fewer than 3 distinct points (after merging duplicates): no triangle can be made.
    TooFewPoints = 4,
    /// More points than `lot_params.max_points` allows (or than the library can address).
    TooManyPoints = 5,
    /// All distinct points lie on one line: they span no surface.
    Collinear = 6,
    /// The progress callback returned non-zero; nothing was written to the out-parameter.
    Cancelled = 7,
    /// An allocation failed.
    OutOfMemory = 8,
    /// A bug in lot (a broken invariant or a caught panic). The detail says where; please
    /// report it. The library stays usable.
    InternalError = 9,
    /// A caller buffer is smaller than the data to copy into it; nothing was written.
    BufferTooSmall = 10,
}

impl lot_status {
    /// Every status, in numeric order (for tests and documentation).
    pub(crate) const ALL: [lot_status; 11] = [
        lot_status::Ok,
        lot_status::NullArgument,
        lot_status::InvalidParameter,
        lot_status::NonFinite,
        lot_status::TooFewPoints,
        lot_status::TooManyPoints,
        lot_status::Collinear,
        lot_status::Cancelled,
        lot_status::OutOfMemory,
        lot_status::InternalError,
        lot_status::BufferTooSmall,
    ];

    /// The static, NUL-terminated message of this status.
    fn message(self) -> &'static std::ffi::CStr {
        match self {
            lot_status::Ok => c"success",
            lot_status::NullArgument => c"a required pointer argument is NULL",
            lot_status::InvalidParameter => c"a parameter is out of range",
            lot_status::NonFinite => c"a point has a NaN or infinite coordinate",
            lot_status::TooFewPoints => c"too few distinct points to make a triangle",
            lot_status::TooManyPoints => c"too many points",
            lot_status::Collinear => c"the points are collinear and span no surface",
            lot_status::Cancelled => c"cancelled by the progress callback",
            lot_status::OutOfMemory => c"out of memory",
            lot_status::InternalError => c"internal error (a bug in lot)",
            lot_status::BufferTooSmall => c"the caller's buffer is too small",
        }
    }
}

/// A failed call on its way to the C caller: the status to return and the detail to keep.
#[derive(Debug)]
pub(crate) struct Failure {
    pub status: lot_status,
    pub detail: String,
}

impl Failure {
    pub(crate) fn new(status: lot_status, detail: impl Into<String>) -> Self {
        Failure {
            status,
            detail: detail.into(),
        }
    }
}

impl From<crate::Error> for Failure {
    fn from(e: crate::Error) -> Self {
        use crate::Error as E;
        let status = match &e {
            E::InvalidParameter { .. } => lot_status::InvalidParameter,
            E::NonFinite { .. } => lot_status::NonFinite,
            E::TooFewPoints { .. } => lot_status::TooFewPoints,
            E::TooManyPoints { .. } => lot_status::TooManyPoints,
            E::Collinear { .. } => lot_status::Collinear,
            E::Cancelled => lot_status::Cancelled,
            E::OutOfMemory { .. } => lot_status::OutOfMemory,
            E::Internal(_) => lot_status::InternalError,
        };
        Failure {
            status,
            detail: e.to_string(),
        }
    }
}

thread_local! {
    /// The detail of the last failure on this thread, without a NUL terminator.
    static LAST_DETAIL: RefCell<String> = const { RefCell::new(String::new()) };
}

/// Records `detail` as this thread's last failure.
pub(crate) fn set_last_detail(detail: &str) {
    // `try_with`: during thread teardown the slot may be gone; losing the detail is fine there.
    let _ = LAST_DETAIL.try_with(|slot| {
        if let Ok(mut s) = slot.try_borrow_mut() {
            s.clear();
            // An interior NUL would cut the C string short; none of our messages has one.
            s.extend(detail.chars().filter(|&c| c != '\0'));
        }
    });
}

/// Returns a static, NUL-terminated English sentence describing `status` (never NULL). Unknown
/// values give "unknown status". The string lives as long as the library is loaded.
///
/// `status` is taken as a plain integer so that any value a caller holds is safe to pass.
#[unsafe(no_mangle)]
pub extern "C" fn lot_status_message(status: u32) -> *const c_char {
    crate::ffi::panic::boundary_or(c"unknown status".as_ptr(), || {
        lot_status::ALL
            .iter()
            .find(|s| **s as u32 == status)
            .map_or(c"unknown status", |s| s.message())
            .as_ptr()
    })
}

/// Copies the detail of the last failure on the calling thread (for example "point 17 has a
/// non-finite x coordinate (NaN)") into `buffer` as a NUL-terminated UTF-8 string, truncated to
/// `buffer_size - 1` bytes, and returns the full length of the detail in bytes, without the NUL
/// (so a return value `>= buffer_size` means it was truncated). `buffer` may be NULL when
/// `buffer_size` is 0, to ask for the length.
///
/// Every function returning `lot_status` replaces the detail when it fails; successful calls
/// leave it alone. A thread with no failure yet has an empty detail (returns 0).
///
/// # Safety
///
/// `buffer` must be NULL or point to `buffer_size` writable bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lot_last_error_detail(buffer: *mut c_char, buffer_size: usize) -> usize {
    crate::ffi::panic::boundary_or(0, || {
        LAST_DETAIL
            .try_with(|slot| {
                let detail = slot.borrow();
                let bytes = detail.as_bytes();
                if !buffer.is_null() && buffer_size > 0 {
                    let n = truncated_len(bytes, buffer_size - 1);
                    // SAFETY: the caller guarantees `buffer` has `buffer_size` writable bytes;
                    // we write `n + 1 <= buffer_size` of them, from a live Rust string that
                    // cannot overlap a caller buffer.
                    unsafe {
                        std::ptr::copy_nonoverlapping(bytes.as_ptr(), buffer.cast::<u8>(), n);
                        *buffer.add(n) = 0;
                    }
                }
                bytes.len()
            })
            .unwrap_or(0)
    })
}

/// The longest prefix of `bytes` of at most `max` bytes that does not split a UTF-8 character.
fn truncated_len(bytes: &[u8], max: usize) -> usize {
    if bytes.len() <= max {
        return bytes.len();
    }
    let mut n = max;
    while n > 0 && (bytes[n] & 0b1100_0000) == 0b1000_0000 {
        n -= 1;
    }
    n
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_are_stable() {
        for (i, s) in lot_status::ALL.iter().enumerate() {
            assert_eq!(*s as u32, i as u32);
        }
        assert_eq!(lot_status::BufferTooSmall as u32, 10);
    }

    #[test]
    fn truncation_keeps_utf8_whole() {
        let s = "ab→c".as_bytes(); // '→' is 3 bytes
        assert_eq!(truncated_len(s, 10), s.len());
        assert_eq!(truncated_len(s, 3), 2);
        assert_eq!(truncated_len(s, 5), 5);
    }
}
