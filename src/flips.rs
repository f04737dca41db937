//! Edge flips toward better-shaped triangles, once the growth and the hole filling are done.
//!
//! The growth takes, for each front edge, the best candidate at that moment (the paper's local
//! optimum), and a hole filler the best triangulation of its loop alone; neither sees the
//! finished mesh. Where two fronts met, or a hole was closed, a sliver can remain beside a
//! triangle whose shared edge, flipped to the other diagonal of the two, would give both
//! better angles. Lawson's flips repair that: in the plane their fixed point is the Delaunay
//! triangulation, whose smallest angles are the largest any triangulation of the points has.
//!
//! A flip replaces (a, b, c) and (b, a, d), which share a → b, by (a, d, c) and (d, b, c). It is
//! made only where it leaves the surface in place: the new diagonal c–d passes within
//! `FLIP_MAX_MOVE` × |ab| of the old one, neither new triangle turned against the old pair's
//! normal (the quad is convex), the edge c–d new, and the new pair passing the growth's checks
//! of topology, folds and intersections (exact, as everywhere). The folds allowed are the crease
//! pass's (135°), or the sharpest the old pair already made (between its two triangles and with
//! the four across its rim) where that is sharper: the surface moving by so little, the folds
//! of a sliver and of its flip are the orientations of needle-thin triangles rather than bends
//! of the surface. On a coarse or noisy sampling most slivers sit where the triangles fold by
//! more than the growth's 60°, and at 60° most of their flips were refused (Beethoven: slivers
//! 3.0% → 2.3%, the raw bunny scans 2.9% → 2.2%, with the same Hausdorff distance and normals
//! as close to the truth's). The covering guard is not asked: a point still unused here is
//! never meshed, and the pair covers the same quad.
//! Only triangles with an angle under `POOR_DEG` are looked at (the first sweep finds them in
//! parallel, the next ones look around the quads the last one flipped), and a flip must raise
//! the pair's smallest angle by `MIN_GAIN_DEG`: each flip raises the sorted list of the mesh's
//! angles, so the sweeps end; there are at most `MAX_SWEEPS`. The vertices, the orientation, the
//! boundary loops and the number of triangles stay as they were.
//!
//! Measured on `igea_1M_sampled` (a random sampling): triangles with an angle under 10°,
//! 7.7% → 6.01% (CGAL's advancing front, which picks Delaunay facets: 5.99%), ~2.6 s on 2 cores.

use crate::Error;
use crate::front::{Builder, PatchLimits};
use crate::geometry::{angle_at, min_max_angle, smallest_angle, triangle_normal};
use crate::mesh::NONE;
use crate::pipeline::Workers;
use crate::progress::{Reporter, Stage};
use glam::Vec3;
use rayon::prelude::*;

/// How far a flip may move the surface, in lengths of the edge it takes out: the distance
/// between the quad's two diagonals. A sliver's height bounds it, so most sliver flips pass.
/// The pair's fold is no measure of it (the rule until 2026-12-20 was a fold under 20°, before
/// and after): a sliver is so thin that its apex lifted by a fortieth of the edge folds it ~37°.
/// A third of the edge: on a scan whose noise is a third of the spacing, a poor pair's apexes
/// lie that far off each other's plane, and at a tenth (the bound until 2026-12-25) their flips
/// were refused (raw bunny scans: 2.22% of triangles under 10° → 2.11%; a plane with normal
/// noise of 0.3 spacings 3.64% → 3.51%); a pair across a 90° crease, each apex half the edge
/// away from it, has diagonals 0.35 × the edge apart and keeps its corner.
const FLIP_MAX_MOVE: f32 = 0.3;
/// Pairs whose smallest angle is at least this (degrees) are left as they are. Twice the
/// figures' sliver threshold: flipping a pair of 12° and 15° triangles makes room for the flip
/// of a sliver beside it in the next sweep, which at 10° stayed (igea 1M: 6.09% under 10° →
/// 6.04%, 64k flips → 136k, 1.6 → 2.6 s on 2 cores; the ball of the paper comes out as its truth,
/// Hausdorff 0.34% → 0; at 30°, 6.03% for 0.5 s more).
const POOR_DEG: f32 = 20.0;
/// Smallest gain of the pair's smallest angle that makes a flip (degrees): far above the
/// rounding of an angle in f32 (~1e-5°), so that no flip is made, or made back, on rounding
/// alone. At 0.5° (until 2026-12-25), 10,000 pairs on igea 1M with a sliver stayed where the
/// other diagonal was Delaunay's and raised their smallest angle by 0.05–0.5°: at 0.05°,
/// igea 1M 6.04% → 6.01% under 10° (CGAL 5.99%), the oni 1.09% → 1.06%, Beethoven 2.14% →
/// 2.09%, 136k → 155k flips (the time within the machine's noise); at 0.01°, the same.
const MIN_GAIN_DEG: f32 = 0.05;
/// Sweeps over the triangles at most; a sweep that flips nothing ends them.
const MAX_SWEEPS: usize = 4;
/// How far the new edge may reach, in k-nearest radii (as the hole fillers' edges).
const FLIP_EDGE_REACH: f32 = 1.25;

