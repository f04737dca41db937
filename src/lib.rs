//! lot — local optimum triangulation.
//!
//! An unorganized 3D point cloud in, a manifold, consistently oriented triangle mesh out, whose
//! vertices are the input points. The method is the mesh-growing algorithm of Wang et al.
//! ("Local Optimum Triangulation for Unorganized Points Cloud"): k nearest neighbours from a
//! spatial hash grid, a seed triangle at the extreme point, then boundary edges expanded one by
//! one with the locally best candidate under four constraints. `ARCHITECTURE.md` maps the modules;
//! `README.md` states the guarantees and where this crate goes beyond the paper.
//!
//! ```
//! let points: Vec<[f32; 3]> = (0..100)
//!     .map(|i| [(i % 10) as f32, (i / 10) as f32, 0.0])
//!     .collect();
//! let mesh = lot::triangulate(&points, &lot::Params::default()).unwrap();
//! assert_eq!(mesh.triangles.len(), 162); // a 10 × 10 grid: 2 · 9 · 9 triangles
//! ```

pub mod angles;
mod cloud;
mod covered;
mod dedup;
mod denoise;
mod error;
mod flips;
mod front;
mod geometry;
mod grid;
mod holes;
mod islands;
mod knn;
mod layers;
mod long_triangles;
mod loop_triangulation;
mod mesh;
mod params;
mod pipeline;
mod progress;
mod rules;
mod scan_lines;
mod seed;
mod stacking;
mod surface_fit;
mod surface_side;
mod tiles;
pub mod topology;
mod unionfind;

pub mod ffi;
pub mod io;

pub use cloud::PointSource;
pub use error::Error;
pub use params::Params;
pub use progress::Stage;

use std::ops::ControlFlow;
use std::time::Duration;

/// What became of one input point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PointStatus {
    /// A vertex of at least one triangle.
    Used,
    /// Merged into the given point (exactly or nearly coincident); that point carries the mesh.
    Duplicate(u32),
    /// Not part of the mesh: isolated, or in a region no valid triangle reaches.
    Unused,
    /// Left out by the denoising step (`Params::denoise`): off the local surface, or isolated.
    Outlier,
    /// Left out by the denoising step as redundant: the given point, within the noise of the
    /// overlapping scans, was kept instead.
    Thinned(u32),
}

/// Counts describing a finished triangulation.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Summary {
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
    /// Distinct points that are not vertices of the mesh (outliers and thinned points excluded).
    pub unused_points: usize,
    /// Points the denoising step left out as outliers (0 without `Params::denoise`).
    pub outliers: usize,
    /// Points the denoising step left out as redundant (0 without `Params::denoise`).
    pub thinned_points: usize,
    /// Wall time of each stage, in pipeline order.
    pub stage_times: Vec<(Stage, Duration)>,
}

/// The result: triangles indexing the caller's points, what became of each point, and counts.
#[derive(Debug, Clone, PartialEq)]
pub struct Triangulation {
    /// Triangles as indices into the input points, consistently oriented (counter-clockwise seen
    /// from outside for closed surfaces).
    pub triangles: Vec<[u32; 3]>,
    /// One entry per input point.
    pub point_status: Vec<PointStatus>,
    /// Counts and timings.
    pub summary: Summary,
}

/// Triangulates `points` with `params`.
pub fn triangulate(points: &[[f32; 3]], params: &Params) -> Result<Triangulation, Error> {
    triangulate_with_progress(points, params, &mut |_, _| ControlFlow::Continue(()))
}

/// Triangulates `points`, calling `progress(stage, fraction_done)` often (at least every 1% of the
/// work of a stage); returning `ControlFlow::Break(())` cancels the run with [`Error::Cancelled`].
pub fn triangulate_with_progress(
    points: &[[f32; 3]],
    params: &Params,
    progress: &mut dyn FnMut(Stage, f32) -> ControlFlow<()>,
) -> Result<Triangulation, Error> {
    pipeline::run(&points, params, progress)
}

/// Triangulates double-precision points (kept precise: coordinates are centred in f64 before
/// the geometry runs in f32, so clouds far from the origin keep their millimetres).
pub fn triangulate_f64(
    points: &[[f64; 3]],
    params: &Params,
    progress: &mut dyn FnMut(Stage, f32) -> ControlFlow<()>,
) -> Result<Triangulation, Error> {
    pipeline::run(&points, params, progress)
}

/// Triangulates any [`PointSource`] (for example a strided view of a host's vertex buffer).
pub fn triangulate_source(
    points: &dyn PointSource,
    params: &Params,
    progress: &mut dyn FnMut(Stage, f32) -> ControlFlow<()>,
) -> Result<Triangulation, Error> {
    pipeline::run(points, params, progress)
}
