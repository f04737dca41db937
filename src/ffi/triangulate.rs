//! `lot_triangulate` and its double-precision and strided twins, and the progress callback.

use super::mesh::lot_mesh;
use super::panic::{non_null_mut, status_call};
use super::params::lot_params;
use super::points::{Scalar, Strided};
use super::status::{Failure, lot_status};
use crate::{Params, Stage};
use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::ops::ControlFlow;
use std::sync::Mutex;

/// Progress callback: `fraction` is the share of the current stage done, in [0, 1]; `stage` a
/// static lowercase stage name ("validate", "grid", "neighbours", "duplicates", "growth",
/// "holes", "finish"). Return 0 to continue, non-zero to cancel: the call then returns
/// `LOT_STATUS_CANCELLED` soon after. Called on the thread that called `lot_triangulate*`, at
/// least every 1% of a stage's work and every 100 ms, at most about every 20 ms. It must not
/// call back into the same triangulation, and must not throw C++ exceptions or longjmp.
pub type lot_progress_fn = Option<
    unsafe extern "C" fn(userdata: *mut c_void, fraction: f32, stage: *const c_char) -> c_int,
>;

/// Triangulates `n_points` points stored as packed `x y z` floats at `xyz` (3 × `n_points`
/// floats). `params` NULL means the defaults; `progress` NULL means no callback; `userdata` is
/// passed to `progress` unchanged. On success writes a new mesh to `*out` (free it with
/// `lot_mesh_free`) and returns `LOT_STATUS_OK`; on failure returns the status, leaves `*out`
/// untouched, and keeps the detail for `lot_last_error_detail`. `xyz` may be NULL only when
/// `n_points` is 0. The points are read during the call only; they are not copied into the
/// mesh.
///
/// # Safety
///
/// `xyz` must point to `3 * n_points` readable floats, unmodified during the call; `params` must
/// be NULL or an initialised `lot_params`; `out` must be NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lot_triangulate(
    xyz: *const f32,
    n_points: usize,
    params: *const lot_params,
    progress: lot_progress_fn,
    userdata: *mut c_void,
    out: *mut *mut lot_mesh,
) -> lot_status {
    // SAFETY: forwarded caller guarantees; stride 0 is the packed layout they describe.
    unsafe { run(xyz, n_points, 0, params, progress, userdata, out) }
}

/// `lot_triangulate` for packed `x y z` doubles (3 × `n_points` doubles at `xyz`). Coordinates
/// are centred in double precision, so clouds far from the origin keep their precision.
///
/// # Safety
///
/// As `lot_triangulate`, with doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lot_triangulate_f64(
    xyz: *const f64,
    n_points: usize,
    params: *const lot_params,
    progress: lot_progress_fn,
    userdata: *mut c_void,
    out: *mut *mut lot_mesh,
) -> lot_status {
    // SAFETY: forwarded caller guarantees; stride 0 is the packed layout they describe.
    unsafe { run(xyz, n_points, 0, params, progress, userdata, out) }
}

/// `lot_triangulate` for interleaved vertex buffers: point `i` is the three floats at byte
/// offset `i * stride_bytes` from `xyz` (so `xyz` may point at the `x` member of the first
/// vertex of a larger vertex struct). `stride_bytes` 0 means packed (12); otherwise it must be
/// at least 12. No alignment is required.
///
/// # Safety
///
/// For every `i < n_points`, the 12 bytes at `(const char *)xyz + i * stride_bytes` must be
/// readable and unmodified during the call; otherwise as `lot_triangulate`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lot_triangulate_strided(
    xyz: *const f32,
    n_points: usize,
    stride_bytes: usize,
    params: *const lot_params,
    progress: lot_progress_fn,
    userdata: *mut c_void,
    out: *mut *mut lot_mesh,
) -> lot_status {
    // SAFETY: forwarded caller guarantees.
    unsafe { run(xyz, n_points, stride_bytes, params, progress, userdata, out) }
}

/// `lot_triangulate_strided` for doubles: point `i` is the three doubles at byte offset
/// `i * stride_bytes` from `xyz`; `stride_bytes` 0 means packed (24), otherwise at least 24.
///
/// # Safety
///
/// As `lot_triangulate_strided`, with 24 readable bytes per point.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lot_triangulate_strided_f64(
    xyz: *const f64,
    n_points: usize,
    stride_bytes: usize,
    params: *const lot_params,
    progress: lot_progress_fn,
    userdata: *mut c_void,
    out: *mut *mut lot_mesh,
) -> lot_status {
    // SAFETY: forwarded caller guarantees.
    unsafe { run(xyz, n_points, stride_bytes, params, progress, userdata, out) }
}

/// The body shared by the four exports.
///
/// # Safety
///
/// The contract of `lot_triangulate_strided` (or its `_f64` twin) for `T`.
#[allow(clippy::too_many_arguments)]
unsafe fn run<T: Scalar>(
    xyz: *const T,
    n_points: usize,
    stride_bytes: usize,
    params: *const lot_params,
    progress: lot_progress_fn,
    userdata: *mut c_void,
    out: *mut *mut lot_mesh,
) -> lot_status {
    status_call(|| {
        let out = non_null_mut(out, "out")?;
        let params = if params.is_null() {
            Params::default()
        } else {
            // SAFETY: not NULL; the caller guarantees an initialised lot_params.
            unsafe { lot_params::read(params) }?
        };
        // SAFETY: the caller guarantees the buffer layout `Strided::new` requires.
        let points = unsafe { Strided::new(xyz, n_points, stride_bytes) }?;
        let mut report = |stage: Stage, fraction: f32| match progress {
            None => ControlFlow::Continue(()),
            Some(callback) => {
                // SAFETY: a C function pointer the caller supplied for exactly this use, called
                // with its own userdata and a static NUL-terminated stage name.
                let verdict = unsafe { callback(userdata, fraction, stage_name(stage).as_ptr()) };
                if verdict == 0 {
                    ControlFlow::Continue(())
                } else {
                    ControlFlow::Break(())
                }
            }
        };
        let result =
            crate::triangulate_source(&points, &params, &mut report).map_err(Failure::from)?;
        let mesh = Box::into_raw(Box::new(lot_mesh { result }));
        // SAFETY: `out` is not NULL and the caller guarantees it is writable. Written only now,
        // on success.
        unsafe { out.write(mesh) };
        Ok(())
    })
}

/// The static C string of a stage's name, made once per stage and kept for the life of the
/// library (a handful of bytes).
fn stage_name(stage: Stage) -> &'static CStr {
    static NAMES: Mutex<Vec<(Stage, &'static CStr)>> = Mutex::new(Vec::new());
    let mut names = NAMES
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    if let Some((_, name)) = names.iter().find(|(s, _)| *s == stage) {
        return name;
    }
    let name: &'static CStr = Box::leak(
        CString::new(stage.name())
            .unwrap_or_else(|_| c"stage".to_owned())
            .into_boxed_c_str(),
    );
    names.push((stage, name));
    name
}