/// Triangles per chunk of the parallel scan for poor triangles, between two progress ticks.
const SCAN_CHUNK: usize = 1 << 18;

/// Flips edges toward better angles (see the module); returns how many were flipped.
pub(crate) fn improve_angles(
    b: &mut Builder,
    workers: &Workers,
    rep: &mut Reporter,
) -> Result<usize, Error> {
    let poor = POOR_DEG.to_radians();
    // The first sweep looks at every poor triangle of the mesh, found in parallel; each later
    // one at the poor triangles around the quads the sweep before flipped (nothing else changed).
    let mut todo: Vec<u32> = Vec::new();
    let total = b.mesh.tris.len();
    for start in (0..total).step_by(SCAN_CHUNK) {
        let (tris, pos) = (&b.mesh.tris, b.pos);
        let end = (start + SCAN_CHUNK).min(total);
        let found: Vec<u32> = workers.run(|| {
            (start..end)
                .into_par_iter()
                .filter(|&t| has_poor_angle(tris[t], pos, poor))
                .map(|t| t as u32)
                .collect()
        });
        todo.extend(found);
        rep.tick(Stage::Holes, 0.95)?;
    }
    let mut flipped = 0;
    for _ in 0..MAX_SWEEPS {
        let mut touched: Vec<u32> = Vec::new();
        for (done, &t) in todo.iter().enumerate() {
            if done % 4096 == 0 {
                rep.tick(Stage::Holes, 0.95)?;
            }
            let tri = b.mesh.tris[t as usize];
            // A flip earlier in the sweep may have taken it.
            if !has_poor_angle(tri, b.pos, poor) {
                continue;
            }
            // Longest edge first: a needle's only useful flip is across it.
            let p = tri.map(|v| b.pos[v as usize]);
            let len = |i: usize| p[i].distance_squared(p[(i + 1) % 3]);
            let mut order = [0usize, 1, 2];
            order.sort_by(|&x, &y| len(y).total_cmp(&len(x)));
            for i in order {
                if let Some(quad) = try_flip(b, t, tri[i], tri[(i + 1) % 3]) {
                    touched.extend(quad);
                    flipped += 1;
                    break;
                }
                // A refused flip puts the pair back as new triangles: `t` is gone.
                if b.mesh.tris[t as usize][0] == NONE {
                    break;
                }
            }
        }
        if touched.is_empty() {
            break;
        }
        // Quads share corners: each vertex's fan is walked once.
        touched.sort_unstable();
        touched.dedup();
        todo = touched
            .iter()
            .flat_map(|&v| b.mesh.triangles_at(v))
            .filter(|&t| has_poor_angle(b.mesh.tris[t as usize], b.pos, poor))
            .collect();
        todo.sort_unstable();
        todo.dedup();
    }
    Ok(flipped)
}

/// Whether trading diagonal a–b of the quad a, c, b, d for c–d moves the surface by at most
/// `FLIP_MAX_MOVE` × |ab|: the two diagonals are the opposite edges of the tetrahedron a, b, c,
/// d, and the surface moves by their distance, 6 × its volume / |ab × cd|.
fn moves_little(a: Vec3, b: Vec3, c: Vec3, d: Vec3) -> bool {
    let (ab, cd) = (b - a, d - c);
    let six_volume = ab.dot((c - a).cross(d - a)).abs();
    six_volume <= FLIP_MAX_MOVE * ab.length() * ab.cross(cd).length()
}

