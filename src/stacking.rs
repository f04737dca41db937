//! Stacked triangles: two triangles facing the same way that lie over one another, closer
//! than their size, without meeting.
//!
//! The intersection guard refuses triangles that meet; it cannot see two that overlap along
//! their normals a little apart. Such a pair is a pleat: where fronts meet on a curved part, a
//! long triangle (a chord, below the surface) and the triangles of another front (on it) can
//! cover the same spot, and the surface then runs over itself like a ramp. Each such pleat
//! leaves a pair of small loops beside it that no filler can close, since every triangle across
//! them meets the pleat (on a knotted tube: 12 loops, each beside one). Real surfaces do not
//! stack: two sides of a thin part face away from each other, and a crease folds by more than
//! the facing bound. So a new triangle may not lie over or under a nearby triangle that faces
//! within `FACING_DEG` of it and lies within `HEIGHT_RATIO` of its longest edge from its plane.

use glam::{Vec2, Vec3};

/// Largest angle (degrees) between the normals of two stacked triangles: the paper's smooth
/// fold. Past it the pair is a crease, or two sides of a thin part.
const FACING_DEG: f32 = 60.0;
/// How far from the first triangle's plane (in its longest edge) the second may lie to count as
/// stacked on it. A pleat's layers lie a small fraction of an edge apart: about the sag of a
/// chord below the surface, an eighth of an edge where the surface bends on a radius of one
/// edge. Farther apart, two same-facing layers are most often overlapping scans of one
/// surface, which the growth meshes as one where it can (raw bunny scans at 0.25: 3042 loops
/// but 7297 points unused, against 3249 and 6897 at 0.1; igea 1M: 5 and 6 loops).
const HEIGHT_RATIO: f32 = 0.1;
/// How deep (in the first triangle's longest edge) the two must overlap in the plane: triangles
/// that only touch, along an edge or at a corner, do not stack.
const MIN_OVERLAP_RATIO: f32 = 1e-3;

/// A triangle seen from above: what `stacked` needs of it, computed once for the many
/// triangles near it that it is tested against.
#[derive(Clone, Copy)]
pub(crate) struct Footprint {
    origin: Vec3,
    normal: Vec3,
    u: Vec3,
    v: Vec3,
    flat: [Vec2; 3],
    /// The bounding box of `flat`.
    flat_lo: Vec2,
    flat_hi: Vec2,
    /// `HEIGHT_RATIO` × the longest edge.
    height: f32,
    /// `MIN_OVERLAP_RATIO` × the longest edge.
    depth: f32,
}

impl Footprint {
    /// The footprint of triangle `p`; `None` if it is degenerate.
    pub(crate) fn of(p: [Vec3; 3]) -> Option<Footprint> {
        let normal = (p[1] - p[0]).cross(p[2] - p[0]).normalize_or_zero();
        if normal == Vec3::ZERO {
            return None;
        }
        let longest = (0..3)
            .map(|i| p[i].distance_squared(p[(i + 1) % 3]))
            .fold(0.0, f32::max)
            .sqrt();
        let (u, v) = normal.any_orthonormal_pair();
        let origin = p[0];
        let flat = p.map(|x| Vec2::new((x - origin).dot(u), (x - origin).dot(v)));
        let (flat_lo, flat_hi) = bounds(flat);
        Some(Footprint {
            origin,
            normal,
            u,
            v,
            flat,
            flat_lo,
            flat_hi,
            height: HEIGHT_RATIO * longest,
            depth: MIN_OVERLAP_RATIO * longest,
        })
    }

