//! `lot_params`: the C mirror of [`crate::Params`], versioned by its `struct_size` field.
//!
//! The struct only grows, by appending fields. A caller compiled against an older `lot.h` passes
//! a smaller `struct_size`; the fields it does not know keep their defaults. The mapping to and
//! from [`crate::Params`] lives in [`lot_params::from_params`] and [`lot_params::to_params`]:
//! adding a field is one line in each (and one in the struct).

use super::panic::{non_null_mut, status_call};
use super::status::{Failure, lot_status};
use crate::Params;
use std::mem::size_of;

/// Triangulation parameters. Fill with `lot_params_init` (which sets `struct_size` and every
/// default), then override fields. Passing NULL instead of a `lot_params` means all defaults.
/// See the Rust documentation of `lot::Params` for the meaning and range of each field.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct lot_params {
    /// `sizeof(lot_params)` as the caller was compiled; set by `lot_params_init`. It lets the
    /// struct grow without breaking callers built against an older header.
    pub struct_size: usize,
    /// Neighbours per point (the paper's K). Range 4..=128; default 24.
    pub k: u32,
    /// Largest angle, in degrees, between the normals of a new triangle and the triangle across
    /// the expanded edge. Range (0, 180); default 60.
    pub max_normal_angle_deg: f32,
    /// Lower bound of a candidate's distance to the edge, as a multiple of the edge length.
    /// Default 1/3.
    pub min_edge_distance_ratio: f32,
    /// Upper bound of a candidate's distance to the edge, as a multiple of the edge length, in
    /// the first pass and for seeds (the relaxed pass doubles it, and beyond that takes only
    /// moves along rows of points, within the k-nearest radius). Default 3.
    pub max_edge_distance_ratio: f32,
    /// Points closer than this fraction of their local spacing are merged as duplicates.
    /// Range [0, 0.1]; default 1e-4.
    pub duplicate_tolerance: f32,
    /// Boundary loops of at most this many edges are closed. Range 3..=1000; default 24.
    pub max_hole_edges: u32,
    /// Non-zero: seed again from an unused point when a front is exhausted (default 1).
    pub reseed: u32,
    /// Worker threads; 0 means all cores (default). The mesh does not depend on it.
    pub threads: u32,
    /// Refuse clouds with more points than this; 0 means no limit (default).
    pub max_points: usize,
    /// Non-zero: leave outliers out and thin overlapping raw scans to one layer before meshing
    /// (default 0). Points are chosen, never moved.
    pub denoise: u32,
}

/// The `struct_size` values this library accepts: the size of every published version of
/// `lot_params`, oldest first. Append the new size when the struct grows.
const KNOWN_SIZES: [usize; 2] = [
    std::mem::offset_of!(lot_params, denoise),
    size_of::<lot_params>(),
];

impl lot_params {
    /// The C struct for `p`, claiming `struct_size`. One line per field.
    pub(crate) fn from_params(p: &Params, struct_size: usize) -> Self {
        lot_params {
            struct_size,
            k: saturate(p.k),
            max_normal_angle_deg: p.max_normal_angle_deg,
            min_edge_distance_ratio: p.min_edge_distance_ratio,
            max_edge_distance_ratio: p.max_edge_distance_ratio,
            duplicate_tolerance: p.duplicate_tolerance,
            max_hole_edges: saturate(p.max_hole_edges),
            reseed: p.reseed as u32,
            threads: saturate(p.threads),
            max_points: p.max_points,
            denoise: p.denoise as u32,
        }
    }

    /// The Rust parameters these fields ask for. One line per field; fields of `Params` with no
    /// C counterpart yet keep their defaults. Ranges are checked later by `Params::validate`.
    #[allow(clippy::needless_update)] // the update keeps core fields not yet mapped at default
    pub(crate) fn to_params(self) -> Params {
        Params {
            k: self.k as usize,
            max_normal_angle_deg: self.max_normal_angle_deg,
            min_edge_distance_ratio: self.min_edge_distance_ratio,
            max_edge_distance_ratio: self.max_edge_distance_ratio,
            duplicate_tolerance: self.duplicate_tolerance,
            max_hole_edges: self.max_hole_edges as usize,
            reseed: self.reseed != 0,
            threads: self.threads as usize,
            max_points: self.max_points,
            denoise: self.denoise != 0,
            ..Params::default()
        }
    }

