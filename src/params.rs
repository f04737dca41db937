//! The knobs of the triangulator, their defaults and their validation.
//!
//! Defaults follow the paper where it gives a value (60° normal angle, distance to the edge within
//! [1/3, 3] × its length); the rest are ours and are justified next to each field.

use crate::Error;

/// Parameters of [`crate::triangulate`]. Start from [`Params::default`] and override fields.
#[derive(Debug, Clone, PartialEq)]
pub struct Params {
    /// Neighbours per point (the paper's K). Candidates for an edge are the union of its two
    /// endpoints' neighbourhoods. 24 covers the first two rings of a regular sampling (6 + 12)
    /// plus slack for irregular and randomly sampled clouds, where the best candidate is often
    /// the 10th–15th nearest point of one endpoint; larger K costs time linearly. Range 4..=128.
    pub k: usize,
    /// Largest angle between the normal of a new triangle and the normal of the triangle across
    /// the expanded edge (the paper's constraint 1, 60°). Range (0, 180).
    pub max_normal_angle_deg: f32,
    /// Lower bound of the candidate's distance to the edge, as a multiple of the edge length
    /// (the paper's k1 = 1/3). Range (0, max_edge_distance_ratio).
    pub min_edge_distance_ratio: f32,
    /// Upper bound of the candidate's distance to the edge, as a multiple of the edge length
    /// (the paper's k2 = 3), in the first pass and for seeds; the relaxed pass doubles it, and
    /// beyond that takes only stretched moves along rows of points, within the k-nearest radius
    /// (see `Rules::relaxed`). Range (min_edge_distance_ratio, 100].
    pub max_edge_distance_ratio: f32,
    /// Points closer than this fraction of their local spacing (estimated from the k-NN
    /// radius) are merged as duplicates before meshing. Exact duplicates are always
    /// merged. Range [0, 0.1].
    pub duplicate_tolerance: f32,
    /// Boundary loops of at most this many edges left by the front are closed when that keeps the
    /// mesh manifold and the rules hold; 3-edge loops are always tried. Loops of up to 64 edges
    /// are triangulated as a whole, longer ones by ears only. Range 3..=1000.
    pub max_hole_edges: usize,
    /// Seed again from the next unused point when a front is exhausted (beyond the paper, which
    /// grows one front). Turning it off reproduces the paper's single seed.
    pub reseed: bool,
    /// Worker threads for the parallel stages; 0 means all cores. The mesh does not depend on it.
    pub threads: usize,
    /// Refuse clouds with more points than this (0: no limit).
    pub max_points: usize,
    /// Denoise raw multi-scan clouds before meshing: leave off-surface outliers out and thin
    /// overlapping scans to one layer (see the `denoise` module). Points are chosen, never
    /// moved: the mesh still indexes the caller's points. Off by default: on a clean cloud it
    /// can only thin sharply curved regions.
    pub denoise: bool,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            k: 24,
            max_normal_angle_deg: 60.0,
            min_edge_distance_ratio: 1.0 / 3.0,
            max_edge_distance_ratio: 3.0,
            duplicate_tolerance: 1e-4,
            max_hole_edges: 24,
            reseed: true,
            threads: 0,
            max_points: 0,
            denoise: false,
        }
    }
}

impl Params {
    /// Checks every field; the error names the first field out of range.
    pub fn validate(&self) -> Result<(), Error> {
        fn bad(name: &'static str, reason: String) -> Result<(), Error> {
            Err(Error::InvalidParameter { name, reason })
        }
        if !(4..=128).contains(&self.k) {
            return bad("k", format!("must be in 4..=128, got {}", self.k));
        }
        let a = self.max_normal_angle_deg;
        if !(a.is_finite() && a > 0.0 && a < 180.0) {
            return bad(
                "max_normal_angle_deg",
                format!("must be in (0, 180), got {a}"),
            );
        }
        let (lo, hi) = (self.min_edge_distance_ratio, self.max_edge_distance_ratio);
        if !(lo.is_finite() && lo > 0.0) {
            return bad("min_edge_distance_ratio", format!("must be > 0, got {lo}"));
        }
        if !(hi.is_finite() && hi > lo && hi <= 100.0) {
            return bad(
                "max_edge_distance_ratio",
                format!("must be in (min_edge_distance_ratio = {lo}, 100], got {hi}"),
            );
        }
        let d = self.duplicate_tolerance;
        if !(d.is_finite() && (0.0..=0.1).contains(&d)) {
            return bad(
                "duplicate_tolerance",
                format!("must be in [0, 0.1], got {d}"),
            );
        }
        if !(3..=1000).contains(&self.max_hole_edges) {
            return bad(
                "max_hole_edges",
                format!("must be in 3..=1000, got {}", self.max_hole_edges),
            );
        }
        if self.threads > 1024 {
            return bad(
                "threads",
                format!("must be at most 1024, got {}", self.threads),
            );
        }
        Ok(())
    }
}