    /// Whether triangle `q`, of unit normal `q_normal`, is stacked on this one (see the
    /// module's doc).
    pub(crate) fn stacks_with(&self, q: [Vec3; 3], q_normal: Vec3) -> bool {
        if self.normal.dot(q_normal) < FACING_DEG.to_radians().cos() {
            return false;
        }
        if q.iter()
            .any(|&x| (x - self.origin).dot(self.normal).abs() > self.height)
        {
            return false;
        }
        let flat = q.map(|x| {
            let d = x - self.origin;
            Vec2::new(d.dot(self.u), d.dot(self.v))
        });
        // Most triangles that get this far are the patch's neighbours in its fans, beside it:
        // disjoint boxes are disjoint triangles, which some edge's axis separates, so the
        // separating axis test would say no.
        let (lo, hi) = bounds(flat);
        if lo.cmpgt(self.flat_hi).any() || hi.cmplt(self.flat_lo).any() {
            return false;
        }
        overlap_deeper_than(self.flat, flat, self.depth)
    }
}

/// The bounding box of a plane triangle.
fn bounds(t: [Vec2; 3]) -> (Vec2, Vec2) {
    (t[0].min(t[1]).min(t[2]), t[0].max(t[1]).max(t[2]))
}

/// Whether triangles `p` and `q` are stacked (see the module's doc); degenerate ones are not.
pub(crate) fn stacked(p: [Vec3; 3], q: [Vec3; 3]) -> bool {
    let m = (q[1] - q[0]).cross(q[2] - q[0]).normalize_or_zero();
    m != Vec3::ZERO && Footprint::of(p).is_some_and(|f| f.stacks_with(q, m))
}

/// Whether two plane triangles overlap by more than `depth` along every separating direction
/// their edges give (the separating axis test, with a margin).
fn overlap_deeper_than(a: [Vec2; 3], b: [Vec2; 3], depth: f32) -> bool {
    let span = |t: &[Vec2; 3], axis: Vec2| {
        let d = t.map(|x| x.dot(axis));
        (d[0].min(d[1]).min(d[2]), d[0].max(d[1]).max(d[2]))
    };
    for t in [&a, &b] {
        for i in 0..3 {
            let edge = t[(i + 1) % 3] - t[i];
            let axis = edge.perp().normalize_or_zero();
            if axis == Vec2::ZERO {
                return false;
            }
            let (alo, ahi) = span(&a, axis);
            let (blo, bhi) = span(&b, axis);
            if ahi.min(bhi) - alo.max(blo) <= depth {
                return false;
            }
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tri(a: [f32; 3], b: [f32; 3], c: [f32; 3]) -> [Vec3; 3] {
        [a, b, c].map(Vec3::from_array)
    }

    #[test]
    fn a_triangle_a_little_above_another_is_stacked_on_it() {
        let p = tri([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]);
        let q = tri([0.2, 0.2, 0.05], [1.2, 0.2, 0.1], [0.2, 1.2, 0.05]);
        assert!(stacked(p, q));
        assert!(stacked(q, p));
    }

    #[test]
    fn facing_away_far_above_or_beside_is_not_stacked() {
        let p = tri([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]);
        // The other side of a thin part: the same spot, facing away.
        let flipped = tri([0.2, 0.2, 0.05], [0.2, 1.2, 0.05], [1.2, 0.2, 0.05]);
        assert!(!stacked(p, flipped));
        // Another sheet, farther than a tenth of an edge.
        let far = tri([0.2, 0.2, 0.9], [1.2, 0.2, 0.9], [0.2, 1.2, 0.9]);
        assert!(!stacked(p, far));
        // Beside it, sharing an edge: the neighbour on a flat surface.
        let beside = tri([1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]);
        assert!(!stacked(p, beside));
        // Touching at a corner only.
        let corner = tri([1.0, 0.0, 0.0], [2.0, 0.0, 0.0], [1.0, 1.0, 0.0]);
        assert!(!stacked(p, corner));
    }

    #[test]
    fn a_fold_past_the_facing_bound_is_a_crease_not_a_stack() {
        let p = tri([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]);
        // Tilted by 70° about the x axis, over the same spot.
        let (s, c) = 70f32.to_radians().sin_cos();
        let q = tri(
            [0.1, 0.1, 0.01],
            [0.9, 0.1, 0.01],
            [0.1, 0.1 + 0.4 * c, 0.01 + 0.4 * s],
        );
        assert!(!stacked(p, q));
    }
}
