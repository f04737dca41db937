//! Seed triangles: the paper's extreme-point seed, and re-seeding when a front is exhausted.
//!
//! Candidates for P1 are visited in the paper's order — largest x, ties by largest y, then z —
//! skipping points already meshed or merged. P2 is the nearest free neighbour of P1 (the next
//! nearest when no P3 fits), P3 the free point of both neighbourhoods minimising |P1P3| + |P2P3|
//! that passes rules 2 and 3 against the edge P1P2 and the intersection guard. Once no seed
//! passes rule 2's band anywhere, a last sweep lifts its ceiling for points no front reached
//! (`try_stretched_seed`: rows of points farther apart than three steps have no seed in it).
//!
//! Orientation. The first seed sits on the convex hull, so "outward" is away from its
//! neighbours' centroid. A later seed takes the orientation of the nearest meshed neighbour's
//! triangle when there is one (so two fronts that meet agree and can be glued), and the same
//! centroid rule otherwise. Closed components are re-checked by signed volume at the end.

use crate::front::{Builder, PatchLimits};
use crate::mesh::NONE;
use glam::Vec3;
use rayon::prelude::*;

/// How many of P1's nearest free neighbours are tried as P2.
const MAX_P2_TRIES: usize = 3;

/// Points in the paper's seed order.
pub(crate) fn seed_order(pos: &[Vec3]) -> Vec<u32> {
    let mut order: Vec<u32> = (0..pos.len() as u32).collect();
    order.par_sort_unstable_by(|&a, &b| {
        let (p, q) = (pos[a as usize], pos[b as usize]);
        q.x.total_cmp(&p.x)
            .then(q.y.total_cmp(&p.y))
            .then(q.z.total_cmp(&p.z))
            .then(a.cmp(&b))
    });
    order
}

/// Tries to start a front at `p1`; adds the seed triangle and returns true on success.
pub(crate) fn try_seed(b: &mut Builder, p1: u32) -> bool {
    let band = b.rules.max_height;
    seed_within(b, p1, band)
}

/// Tries to start a front at `p1` where no neighbour is meshed yet, with P3 at any height
/// within the k-nearest radius (the seed's new edges stay between neighbours, see
/// `PatchLimits::edge_reach`). A sampling whose rows lie more than three times farther apart
/// than their points (the far ground of a terrestrial scan, where the rings of the scanner's
/// elevation steps spread with the square of the range) has no seed in the paper's band and
/// would stay bare; the pipeline tries these seeds once every seed in the band is taken, so
/// they start only where no front could reach. Beside the mesh such a seed would be a sliver
/// island in a hole the fronts left: refused.
pub(crate) fn try_stretched_seed(b: &mut Builder, p1: u32) -> bool {
    if b.nbrs.of(p1).iter().any(|&w| b.mesh.in_mesh(w)) {
        return false;
    }
    seed_within(b, p1, f32::INFINITY)
}

/// A seed at `p1` whose P3 lies within `max_height` × |P1P2| of the edge P1P2.
fn seed_within(b: &mut Builder, p1: u32, max_height: f32) -> bool {
    if !free(b, p1) || covered(b, p1) {
        return false;
    }
    let limits = PatchLimits {
        cos_fold: -1.0,
        max_secondary_angle: std::f32::consts::PI,
        guard_front_points: true,
        guard_points: true,
        wide_guard: false,
        guard_stacking: true,
        keep_layers_apart: true,
        edge_reach: 1.0,
        corners_in_sectors: true,
    };
    let p2s: Vec<u32> = b
        .nbrs
        .of(p1)
        .iter()
        .copied()
        .filter(|&j| free(b, j))
        .collect();
    // The paper moves on to the next P2 when no P3 fits; three tries are plenty where a seed is
    // possible at all, and keep the cost bounded on clouds with many unusable points.
    for &p2 in p2s.iter().take(MAX_P2_TRIES) {
        if try_seed_on(b, p1, p2, max_height, limits) {
            return true;
        }
    }
    false
}

