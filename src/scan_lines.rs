//! Rows of points that lie on scan lines far apart, widened to reach the next line.
//!
//! A terrestrial scanner steps its beam by equal angles: at range r on the ground, from a
//! height h, its rings lie about r/h times farther apart than the points along each ring (ten
//! times at 18 m from a scanner on a 1.8 m tripod). A probe that sweeps a part in parallel
//! passes, or a profiler on a conveyor, gives the same: lines of points much denser along than
//! across. Once the lines lie more than about k/2 of their steps apart, all the k nearest
//! neighbours of a point are on its own line. Every move of the growth joins a point to one of
//! its row (see `front`), so nothing joins two lines and the band between them stays unmeshed:
//! on a synthetic scan of a yard (ground, a wall, a box and a pole; 274k points), lot left 35%
//! of the ground 20–25 m out and 98% beyond unused, where CGAL's advancing front meshed all.
//!
//! Such a row is recognised by its shape: fewer than a quarter of its points stand off the line
//! through the point along the row's main axis (more than 30° from it), where a surface's row
//! in any sampling up to about 10:1 has most of its points there. Its row is then rebuilt from
//! the point's `WIDE_ROWS` × k nearest: the nearest off the line (up to half the row) and the
//! nearest along it for the rest, nearest first as every row. Nothing else changes: the rules
//! still decide which of the new candidates make triangles (the growth's stretched moves, from
//! an edge along a row, within a 20° fold: see `rules`), and a point whose line has no other
//! line within the wide row (a wire, a lone scan line) keeps its row but for the far end.

use crate::Error;
use crate::grid::Grid;
use crate::knn::{NONE, Neighbours, nearest_of};
use crate::pipeline::Workers;
use crate::progress::Reporter;
use glam::Vec3;
use rayon::prelude::*;

/// A row is a line's when fewer than this share of its points stand off the line.
const OFF_LINE_SHARE: f32 = 0.25;
/// Off the line: the sine of the angle to the row's axis above this (30°).
const OFF_LINE_SIN: f32 = 0.5;
/// The prefilter's looser angle to the nearest neighbour's line (45°).
const PREFILTER_SIN: f32 = std::f32::consts::FRAC_1_SQRT_2;
/// How many times k nearest a line's row is rebuilt from: the next line is found when it lies
/// within about half this many steps along the line (2k steps: 48 at the default k = 24).
const WIDE_ROWS: usize = 4;
/// Power iterations for a row's main axis (its spread along it is many times the rest).
const AXIS_ITERATIONS: usize = 8;

/// Widens the rows of points on scan lines (see the module); returns how many were widened.
pub(crate) fn widen_line_rows(
    pos: &[Vec3],
    grid: &Grid,
    nbrs: &mut Neighbours,
    workers: &Workers,
    reporter: &mut Reporter,
) -> Result<usize, Error> {
    let k = nbrs.k;
    // Under 8 neighbours a row is too short to have a shape.
    if k < 8 {
        return Ok(0);
    }
    // Ascending (the scan keeps the order), so a point's axis is found by bisection.
    let (points, axes): (Vec<u32>, Vec<Vec3>) = workers.run(|| {
        (0..pos.len() as u32)
            .into_par_iter()
            .filter_map(|i| line_axis(pos, i, nbrs.of(i)).map(|axis| (i, axis)))
            .unzip()
    });
    if points.is_empty() {
        return Ok(0);
    }
    let store = |batch: &[u32], wide: &[u32]| {
        let m = wide.len() / batch.len();
        let rows: Vec<Vec<u32>> = workers.run(|| {
            batch
                .par_iter()
                .zip(wide.par_chunks(m))
                .map(|(&i, wide)| {
                    let axis = points.binary_search(&i).map_or(Vec3::X, |at| axes[at]);
                    mixed_row(pos, i, axis, wide, k)
                })
                .collect()
        });
        for (&i, row) in batch.iter().zip(&rows) {
            let slot = &mut nbrs.ids[i as usize * k..(i as usize + 1) * k];
            slot.fill(NONE);
            slot[..row.len()].copy_from_slice(row);
        }
    };
    nearest_of(pos, grid, &points, WIDE_ROWS * k, workers, reporter, store)?;
    Ok(points.len())
}

/// The main axis of point `i`'s row when the row lies along a line through the point: fewer
/// than `OFF_LINE_SHARE` of its points off it.
fn line_axis(pos: &[Vec3], i: u32, row: &[u32]) -> Option<Vec3> {
    if row.len() < 8 {
        return None;
    }
    let at = pos[i as usize];
    let offsets = row.iter().map(|&j| pos[j as usize] - at);
    let enough_off = (OFF_LINE_SHARE * row.len() as f32).ceil() as usize;
    // Most rows are a surface's: against the line to the nearest neighbour, with a looser
    // angle (the main axis lies within a few degrees of it on a line), they show enough
    // points off it within their first few.
    let nearest = offsets.clone().next()?;
    if offsets
        .clone()
        .filter(|&d| off_line_by(d, nearest, PREFILTER_SIN))
        .nth(enough_off - 1)
        .is_some()
    {
        return None;
    }
    // The second moment about the point (a line through it, not through the row's centroid:
    // the point is on its line).
    let mut moment = glam::Mat3::ZERO;
    for d in offsets.clone() {
        moment += glam::Mat3::from_cols(d * d.x, d * d.y, d * d.z);
    }
    let mut axis = offsets
        .clone()
        .max_by(|a, b| a.length_squared().total_cmp(&b.length_squared()))?;
    for _ in 0..AXIS_ITERATIONS {
        axis = (moment * axis).normalize_or_zero();
        if axis == Vec3::ZERO {
            return None;
        }
    }
    let off = offsets.filter(|&d| off_line(d, axis)).count();
    (off < enough_off).then_some(axis)
}