    /// Reads a caller's struct: copies the `struct_size` bytes it claims over the defaults, so
    /// fields newer than the caller's header keep their defaults.
    ///
    /// # Safety
    ///
    /// `p` must point to a readable `lot_params` of at least the `struct_size` it claims (and at
    /// least `size_t` bytes, to read the claim).
    pub(crate) unsafe fn read(p: *const lot_params) -> Result<Params, Failure> {
        // SAFETY: every version of the struct starts with `struct_size`; the caller guarantees
        // it is readable. Read unaligned: nothing is lost and a misaligned caller is tolerated.
        let claimed = unsafe { std::ptr::read_unaligned(p.cast::<usize>()) };
        check_size(claimed)?;
        let mut full = lot_params::from_params(&Params::default(), claimed);
        // SAFETY: `claimed` is one of KNOWN_SIZES, all <= size_of::<lot_params>(), so the copy
        // stays inside `full`; the caller guarantees `claimed` readable bytes at `p`. Every
        // field is an integer or a float, for which any bit pattern is valid. The caller's
        // struct and our local cannot overlap.
        unsafe {
            std::ptr::copy_nonoverlapping(p.cast::<u8>(), (&raw mut full).cast::<u8>(), claimed);
        }
        full.struct_size = size_of::<lot_params>();
        Ok(full.to_params())
    }
}

fn check_size(claimed: usize) -> Result<(), Failure> {
    if KNOWN_SIZES.contains(&claimed) {
        Ok(())
    } else {
        Err(Failure::new(
            lot_status::InvalidParameter,
            format!(
                "invalid parameter `struct_size`: {claimed} is not the size of any lot_params \
                 this library knows (this library's is {}); initialise the struct with \
                 lot_params_init, and use a lot.h not newer than the library",
                size_of::<lot_params>()
            ),
        ))
    }
}

fn saturate(v: usize) -> u32 {
    u32::try_from(v).unwrap_or(u32::MAX)
}

/// Fills the first `struct_size` bytes of `*params` with the defaults and sets
/// `params->struct_size = struct_size`. Call it through the `lot_params_init` inline function,
/// which passes `sizeof(lot_params)` from the caller's header. Returns
/// `LOT_STATUS_NULL_ARGUMENT` for a NULL `params` and `LOT_STATUS_INVALID_PARAMETER` for a size
/// that is not a known version of the struct (then `*params` is untouched).
///
/// # Safety
///
/// `params` must be NULL or point to `struct_size` writable bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lot_params_init_sized(
    params: *mut lot_params,
    struct_size: usize,
) -> lot_status {
    status_call(|| {
        let params = non_null_mut(params, "params")?;
        check_size(struct_size)?;
        let defaults = lot_params::from_params(&Params::default(), struct_size);
        // SAFETY: the caller guarantees `struct_size` writable bytes at `params`; `struct_size`
        // is a known size, so at most `size_of::<lot_params>()` bytes are read from `defaults`.
        // Our local cannot overlap the caller's memory.
        unsafe {
            std::ptr::copy_nonoverlapping(
                (&raw const defaults).cast::<u8>(),
                params.cast::<u8>(),
                struct_size,
            );
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_round_trip() {
        let c = lot_params::from_params(&Params::default(), size_of::<lot_params>());
        assert_eq!(c.to_params(), Params::default());
    }

    #[test]
    #[allow(clippy::needless_update)]
    fn every_field_maps_both_ways() {
        let p = Params {
            k: 17,
            max_normal_angle_deg: 45.0,
            min_edge_distance_ratio: 0.25,
            max_edge_distance_ratio: 4.0,
            duplicate_tolerance: 0.01,
            max_hole_edges: 9,
            reseed: false,
            threads: 3,
            max_points: 1234,
            denoise: true,
            ..Params::default()
        };
        assert_eq!(
            lot_params::from_params(&p, size_of::<lot_params>()).to_params(),
            p
        );
    }

    #[test]
    fn unknown_size_is_refused() {
        let mut c = lot_params::from_params(&Params::default(), 0);
        // SAFETY: `c` is a whole lot_params.
        let s = unsafe { lot_params_init_sized(&mut c, 3) };
        assert_eq!(s, lot_status::InvalidParameter);
        assert_eq!(c.struct_size, 0, "untouched on failure");
        // SAFETY: as above.
        let s = unsafe { lot_params_init_sized(&mut c, size_of::<lot_params>()) };
        assert_eq!(s, lot_status::Ok);
        assert_eq!(c.struct_size, size_of::<lot_params>());
        // SAFETY: `c` is a whole, initialised lot_params.
        assert_eq!(unsafe { lot_params::read(&c) }.unwrap(), Params::default());
    }
}