/// Tries the seeds on edge P1P2 whose P3 lies within `max_height` × |P1P2| of it.
fn try_seed_on(b: &mut Builder, p1: u32, p2: u32, max_height: f32, limits: PatchLimits) -> bool {
    let pos = b.pos;
    let a = pos[p1 as usize];
    let bpos = pos[p2 as usize];
    let e = bpos - a;
    let len2 = e.length_squared();
    if len2 <= 0.0 {
        return false;
    }
    let mut third: Vec<(f32, u32)> = Vec::new();
    for &c in b.nbrs.of(p1).iter().chain(b.nbrs.of(p2).iter()) {
        if c == p1 || c == p2 || !free(b, c) || third.iter().any(|t| t.1 == c) {
            continue;
        }
        let pc = pos[c as usize];
        let t = (pc - a).dot(e) / len2;
        if !(-1e-5..=1.0 + 1e-5).contains(&t) {
            continue;
        }
        let h2 = ((pc - a) - e * t).length_squared();
        let (lo, hi) = (b.rules.min_height, max_height);
        if h2 < lo * lo * len2 || h2 > hi * hi * len2 {
            continue;
        }
        third.push((pc.distance(a) + pc.distance(bpos), c));
    }
    third.sort_unstable_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
    for &(_, p3) in third.iter().take(4) {
        let tri = orient(b, [p1, p2, p3]);
        if b.patch_is_valid(&[tri], limits) {
            b.add_patch(&[tri]);
            return true;
        }
    }
    false
}

/// A point that may be a seed's corner: alive and not in the mesh.
fn free(b: &Builder, i: u32) -> bool {
    b.alive[i as usize] && !b.mesh.in_mesh(i)
}

/// A point whose nearest neighbours include a closed-fan (interior) vertex lies on a surface
/// already meshed around it, not in an unreached region: a seed there would float as a
/// separate sliver over the mesh.
fn covered(b: &Builder, p: u32) -> bool {
    let row = b.nbrs.of(p);
    row[..row.len().min((b.nbrs.k / 4).max(3))]
        .iter()
        .any(|&w| b.mesh.is_interior(w))
}

fn orient(b: &Builder, t: [u32; 3]) -> [u32; 3] {
    let p = t.map(|i| b.pos[i as usize]);
    let n = (p[1] - p[0]).cross(p[2] - p[0]);
    // The nearest meshed neighbour's first triangle, if any.
    let meshed = t
        .iter()
        .flat_map(|&v| b.nbrs.of(v).iter().copied())
        .find(|&w| b.mesh.in_mesh(w));
    let agreement = match meshed.and_then(|w| b.mesh.triangles_at(w).next()) {
        Some(tri) if tri != NONE => {
            let reference = b.mesh.normals[tri as usize];
            let centre = b.mesh.tris[tri as usize]
                .iter()
                .fold(Vec3::ZERO, |s, &v| s + b.pos[v as usize])
                / 3.0;
            let towards = ((p[0] + p[1] + p[2]) / 3.0 - centre).normalize_or_zero();
            // Compare the normals with their components along the step from the meshed
            // triangle to the seed removed: across a fold (a 90° crease between two faces, where
            // the normals are perpendicular) what stays is the part both share — on a convex
            // crease both lean away from the step's direction, on a concave one both towards
            // it — so the seed agrees with its neighbour however sharp the crease. On a smooth
            // surface the step is tangent and this is the plain dot product.
            n.dot(reference) - n.dot(towards) * reference.dot(towards)
        }
        _ => {
            let row = b.nbrs.of(t[0]);
            let centroid = row.iter().fold(Vec3::ZERO, |s, &j| s + b.pos[j as usize])
                / row.len().max(1) as f32;
            let out = p[0] - centroid;
            n.dot(if out.length_squared() > 0.0 {
                out
            } else {
                Vec3::X
            })
        }
    };
    if agreement < 0.0 {
        [t[0], t[2], t[1]]
    } else {
        t
    }
}