fn off_line(d: Vec3, axis: Vec3) -> bool {
    off_line_by(d, axis, OFF_LINE_SIN)
}

/// Whether `d` stands more than asin(`sin`) off the line along `dir`, either way.
fn off_line_by(d: Vec3, dir: Vec3, sin: f32) -> bool {
    d.cross(dir).length_squared() > sin * sin * d.length_squared() * dir.length_squared()
}

/// The row of a line's point `i` from its wide row (nearest first): the nearest off the line,
/// up to half of `k`, and the nearest along it for the rest, merged nearest first.
fn mixed_row(pos: &[Vec3], i: u32, axis: Vec3, wide: &[u32], k: usize) -> Vec<u32> {
    let at = pos[i as usize];
    let marked: Vec<(u32, bool)> = wide
        .iter()
        .take_while(|&&j| j != NONE)
        .map(|&j| (j, off_line(pos[j as usize] - at, axis)))
        .collect();
    let off_count = marked.iter().filter(|&&(_, off)| off).count().min(k / 2);
    // How many more of each kind to take: along the line, then off it.
    let mut left = [k - off_count, off_count];
    // `wide` is nearest first; taking each kind in that order keeps the merge so.
    marked
        .into_iter()
        .filter(|&(_, off)| {
            let left = &mut left[usize::from(off)];
            let take = *left > 0;
            *left -= usize::from(take);
            take
        })
        .map(|(j, _)| j)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::ops::ControlFlow;

    fn rows_of(pos: &[Vec3], k: usize) -> (Vec<Vec3>, Neighbours, usize) {
        let mut grid = Grid::build(pos, k as f32);
        let pos: Vec<Vec3> = grid.order.iter().map(|&i| pos[i as usize]).collect();
        grid.renumber();
        let mut cb = |_: crate::progress::Stage, _: f32| ControlFlow::Continue(());
        let mut rep = Reporter::new(&mut cb);
        let workers = Workers::new(0).unwrap();
        let mut nbrs = crate::knn::compute(&pos, &grid, k, &workers, &mut rep).unwrap();
        let widened = widen_line_rows(&pos, &grid, &mut nbrs, &workers, &mut rep).unwrap();
        (pos, nbrs, widened)
    }

    /// Lines of points `step` apart along x, `gap` apart along y.
    fn lines(step: f32, gap: f32) -> Vec<Vec3> {
        let mut pts = Vec::new();
        for row in 0..6 {
            for i in 0..200 {
                pts.push(Vec3::new(i as f32 * step, row as f32 * gap, 0.0));
            }
        }
        pts
    }

    #[test]
    fn rows_on_lines_far_apart_reach_the_next_line() {
        let (pos, nbrs, widened) = rows_of(&lines(0.1, 2.0), 24);
        // All but the rows at the lines' ends, which reach the next line's end already.
        assert!(
            widened >= pos.len() * 9 / 10,
            "{widened} of {} widened",
            pos.len()
        );
        for i in 0..pos.len() as u32 {
            let row = nbrs.of(i);
            assert_eq!(row.len(), 24);
            let p = pos[i as usize];
            assert!(
                row.iter().any(|&j| (pos[j as usize].y - p.y).abs() > 1.0),
                "point {i} at {p} has no neighbour on another line"
            );
            // Nearest first, as every row.
            let d: Vec<f32> = row.iter().map(|&j| pos[j as usize].distance(p)).collect();
            assert!(d.windows(2).all(|w| w[0] <= w[1]), "row {i} out of order");
            // The nearest along the line stay.
            assert!(d[0] <= 0.1 + 1e-5, "point {i} lost its nearest neighbour");
        }
    }

    #[test]
    fn rows_of_a_surface_are_left_alone() {
        // A sampling anisotropic 5:1 still has rows across its lines, and an even one has.
        for (step, gap) in [(0.1, 0.5), (0.1, 0.1)] {
            let (_, _, widened) = rows_of(&lines(step, gap), 24);
            assert_eq!(widened, 0, "step {step}, gap {gap}");
        }
    }

    #[test]
    fn a_lone_line_keeps_its_row() {
        let pts: Vec<Vec3> = (0..300)
            .map(|i| Vec3::new(i as f32 * 0.1, 0.0, 0.0))
            .collect();
        let mut with_far = pts.clone();
        // Three points far off the line, past the wide row's reach.
        with_far.extend([
            Vec3::new(0.0, 50.0, 0.0),
            Vec3::new(1.0, 50.0, 0.0),
            Vec3::new(2.0, 50.0, 1.0),
        ]);
        let (pos, nbrs, _) = rows_of(&with_far, 24);
        for i in 0..pos.len() as u32 {
            let p = pos[i as usize];
            if p.y == 0.0 {
                assert!(
                    nbrs.of(i).iter().all(|&j| pos[j as usize].y == 0.0),
                    "point {i}"
                );
            }
        }
    }
}
