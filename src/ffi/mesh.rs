//! `lot_mesh`: the opaque result handle, its accessors, and `lot_summary`.

use super::panic::{boundary_or, non_null, non_null_mut, status_call};
use super::status::{Failure, lot_status};
use crate::{PointStatus, Triangulation};
use std::mem::size_of;

/// A finished triangulation: triangles indexing the caller's points, what became of each point,
/// and summary counts. Created by `lot_triangulate*`, released with `lot_mesh_free`. Immutable:
/// it may be read from several threads at once.
pub struct lot_mesh {
    pub(crate) result: Triangulation,
}

/// What became of one input point (`lot_mesh_copy_point_status`). Stable numeric values.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum lot_point_status {
    /// A vertex of at least one triangle.
    Used = 0,
    /// Merged into another, (nearly) coincident point, which carries the mesh.
    Duplicate = 1,
    /// Not part of the mesh: isolated, or where no valid triangle reaches.
    Unused = 2,
    /// Left out by the denoising step (`lot_params.denoise`): off the local surface, or isolated.
    Outlier = 3,
    /// Left out by the denoising step as redundant: the representative, a point within the noise
    /// of the overlapping scans, was kept instead.
    Thinned = 4,
}

/// Counts describing a finished triangulation (`lot_mesh_summary`). The struct only grows, by
/// appending fields; `struct_size` says how much of it the caller knows.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct lot_summary {
    /// `sizeof(lot_summary)` as the caller was compiled; written by `lot_mesh_summary`.
    pub struct_size: usize,
    /// Input points.
    pub points: usize,
    /// Points left after merging duplicates.
    pub distinct_points: usize,
    /// Points merged into another (exact or near duplicates).
    pub merged_duplicates: usize,
    /// Triangles in the mesh.
    pub triangles: usize,
    /// Closed boundary loops of the mesh (0 for a closed surface).
    pub boundary_loops: usize,
    /// Edge-connected components of the mesh.
    pub components: usize,
    /// Seed triangles the front was started from.
    pub seeds: usize,
    /// Holes closed by the hole-filling stage.
    pub holes_closed: usize,
    /// Distinct points that are not vertices of the mesh.
    pub unused_points: usize,
    /// Wall time of the whole run, in seconds.
    pub seconds: f64,
    /// Points the denoising step left out as outliers (0 without `lot_params.denoise`).
    pub outliers: usize,
    /// Points the denoising step left out as redundant (0 without `lot_params.denoise`).
    pub thinned_points: usize,
}

/// The `struct_size` values accepted by `lot_mesh_summary_sized`, oldest first.
const KNOWN_SUMMARY_SIZES: [usize; 2] = [
    std::mem::offset_of!(lot_summary, outliers),
    size_of::<lot_summary>(),
];

impl lot_summary {
    fn of(t: &Triangulation) -> Self {
        let s = &t.summary;
        lot_summary {
            struct_size: size_of::<lot_summary>(),
            points: s.points,
            distinct_points: s.distinct_points,
            merged_duplicates: s.merged_duplicates,
            triangles: s.triangles,
            boundary_loops: s.boundary_loops,
            components: s.components,
            seeds: s.seeds,
            holes_closed: s.holes_closed,
            unused_points: s.unused_points,
            seconds: s.stage_times.iter().map(|(_, d)| d.as_secs_f64()).sum(),
            outliers: s.outliers,
            thinned_points: s.thinned_points,
        }
    }
}

/// The mesh behind a caller's handle, or a NULL-argument failure.
///
/// # Safety
///
/// `mesh` must be NULL or a live handle from `lot_triangulate*`.
unsafe fn mesh_ref<'a>(mesh: *const lot_mesh) -> Result<&'a Triangulation, Failure> {
    let mesh = non_null(mesh, "mesh")?;
    // SAFETY: not NULL, and the caller guarantees a live handle, which we never mutate.
    Ok(unsafe { &(*mesh).result })
}

/// Releases a mesh and everything it owns. NULL is allowed and does nothing. The handle and the
/// pointer from `lot_mesh_triangles` are invalid afterwards.
///
/// # Safety
///
/// `mesh` must be NULL or a handle from `lot_triangulate*` not yet freed.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lot_mesh_free(mesh: *mut lot_mesh) {
    boundary_or((), || {
        if !mesh.is_null() {
            // SAFETY: the caller guarantees a live handle, which `lot_triangulate*` made with
            // `Box::into_raw`; ownership comes back here exactly once.
            drop(unsafe { Box::from_raw(mesh) });
        }
    })
}

/// Returns the number of triangles of `mesh` (0 for NULL).
///
/// # Safety
///
/// `mesh` must be NULL or a live handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lot_mesh_triangle_count(mesh: *const lot_mesh) -> usize {
    boundary_or(0, || {
        // SAFETY: forwarded caller guarantee.
        unsafe { mesh_ref(mesh) }.map_or(0, |t| t.triangles.len())
    })
}

/// Returns the number of input points `mesh` was made from, which is the length of the status
/// array (0 for NULL).
///
/// # Safety
///
/// `mesh` must be NULL or a live handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lot_mesh_point_count(mesh: *const lot_mesh) -> usize {
    boundary_or(0, || {
        // SAFETY: forwarded caller guarantee.
        unsafe { mesh_ref(mesh) }.map_or(0, |t| t.point_status.len())
    })
}