/// The cosine of the sharpest fold of the pair `tris` (whose shared edge is flipped): between
/// its two triangles, and between each and the triangle across its rim edges (`rim`, as the
/// pair's half-edges, the first two in `tris[0]`, the last two in `tris[1]`).
fn sharpest_fold_cos(m: &crate::mesh::Mesh, tris: [u32; 2], rim: [[u32; 2]; 4]) -> f32 {
    let normals = tris.map(|t| m.normals[t as usize]);
    let mut sharpest = normals[0].dot(normals[1]);
    for (i, [x, y]) in rim.into_iter().enumerate() {
        if let Some(across) = m.triangle_holding(y, x) {
            sharpest = sharpest.min(normals[i / 2].dot(m.normals[across as usize]));
        }
    }
    sharpest
}

/// Whether a live triangle has an angle under `poor` (radians).
fn has_poor_angle(tri: [u32; 3], pos: &[Vec3], poor: f32) -> bool {
    if tri[0] == NONE {
        return false;
    }
    let p = tri.map(|v| pos[v as usize]);
    min_max_angle(p[0], p[1], p[2]).0 < poor
}

/// Flips the edge a → b of triangle `t` if the module's conditions hold; returns the quad's
/// corners if it did.
fn try_flip(b: &mut Builder, t: u32, from: u32, to: u32) -> Option<[u32; 4]> {
    let m = &b.mesh;
    let Some(other) = m.triangle_holding(to, from) else {
        return None; // a boundary edge
    };
    let (t1, t2) = (m.tris[t as usize], m.tris[other as usize]);
    let apex = |tri: [u32; 3]| tri.into_iter().find(|&x| x != from && x != to);
    let (Some(c), Some(d)) = (apex(t1), apex(t2)) else {
        return None;
    };
    let (a, bb) = (from, to);
    let pos = |v: u32| b.pos[v as usize];
    // Lawson's test first, two angles instead of twelve: a convex flat pair whose angles
    // opposite the shared edge sum to at most π is already the better of the two diagonals.
    let opposite = angle_at(pos(c), pos(a), pos(bb)) + angle_at(pos(d), pos(bb), pos(a));
    if c == d || opposite <= std::f32::consts::PI {
        return None;
    }
    let new = [[a, d, c], [d, bb, c]];
    if smallest_angle(&new, b.pos) < smallest_angle(&[t1, t2], b.pos) + MIN_GAIN_DEG.to_radians() {
        return None;
    }
    if b.mesh.edge_exists(c, d) {
        return None;
    }
    let normal = |t: [u32; 3]| triangle_normal(pos(t[0]), pos(t[1]), pos(t[2]));
    let old_mean = normal(t1) + normal(t2);
    if normal(new[0]).dot(old_mean) <= 0.0 || normal(new[1]).dot(old_mean) <= 0.0 {
        return None;
    }
    if !moves_little(pos(a), pos(bb), pos(c), pos(d)) {
        return None;
    }
    let sharpest = sharpest_fold_cos(&b.mesh, [t, other], [[c, a], [bb, c], [d, bb], [a, d]]);
    // Take the pair out, check the flipped pair in its place, and put back whichever wins.
    if !b.mesh.remove_triangle(t) {
        return None;
    }
    if !b.mesh.remove_triangle(other) {
        b.restore_triangle(t1);
        return None;
    }
    // The crease pass's folds, or the old pair's where sharper (see the module).
    let limits = PatchLimits {
        cos_fold: sharpest,
        max_secondary_angle: std::f32::consts::PI,
        guard_front_points: false,
        guard_points: false,
        wide_guard: false,
        guard_stacking: true,
        keep_layers_apart: true,
        edge_reach: FLIP_EDGE_REACH,
        corners_in_sectors: true,
    }
    .crease_folds();
    if b.patch_is_valid(&new, limits) {
        b.mesh.apply_patch(&new, b.pos);
        Some([a, bb, c, d])
    } else {
        b.restore_triangle(t2);
        b.restore_triangle(t1);
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::front::{TinyCloud, canonical_triangles};
    use std::ops::ControlFlow;

    /// Two triangles sharing the long diagonal a–b of a sliver rhombus (angles of 8.5° at a
    /// and b) whose short diagonal c–d is lifted by `lift`: flipped or not, and the triangles
    /// after.
    fn flip_rhombus(lift: f32) -> (usize, Vec<[u32; 3]>) {
        flip_wide_rhombus(0.15, lift)
    }

    /// (a, b, c) and (b, a, d) over a–b = (-1, 0, 0)–(1, 0, 0), with c and d at ±`half` across
    /// it and `lift` up: flipped or not, and the triangles after.
    fn flip_wide_rhombus(half: f32, lift: f32) -> (usize, Vec<[u32; 3]>) {
        let pos = [
            Vec3::new(-1.0, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(0.0, half, lift),
            Vec3::new(0.0, -half, lift),
        ];
        flip_mesh(&pos, &[[0, 1, 2], [1, 0, 3]])
    }

    /// The mesh `tris` over `pos` (each point a neighbour of all the others) after the flips:
    /// how many were made, and the triangles.
    fn flip_mesh(pos: &[Vec3], tris: &[[u32; 3]]) -> (usize, Vec<[u32; 3]>) {
        let cloud = TinyCloud::new(pos);
        let mut b = cloud.builder();
        let mut cb = |_: Stage, _: f32| ControlFlow::Continue(());
        let mut rep = Reporter::new(&mut cb);
        b.insert_grown(tris, &mut rep, 0.0).unwrap();
        let workers = Workers::new(1).unwrap();
        let flipped = improve_angles(&mut b, &workers, &mut rep).unwrap();
        (flipped, canonical_triangles(&b.mesh))
    }

    #[test]
    fn a_flat_sliver_pair_flips_to_the_other_diagonal_keeping_its_orientation() {
        let (flipped, tris) = flip_rhombus(0.0);
        assert_eq!(flipped, 1);
        // (a, d, c) and (d, b, c): both wind like the pair they replace (normal +z).
        assert_eq!(tris, vec![[0, 3, 2], [1, 2, 3]]);
    }

    #[test]
    fn a_sliver_pair_folded_by_a_small_lift_flips() {
        // c and d 0.05 up: the pair folds by ~37° (the old 20° fold rule refused it), yet its
        // diagonals are 0.05 apart, a fortieth of the edge taken out.
        let (flipped, tris) = flip_rhombus(0.05);
        assert_eq!(flipped, 1);
        assert_eq!(tris, vec![[0, 3, 2], [1, 2, 3]]);
    }

    /// A sliver pair (a, b, c) and (b, a, d), c and d `lift` over the long diagonal a–b, with
    /// a third triangle across its rim edge c–a folded down from (a, b, c) by `fold_deg`
    /// (negative: up): whether the pair flipped, and the triangles after.
    fn flip_beside_fold(lift: f32, fold_deg: f32) -> (usize, Vec<[u32; 3]>) {
        let (a, b) = (Vec3::new(-1.0, 0.0, 0.0), Vec3::new(1.0, 0.0, 0.0));
        let (c, d) = (Vec3::new(0.0, 0.12, lift), Vec3::new(0.0, -0.12, lift));
        let normal = triangle_normal(a, b, c);
        // Away from the pair in the plane of (a, b, c), then turned about c–a.
        let mut out = (c - a).cross(normal).normalize();
        if out.dot(b - a) > 0.0 {
            out = -out;
        }
        let fold = fold_deg.to_radians();
        let e = (a + c) * 0.5 + 0.5 * (fold.cos() * out - fold.sin() * normal);
        flip_mesh(&[a, b, c, d, e], &[[0, 1, 2], [1, 0, 3], [0, 2, 4]])
    }

    #[test]
    fn a_sliver_pair_flips_against_folds_up_to_the_crease_pass() {
        let flipped = vec![[0, 2, 4], [0, 3, 2], [1, 2, 3]];
        // Flat: the flipped triangle (a, d, c) keeps rim edge c–a and its fold, 70° past the
        // growth's 60° too.
        for fold in [30.0, 70.0] {
            assert_eq!(
                flip_beside_fold(0.0, fold),
                (1, flipped.clone()),
                "fold {fold}°"
            );
        }
        // c and d lifted a twentieth of a–b: the pair folds by 80° between its triangles; the
        // flip lies flatter (11°) but folds by 100° against the third triangle (60° before).
        assert_eq!(flip_beside_fold(0.1, -60.0), (1, flipped));
        // By 140° against it: past the crease pass's 135° and the pair's own 100°.
        let (none, kept) = flip_beside_fold(0.1, -100.0);
        assert_eq!(none, 0);
        assert_eq!(kept, vec![[0, 1, 2], [0, 2, 4], [0, 3, 1]]);
    }

    #[test]
    fn a_pair_of_poor_triangles_above_the_sliver_threshold_flips() {
        // Angles of 14° at a and b: no sliver, but the other diagonal gives both triangles 38°.
        let (flipped, tris) = flip_wide_rhombus(0.25, 0.0);
        assert_eq!(flipped, 1);
        assert_eq!(tris, vec![[0, 3, 2], [1, 2, 3]]);
    }

    #[test]
    fn a_flip_that_raises_the_smallest_angle_by_a_tenth_of_a_degree_is_made_and_one_by_less_is_not()
    {
        // A flat, nearly cocircular quad: (a, b, c) has 16.70° at a and b; d far below, at
        // -3.30 the other diagonal gives 16.86° (+0.16°, refused by the 0.5° gain until
        // 2026-12-25), at -3.33 16.72° (+0.016°, under the gain).
        let quad = |below: f32| {
            [
                Vec3::new(-1.0, 0.0, 0.0),
                Vec3::new(1.0, 0.0, 0.0),
                Vec3::new(0.0, 0.3, 0.0),
                Vec3::new(0.0, -below, 0.0),
            ]
        };
        let pair = [[0, 1, 2], [1, 0, 3]];
        let (flipped, tris) = flip_mesh(&quad(3.30), &pair);
        assert_eq!(flipped, 1);
        assert_eq!(tris, vec![[0, 3, 2], [1, 2, 3]]);
        let (none, kept) = flip_mesh(&quad(3.33), &pair);
        assert_eq!(none, 0);
        assert_eq!(kept, vec![[0, 1, 2], [0, 3, 1]]);
    }

    #[test]
    fn a_poor_pair_whose_diagonals_are_an_eighth_of_the_edge_apart_flips() {
        // Angles of 19.5° at a and b, c and d 0.25 up as noise of a third of the spacing puts
        // them: the diagonals are an eighth of a–b apart (a tenth, the bound until 2026-12-25,
        // refused it), and the flip gives 27°.
        let (flipped, tris) = flip_wide_rhombus(0.25, 0.25);
        assert_eq!(flipped, 1);
        assert_eq!(tris, vec![[0, 3, 2], [1, 2, 3]]);
    }

    #[test]
    fn a_pair_across_a_right_angle_crease_keeps_its_corner() {
        // a–b on the crease of two faces at 90° (z = 0 and y = 0), c and d half the edge away:
        // the flip would cut the corner by 0.35 × the edge.
        let pos = [
            Vec3::new(-1.0, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
            Vec3::new(0.0, 0.0, -1.0),
        ];
        assert!(!moves_little(pos[0], pos[1], pos[2], pos[3]));
    }

    #[test]
    fn the_surface_moves_by_the_distance_between_the_diagonals() {
        let (a, b) = (Vec3::new(-1.0, 0.0, 0.0), Vec3::new(1.0, 0.0, 0.0));
        let at = |z: f32| (Vec3::new(0.0, 0.5, z), Vec3::new(0.0, -0.5, z));
        // |ab| = 2: up to 0.6 apart.
        for (lift, small) in [(0.0, true), (0.59, true), (-0.59, true), (0.61, false)] {
            let (c, d) = at(lift);
            assert_eq!(moves_little(a, b, c, d), small, "lift {lift}");
        }
    }
}
