//! Closing the small holes a front leaves behind.
//!
//! The front stops where no candidate passes the rules; between fronts that met, that leaves
//! small loops of front edges with no free point inside. A loop of at most `max_hole_edges`
//! edges (and every 3-edge loop) is closed by clipping ears best-first: an ear (a, b, c) of
//! consecutive loop vertices is a patch like any other, checked for topology, folds against its
//! two neighbours and intersections, and scored by its smallest angle. Ears whose largest angle
//! exceeds `MAX_HOLE_ANGLE_DEG` are refused, which is also what keeps true boundaries open: the
//! loop around a real opening is long and nearly straight at every vertex, so it has no
//! acceptable ear, while a gap in the sampling is small and has.

use crate::Error;
use crate::front::{Builder, PatchLimits};
use crate::geometry::min_max_angle;
use crate::mesh::NONE;
use crate::progress::{Reporter, Stage};

const MAX_HOLE_ANGLE_DEG: f32 = 150.0;
/// Folds allowed between a hole triangle and its neighbours: looser than the growth rule, since
/// a hole on a curved part must bend to close.
const MAX_HOLE_FOLD_DEG: f32 = 80.0;

/// The vertices of every front loop, each loop in front order.
pub(crate) fn front_loops(b: &Builder) -> Vec<Vec<u32>> {
    let n = b.pos.len();
    let mut seen = vec![false; n];
    let mut loops = Vec::new();
    for s in 0..n as u32 {
        if seen[s as usize] || !b.mesh.on_front(s) {
            continue;
        }
        let mut lp = Vec::new();
        let mut v = s;
        while v != NONE && !seen[v as usize] {
            seen[v as usize] = true;
            lp.push(v);
            v = b.mesh.next[v as usize];
        }
        loops.push(lp);
    }
    loops
}

/// Closes the loops it can; returns how many were closed completely.
pub(crate) fn close_holes(
    b: &mut Builder,
    max_edges: usize,
    rep: &mut Reporter,
) -> Result<usize, Error> {
    let mut closed = 0;
    let loops = front_loops(b);
    let count = loops.len();
    for (i, lp) in loops.into_iter().enumerate() {
        if i % 64 == 0 {
            rep.tick(Stage::Holes, i as f32 / count as f32)?;
        }
        if lp.len() <= max_edges.max(3) && (fill_around_a_point(b, &lp) || close_loop(b, lp)) {
            closed += 1;
        }
    }
    Ok(closed)
}

/// A hole the front closed around a point it could not use (too close to an edge for rule 2)
/// is filled by the fan from that point, which puts the point in the mesh.
fn fill_around_a_point(b: &mut Builder, lp: &[u32]) -> bool {
    let centre = lp
        .iter()
        .fold(glam::Vec3::ZERO, |s, &v| s + b.pos[v as usize])
        / lp.len() as f32;
    let mut inner: Vec<(f32, u32)> = lp
        .iter()
        .flat_map(|&v| b.nbrs.of(v).iter().copied())
        .filter(|&x| b.alive[x as usize] && !b.mesh.in_mesh(x))
        .map(|x| (b.pos[x as usize].distance_squared(centre), x))
        .collect();
    inner.sort_unstable_by(|p, q| p.0.total_cmp(&q.0).then(p.1.cmp(&q.1)));
    inner.dedup_by_key(|e| e.1);
    let limits = hole_limits();
    for &(_, x) in inner.iter().take(3) {
        let fan: Vec<[u32; 3]> = (0..lp.len())
            .map(|i| [lp[i], lp[(i + 1) % lp.len()], x])
            .collect();
        if b.patch_is_valid(&fan, limits) {
            b.add_patch(&fan);
            return true;
        }
    }
    false
}

fn hole_limits() -> PatchLimits {
    PatchLimits {
        cos_fold: MAX_HOLE_FOLD_DEG.to_radians().cos(),
        max_secondary_angle: std::f32::consts::PI,
    }
}

fn close_loop(b: &mut Builder, mut lp: Vec<u32>) -> bool {
    let limits = hole_limits();
    let max_angle = MAX_HOLE_ANGLE_DEG.to_radians();
    while lp.len() >= 3 {
        if lp.len() == 3 {
            let t = [lp[0], lp[1], lp[2]];
            return b.patch_is_valid(&[t], limits) && {
                b.add_patch(&[t]);
                true
            };
        }
        let len = lp.len();
        let mut ears: Vec<(f32, usize)> = (0..len)
            .filter_map(|i| {
                let t = [lp[(i + len - 1) % len], lp[i], lp[(i + 1) % len]];
                let p = t.map(|v| b.pos[v as usize]);
                let (lo, hi) = min_max_angle(p[0], p[1], p[2]);
                (hi <= max_angle).then_some((lo, i))
            })
            .collect();
        ears.sort_unstable_by(|x, y| y.0.total_cmp(&x.0).then(x.1.cmp(&y.1)));
        let mut clipped = false;
        for &(_, i) in &ears {
            let t = [lp[(i + len - 1) % len], lp[i], lp[(i + 1) % len]];
            if b.patch_is_valid(&[t], limits) {
                b.add_patch(&[t]);
                lp.remove(i);
                clipped = true;
                break;
            }
        }
        if !clipped {
            return false;
        }
    }
    false
}