/// Returns a borrowed pointer to the `3 * lot_mesh_triangle_count(mesh)` vertex indices of the
/// triangles, three per triangle, each an index into the caller's points, consistently
/// oriented. Valid until `lot_mesh_free(mesh)`. NULL when `mesh` is NULL or has no triangles.
///
/// # Safety
///
/// `mesh` must be NULL or a live handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lot_mesh_triangles(mesh: *const lot_mesh) -> *const u32 {
    boundary_or(std::ptr::null(), || {
        // SAFETY: forwarded caller guarantee.
        match unsafe { mesh_ref(mesh) } {
            Ok(t) if !t.triangles.is_empty() => t.triangles.as_ptr().cast::<u32>(),
            _ => std::ptr::null(),
        }
    })
}

/// Copies the `3 * lot_mesh_triangle_count(mesh)` vertex indices into `indices`, which holds
/// `capacity` `uint32_t`. Fails with `LOT_STATUS_BUFFER_TOO_SMALL`, writing nothing, when
/// `capacity` is smaller. `indices` may be NULL when the mesh has no triangles.
///
/// # Safety
///
/// `mesh` must be NULL or a live handle; `indices` must be NULL or point to `capacity` writable
/// `uint32_t`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lot_mesh_copy_triangles(
    mesh: *const lot_mesh,
    indices: *mut u32,
    capacity: usize,
) -> lot_status {
    status_call(|| {
        // SAFETY: forwarded caller guarantee.
        let t = unsafe { mesh_ref(mesh) }?;
        let flat = t.triangles.as_flattened();
        if flat.is_empty() {
            return Ok(());
        }
        let indices = non_null_mut(indices, "indices")?;
        if capacity < flat.len() {
            return Err(too_small("indices", capacity, flat.len()));
        }
        // SAFETY: the caller guarantees `capacity >= flat.len()` writable u32 at `indices`,
        // which cannot overlap the mesh's own allocation.
        unsafe { std::ptr::copy_nonoverlapping(flat.as_ptr(), indices, flat.len()) };
        Ok(())
    })
}

/// Copies what became of each input point: `status[i]` (a `lot_point_status` value) and, when
/// `representative` is not NULL, `representative[i]`: the point that carries point `i` in the
/// mesh (itself unless it is a duplicate, or a thinned point when denoising). Both arrays hold `capacity` entries; fails with
/// `LOT_STATUS_BUFFER_TOO_SMALL`, writing nothing, when `capacity < lot_mesh_point_count(mesh)`.
///
/// # Safety
///
/// `mesh` must be NULL or a live handle; `status` and `representative` must be NULL or point to
/// `capacity` writable `uint32_t` each.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lot_mesh_copy_point_status(
    mesh: *const lot_mesh,
    status: *mut u32,
    representative: *mut u32,
    capacity: usize,
) -> lot_status {
    status_call(|| {
        // SAFETY: forwarded caller guarantee.
        let t = unsafe { mesh_ref(mesh) }?;
        let n = t.point_status.len();
        let status = non_null_mut(status, "status")?;
        if capacity < n {
            return Err(too_small("status", capacity, n));
        }
        for (i, s) in t.point_status.iter().enumerate() {
            let (code, rep) = match *s {
                PointStatus::Used => (lot_point_status::Used, i as u32),
                PointStatus::Duplicate(of) => (lot_point_status::Duplicate, of),
                PointStatus::Unused => (lot_point_status::Unused, i as u32),
                PointStatus::Outlier => (lot_point_status::Outlier, i as u32),
                PointStatus::Thinned(by) => (lot_point_status::Thinned, by),
            };
            // SAFETY: `i < n <= capacity`, and the caller guarantees `capacity` writable u32 in
            // each non-NULL array.
            unsafe {
                status.add(i).write(code as u32);
                if !representative.is_null() {
                    representative.add(i).write(rep);
                }
            }
        }
        Ok(())
    })
}

/// Writes the first `struct_size` bytes of the summary of `mesh` to `*summary` (setting
/// `summary->struct_size = struct_size`). Call it through the `lot_mesh_summary` inline
/// function, which passes `sizeof(lot_summary)` from the caller's header.
///
/// # Safety
///
/// `mesh` must be NULL or a live handle; `summary` NULL or `struct_size` writable bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lot_mesh_summary_sized(
    mesh: *const lot_mesh,
    summary: *mut lot_summary,
    struct_size: usize,
) -> lot_status {
    status_call(|| {
        // SAFETY: forwarded caller guarantee.
        let t = unsafe { mesh_ref(mesh) }?;
        let summary = non_null_mut(summary, "summary")?;
        if !KNOWN_SUMMARY_SIZES.contains(&struct_size) {
            return Err(Failure::new(
                lot_status::InvalidParameter,
                format!(
                    "invalid parameter `struct_size`: {struct_size} is not the size of any \
                     lot_summary this library knows (this library's is {})",
                    size_of::<lot_summary>()
                ),
            ));
        }
        let full = lot_summary {
            struct_size,
            ..lot_summary::of(t)
        };
        // SAFETY: `struct_size` is a known size, at most `size_of::<lot_summary>()`; the caller
        // guarantees that many writable bytes at `summary`, which cannot overlap our local.
        unsafe {
            std::ptr::copy_nonoverlapping(
                (&raw const full).cast::<u8>(),
                summary.cast::<u8>(),
                struct_size,
            )
        };
        Ok(())
    })
}

fn too_small(what: &str, capacity: usize, needed: usize) -> Failure {
    Failure::new(
        lot_status::BufferTooSmall,
        format!("buffer `{what}` holds {capacity} entries but {needed} are needed"),
    )
}
