//! Small geometric predicates the rules and the intersection guard are built from.
//!
//! Positions are f32 (centred, see `cloud`); the predicates that decide intersections promote to
//! f64 so that triangles a few ulps apart are still told apart, and every "touching" case is
//! answered as intersecting: the guard must be conservative, a refused candidate costs a little
//! quality while an accepted overlap breaks the mesh.

use glam::{DVec3, Vec3};

/// Unit normal of triangle (a, b, c) by the right-hand rule; zero for a degenerate triangle.
pub(crate) fn triangle_normal(a: Vec3, b: Vec3, c: Vec3) -> Vec3 {
    (b - a).cross(c - a).normalize_or_zero()
}

/// Angle at vertex `at` of the triangle (at, p, q), in radians.
pub(crate) fn angle_at(at: Vec3, p: Vec3, q: Vec3) -> f32 {
    let (u, v) = (p - at, q - at);
    let denom = (u.length_squared() * v.length_squared()).sqrt();
    if denom <= 0.0 {
        return 0.0;
    }
    acos_approx(u.dot(v) / denom)
}

/// arccos to within 2e-7 rad (Abramowitz and Stegun 4.4.46, 7th degree), without the libm
/// call: the rules score tens of candidates per triangle and the angles only rank them or
/// compare them with bounds given in whole degrees.
// The coefficients are written as published, beyond f32's precision.
#[allow(clippy::excessive_precision)]
pub(crate) fn acos_approx(x: f32) -> f32 {
    let x = x.clamp(-1.0, 1.0);
    let a = x.abs();
    let p = ((((((-0.001_262_491_1 * a + 0.006_670_090_1) * a - 0.017_088_125_6) * a
        + 0.030_891_881_0)
        * a
        - 0.050_174_304_6)
        * a
        + 0.088_978_987_4)
        * a
        - 0.214_598_801_6)
        * a
        + 1.570_796_305_0;
    let r = (1.0 - a).sqrt() * p;
    if x < 0.0 { std::f32::consts::PI - r } else { r }
}

/// The smallest and the largest angle of triangle (a, b, c), in radians.
pub(crate) fn min_max_angle(a: Vec3, b: Vec3, c: Vec3) -> (f32, f32) {
    let x = angle_at(a, b, c);
    let y = angle_at(b, c, a);
    let z = std::f32::consts::PI - x - y;
    (x.min(y).min(z), x.max(y).max(z))
}

/// The smallest angle of the triangles `tris` over `pos` (radians; infinite for none).
pub(crate) fn smallest_angle(tris: &[[u32; 3]], pos: &[Vec3]) -> f32 {
    tris.iter()
        .map(|t| {
            let p = t.map(|v| pos[v as usize]);
            min_max_angle(p[0], p[1], p[2]).0
        })
        .fold(f32::INFINITY, f32::min)
}

/// Counter-clockwise angle in [0, 2π) from `from` to `to` around `axis`, both projected onto
/// the plane normal to `axis`.
pub(crate) fn ccw_angle(from: Vec3, to: Vec3, axis: Vec3) -> f32 {
    let a = from - axis * axis.dot(from);
    let b = to - axis * axis.dot(to);
    let ang = a.cross(b).dot(axis).atan2(a.dot(b));
    if ang < 0.0 {
        ang + std::f32::consts::TAU
    } else {
        ang
    }
}

/// A pseudo-angle in [0, 4) that orders directions around `axis` exactly as [`ccw_angle`]
/// does (0 at `from`, 1 at a right angle, 2 opposite, 3 at three right angles), from ratios of
/// the dot and cross products instead of an arctangent. Near 0 it grows like the angle in
/// radians, elsewhere at between half and the full rate. For comparisons only.
pub(crate) fn ccw_pseudo_angle(from: Vec3, to: Vec3, axis: Vec3) -> f32 {
    let a = from - axis * axis.dot(from);
    let b = to - axis * axis.dot(to);
    let (x, y) = (a.dot(b), a.cross(b).dot(axis));
    if x == 0.0 && y == 0.0 {
        return 0.0;
    }
    if y >= 0.0 {
        if x >= 0.0 {
            y / (x + y)
        } else {
            1.0 - x / (y - x)
        }
    } else if x < 0.0 {
        2.0 + y / (x + y)
    } else {
        3.0 + x / (x - y)
    }
}

fn d(v: Vec3) -> DVec3 {
    v.as_dvec3()
}

/// The corners two triangles share, as (corner in `a`, corner in `b`) pairs, by vertex index.
pub(crate) fn shared_corners(a: &[u32; 3], b: &[u32; 3]) -> SharedCorners {
    let mut shared = SharedCorners {
        pairs: [(0, 0); 3],
        len: 0,
    };
    for (i, x) in a.iter().enumerate() {
        if let Some(j) = b.iter().position(|y| y == x) {
            shared.pairs[shared.len] = (i, j);
            shared.len += 1;
        }
    }
    shared
}

/// Up to three (corner in a, corner in b) pairs, without a heap allocation: the guard asks for
/// them for every pair of triangles it tests.
pub(crate) struct SharedCorners {
    pairs: [(usize, usize); 3],
    len: usize,
}

impl std::ops::Deref for SharedCorners {
    type Target = [(usize, usize)];
    fn deref(&self) -> &[(usize, usize)] {
        &self.pairs[..self.len]
    }
}

/// Whether triangles `a` and `b`, meeting at most in one shared corner, are clearly apart: the
/// corners of one that the other lacks lie on one side of the other's plane, by a margin far
/// above the rounding of the f32 copies. Then they meet at most in that corner, and the f64
/// test ([`triangles_intersect_f64`]) would say so too: this is its cheap first step for the
/// many neighbours of a new triangle that sit beside it on a curved surface. It never decides
/// pairs that share an edge (the f64 test refuses folds of under half a degree there).
pub(crate) fn clearly_apart(a: [Vec3; 3], b: [Vec3; 3], shared: &[(usize, usize)]) -> bool {
    if shared.len() > 1 {
        return false;
    }
    let lo = a[0].min(a[1]).min(a[2]).min(b[0]).min(b[1]).min(b[2]);
    let hi = a[0].max(a[1]).max(a[2]).max(b[0]).max(b[1]).max(b[2]);
    let size = (hi - lo).max_element();
    let magnitude = lo.abs().max(hi.abs()).max_element();
    // Relative to the triangles' size, and well above the f32 rounding of their coordinates.
    let margin = 1e-5 * size + 64.0 * f32::EPSILON * magnitude;
    let one_side = |p: [Vec3; 3], t: [Vec3; 3], skip: Option<usize>| {
        let n = (p[1] - p[0]).cross(p[2] - p[0]);
        let tol = n.length() * margin;
        let (mut above, mut below) = (true, true);
        for (i, &x) in t.iter().enumerate() {
            if Some(i) == skip {
                continue;
            }
            let d = n.dot(x - p[0]);
            above &= d > tol;
            below &= d < -tol;
        }
        tol > 0.0 && (above || below)
    };
    let (in_a, in_b) = match shared.first() {
        Some(&(i, j)) => (Some(i), Some(j)),
        None => (None, None),
    };
    one_side(a, b, in_b) || one_side(b, a, in_a)
}

/// Relative tolerance of the f64 predicates, against the squared scale of the triangles.
const EPS: f64 = 1e-10;

/// Whether triangles `a` and `b` intersect other than in the vertices (given by index) they
/// share. `shared` lists pairs (i, j) with `a[i] == b[j]` as mesh vertices.
pub(crate) fn triangles_intersect(a: [Vec3; 3], b: [Vec3; 3], shared: &[(usize, usize)]) -> bool {
    triangles_intersect_f64(a.map(d), b.map(d), shared)
}

/// `triangles_intersect` on f64 corners (the growth's guard passes the caller's coordinates:
/// a contact that is exact in the file must not be separated by the rounding of the centred
/// f32 copy the rest of the geometry uses).
///
/// The answer does not depend on which triangle comes first: the tests below scale their
/// tolerances by one triangle's size and project by its normal, so a contact at the tolerance
/// could pass as `(a, b)` and fail as `(b, a)`, and the guard, which puts the new triangle
/// first, admitted pairs a check over the finished mesh then found touching (a raw scan's
/// fill). The pair is put in a fixed order first.
pub(crate) fn triangles_intersect_f64(
    a: [DVec3; 3],
    b: [DVec3; 3],
    shared: &[(usize, usize)],
) -> bool {
    if comes_before(&b, &a) {
        let mut swapped = [(0, 0); 3];
        for (s, &(i, j)) in swapped.iter_mut().zip(shared) {
            *s = (j, i);
        }
        return intersect_in_order(b, a, &swapped[..shared.len().min(3)]);
    }
    intersect_in_order(a, b, shared)
}

/// A total order on triangles by their corners' coordinates.
fn comes_before(a: &[DVec3; 3], b: &[DVec3; 3]) -> bool {
    let (ca, cb) = (a.map(|p| p.to_array()), b.map(|p| p.to_array()));
    ca.iter()
        .flatten()
        .zip(cb.iter().flatten())
        .map(|(x, y)| x.total_cmp(y))
        .find(|o| o.is_ne())
        .is_some_and(|o| o.is_lt())
}

fn intersect_in_order(a: [DVec3; 3], b: [DVec3; 3], shared: &[(usize, usize)]) -> bool {
    match shared.len() {
        0 => disjoint_triangles_intersect(a, b),
        1 => vertex_sharing_triangles_overlap(a, b, shared[0]),
        2 => edge_sharing_triangles_fold(a, b, shared),
        _ => true, // the same three vertices: a duplicate face
    }
}

fn scale2(a: &[DVec3; 3], b: &[DVec3; 3]) -> f64 {
    let mut m = 0.0f64;
    for p in a.iter().chain(b.iter()) {
        for q in a.iter() {
            m = m.max((*p - *q).length_squared());
        }
    }
    m.max(f64::MIN_POSITIVE)
}

/// Signed distances (times |n|) of the points of `t` to the plane of `p`.
fn plane_side(p: &[DVec3; 3], t: &[DVec3; 3]) -> (DVec3, [f64; 3]) {
    let n = (p[1] - p[0]).cross(p[2] - p[0]);
    (
        n,
        [n.dot(t[0] - p[0]), n.dot(t[1] - p[0]), n.dot(t[2] - p[0])],
    )
}

fn same_strict_side(s: [f64; 3], tol: f64) -> bool {
    (s[0] > tol && s[1] > tol && s[2] > tol) || (s[0] < -tol && s[1] < -tol && s[2] < -tol)
}

/// Möller's interval test, with a 2D fallback for (near-)coplanar pairs.
fn disjoint_triangles_intersect(a: [DVec3; 3], b: [DVec3; 3]) -> bool {
    let s2 = scale2(&a, &b);
    let (nb, da) = plane_side(&b, &a);
    let tol_b = EPS * s2 * nb.length().max(f64::MIN_POSITIVE);
    if same_strict_side(da, tol_b) {
        return false;
    }
    let (na, db) = plane_side(&a, &b);
    let tol_a = EPS * s2 * na.length().max(f64::MIN_POSITIVE);
    if same_strict_side(db, tol_a) {
        return false;
    }
    let coplanar = da.iter().all(|x| x.abs() <= tol_b) || db.iter().all(|x| x.abs() <= tol_a);
    if coplanar {
        return coplanar_triangles_intersect(a, b, na);
    }
    let dir = na.cross(nb);
    let ia = interval_on_line(&a, da, dir);
    let ib = interval_on_line(&b, db, dir);
    match (ia, ib) {
        (Some((a0, a1)), Some((b0, b1))) => {
            let tol = EPS.sqrt() * s2.sqrt() * dir.length();
            a0 <= b1 + tol && b0 <= a1 + tol
        }
        _ => false,
    }
}

/// The interval of the line `dir` covered by triangle `t`, whose vertices have signed distances
/// `s` to the other plane.
fn interval_on_line(t: &[DVec3; 3], s: [f64; 3], dir: DVec3) -> Option<(f64, f64)> {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    let mut any = false;
    for i in 0..3 {
        let j = (i + 1) % 3;
        let (si, sj) = (s[i], s[j]);
        if si == 0.0 {
            let x = dir.dot(t[i]);
            lo = lo.min(x);
            hi = hi.max(x);
            any = true;
        }
        if (si < 0.0 && sj > 0.0) || (si > 0.0 && sj < 0.0) {
            let p = t[i] + (t[j] - t[i]) * (si / (si - sj));
            let x = dir.dot(p);
            lo = lo.min(x);
            hi = hi.max(x);
            any = true;
        }
    }
    any.then_some((lo, hi))
}

/// Drops the axis where the normal is largest, so the 2D shapes keep their area.
fn project(n: DVec3) -> impl Fn(DVec3) -> (f64, f64) {
    let a = n.abs();
    move |p: DVec3| {
        if a.x >= a.y && a.x >= a.z {
            (p.y, p.z)
        } else if a.y >= a.z {
            (p.z, p.x)
        } else {
            (p.x, p.y)
        }
    }
}

fn orient2(a: (f64, f64), b: (f64, f64), c: (f64, f64)) -> f64 {
    (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0)
}

/// Whether segments pq and rs meet, touching included (`tol` is the orientation tolerance).
/// Collinear segments meet only where their extents overlap: two edges along one straight line
/// (points probed along a CAD part's edge, a grid's rows) are apart when their intervals are.
fn segments_meet_2d(p: (f64, f64), q: (f64, f64), r: (f64, f64), s: (f64, f64), tol: f64) -> bool {
    let d1 = orient2(p, q, r);
    let d2 = orient2(p, q, s);
    let d3 = orient2(r, s, p);
    let d4 = orient2(r, s, q);
    if d1.abs() <= tol && d2.abs() <= tol {
        // r and s on the line pq: compare extents along its longer axis.
        let along = |a: (f64, f64)| {
            if (q.0 - p.0).abs() >= (q.1 - p.1).abs() {
                a.0
            } else {
                a.1
            }
        };
        let (lo1, hi1) = min_max(along(p), along(q));
        let (lo2, hi2) = min_max(along(r), along(s));
        let slack = tol / (q.0 - p.0).hypot(q.1 - p.1).max(f64::MIN_POSITIVE);
        return lo1 <= hi2 + slack && lo2 <= hi1 + slack;
    }
    ((d1 >= -tol && d2 <= tol) || (d1 <= tol && d2 >= -tol))
        && ((d3 >= -tol && d4 <= tol) || (d3 <= tol && d4 >= -tol))
}

fn min_max(a: f64, b: f64) -> (f64, f64) {
    if a <= b { (a, b) } else { (b, a) }
}

fn inside_2d(p: (f64, f64), t: [(f64, f64); 3], tol: f64) -> bool {
    let o = orient2(t[0], t[1], t[2]);
    let sgn = if o >= 0.0 { 1.0 } else { -1.0 };
    (0..3).all(|i| sgn * orient2(t[i], t[(i + 1) % 3], p) > -tol)
}

fn coplanar_triangles_intersect(a: [DVec3; 3], b: [DVec3; 3], n: DVec3) -> bool {
    let pr = project(n);
    let a2 = [pr(a[0]), pr(a[1]), pr(a[2])];
    let b2 = [pr(b[0]), pr(b[1]), pr(b[2])];
    let tol = EPS * scale2(&a, &b);
    for i in 0..3 {
        for j in 0..3 {
            if segments_meet_2d(a2[i], a2[(i + 1) % 3], b2[j], b2[(j + 1) % 3], tol) {
                return true;
            }
        }
    }
    a2.iter().any(|&p| inside_2d(p, b2, tol)) || b2.iter().any(|&p| inside_2d(p, a2, tol))
}

/// Triangles meeting in one vertex overlap when, along the line where their planes meet, the
/// pieces of both that leave the shared vertex point the same way (or, coplanar, when their
/// corners at the shared vertex overlap).
fn vertex_sharing_triangles_overlap(
    a: [DVec3; 3],
    b: [DVec3; 3],
    (ia, ib): (usize, usize),
) -> bool {
    let s = a[ia];
    let a1 = a[(ia + 1) % 3];
    let a2 = a[(ia + 2) % 3];
    let b1 = b[(ib + 1) % 3];
    let b2 = b[(ib + 2) % 3];
    let s2 = scale2(&a, &b);
    let na = (a1 - s).cross(a2 - s);
    let nb = (b1 - s).cross(b2 - s);
    let tol_a = EPS * s2 * na.length().max(f64::MIN_POSITIVE);
    let tol_b = EPS * s2 * nb.length().max(f64::MIN_POSITIVE);
    let (da1, da2) = (nb.dot(a1 - s), nb.dot(a2 - s));
    let (db1, db2) = (na.dot(b1 - s), na.dot(b2 - s));
    let a_flat = da1.abs() <= tol_b && da2.abs() <= tol_b;
    let b_flat = db1.abs() <= tol_a && db2.abs() <= tol_a;
    if a_flat || b_flat {
        return coplanar_corners_overlap(s, [a1, a2], [b1, b2], na);
    }
    // The piece of A in B's plane: from s to where a1-a2 crosses it (if it does).
    let piece = |p1: DVec3, p2: DVec3, d1: f64, d2: f64, tol: f64| -> Option<DVec3> {
        if (d1 > tol && d2 > tol) || (d1 < -tol && d2 < -tol) {
            return None;
        }
        if d1.abs() <= tol {
            return Some(p1);
        }
        if d2.abs() <= tol {
            return Some(p2);
        }
        Some(p1 + (p2 - p1) * (d1 / (d1 - d2)))
    };
    let (Some(pa), Some(pb)) = (
        piece(a1, a2, da1, da2, tol_b),
        piece(b1, b2, db1, db2, tol_a),
    ) else {
        return false;
    };
    let (va, vb) = (pa - s, pb - s);
    va.dot(vb) > EPS * s2
}

fn coplanar_corners_overlap(s: DVec3, a: [DVec3; 2], b: [DVec3; 2], n: DVec3) -> bool {
    let pr = project(n);
    let (s2, a1, a2, b1, b2) = (pr(s), pr(a[0]), pr(a[1]), pr(b[0]), pr(b[1]));
    let tol = 1e-12;
    // Strictly inside the corner (s; p, q), orientation-independent.
    let in_corner = |x: (f64, f64), p: (f64, f64), q: (f64, f64)| -> bool {
        let o = orient2(s2, p, q);
        let sgn = if o >= 0.0 { 1.0 } else { -1.0 };
        sgn * orient2(s2, p, x) > tol && sgn * orient2(s2, x, q) > tol
    };
    let dir = |x: (f64, f64)| {
        let v = (x.0 - s2.0, x.1 - s2.1);
        let l = (v.0 * v.0 + v.1 * v.1).sqrt().max(f64::MIN_POSITIVE);
        (v.0 / l, v.1 / l)
    };
    let same_ray = |p: (f64, f64), q: (f64, f64)| {
        let (u, v) = (dir(p), dir(q));
        u.0 * v.0 + u.1 * v.1 > 1.0 - 1e-12
    };
    in_corner(b1, a1, a2)
        || in_corner(b2, a1, a2)
        || in_corner(a1, b1, b2)
        || in_corner(a2, b1, b2)
        || (same_ray(a1, b1) && same_ray(a2, b2))
        || (same_ray(a1, b2) && same_ray(a2, b1))
    // A ray of one inside the other's corner from the same side also shows as a shared ray
    // plus an inner ray; the cases above catch it.
}

/// Triangles sharing an edge intersect only when they fold onto each other: (near-)coplanar with
/// their third vertices on the same side of the edge.
fn edge_sharing_triangles_fold(a: [DVec3; 3], b: [DVec3; 3], shared: &[(usize, usize)]) -> bool {
    let (i0, j0) = shared[0];
    let (i1, _) = shared[1];
    let ia = 3 - i0 - i1;
    let jb = 3 - j0 - shared[1].1;
    let (s, t) = (a[i0], a[i1]);
    let (pa, pb) = (a[ia], b[jb]);
    let e = t - s;
    let na = e.cross(pa - s);
    let nb = e.cross(pb - s);
    // Same side and nearly parallel: the dihedral angle is under ~0.5 degrees.
    let cos = na.dot(nb) / (na.length() * nb.length()).max(f64::MIN_POSITIVE);
    cos > 0.99996
}

#[cfg(test)]
mod tests {

    #[test]
    fn the_pseudo_angle_orders_directions_as_the_angle_does() {
        let axis = Vec3::new(0.3, -0.2, 0.93).normalize();
        let from = Vec3::new(1.0, 0.4, -0.1);
        let mut state = 7u64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 40) as f32 / (1u64 << 24) as f32 * 2.0 - 1.0
        };
        let mut pairs: Vec<(f32, f32)> = (0..2000)
            .map(|_| {
                let to = Vec3::new(next(), next(), next());
                (ccw_angle(from, to, axis), ccw_pseudo_angle(from, to, axis))
            })
            .collect();
        pairs.sort_by(|p, q| p.0.total_cmp(&q.0));
        for w in pairs.windows(2) {
            assert!(w[0].1 <= w[1].1, "{w:?}");
        }
        assert!(pairs.iter().all(|&(_, p)| (0.0..4.0).contains(&p)));
        let quarter = ccw_pseudo_angle(Vec3::X, Vec3::Y, Vec3::Z);
        let half = ccw_pseudo_angle(Vec3::X, -Vec3::X, Vec3::Z);
        let three = ccw_pseudo_angle(Vec3::X, -Vec3::Y, Vec3::Z);
        assert_eq!((quarter, half, three), (1.0, 2.0, 3.0));
    }

    #[test]
    fn the_arccos_approximation_is_within_a_microradian() {
        let worst = (0..=20_000)
            .map(|i| -1.0 + i as f32 / 10_000.0)
            .map(|x: f32| (acos_approx(x) as f64 - (x as f64).clamp(-1.0, 1.0).acos()).abs())
            .fold(0.0f64, f64::max);
        assert!(worst < 1e-6, "worst error {worst}");
    }

    use super::*;

    fn v(x: f32, y: f32, z: f32) -> Vec3 {
        Vec3::new(x, y, z)
    }

    #[test]
    fn crossing_triangles_intersect_and_separated_ones_do_not() {
        let a = [v(0., 0., 0.), v(2., 0., 0.), v(0., 2., 0.)];
        let b = [v(0.5, 0.5, -1.), v(0.5, 0.5, 1.), v(1.5, 1.5, 0.3)];
        assert!(triangles_intersect(a, b, &[]));
        let c = [v(0., 0., 1.), v(2., 0., 1.), v(0., 2., 1.)];
        assert!(!triangles_intersect(a, c, &[]));
    }

    #[test]
    fn the_answer_does_not_depend_on_which_triangle_comes_first() {
        // Two triangles of a raw scan's fill (centred coordinates) whose edges pass within the
        // tolerance of each other: as (new, old) the guard admitted them, as (old, new) the
        // check over the finished mesh found them touching.
        let a = [
            v(-0.0060340837, 0.058742896, -0.017926786),
            v(-0.0060370117, 0.058176324, -0.017863173),
            v(-0.0068407133, 0.058824748, -0.018512148),
        ];
        let b = [
            v(-0.0064092763, 0.059137747, -0.017696522),
            v(-0.0064373985, 0.05878383, -0.018219467),
            v(-0.0057913624, 0.058923483, -0.018499717),
        ];
        assert_eq!(
            triangles_intersect(a, b, &[]),
            triangles_intersect(b, a, &[])
        );
        // Sharing a corner: the shared pair turns round with the triangles.
        let c = [
            v(-0.0064, 0.0591, -0.0177),
            a[0],
            v(-0.0058, 0.0589, -0.0185),
        ];
        assert_eq!(
            triangles_intersect(a, c, &[(0, 1)]),
            triangles_intersect(c, a, &[(1, 0)])
        );
    }

    #[test]
    fn coplanar_overlap_is_found() {
        let a = [v(0., 0., 0.), v(2., 0., 0.), v(0., 2., 0.)];
        let b = [v(0.2, 0.2, 0.), v(1., 0.2, 0.), v(0.2, 1., 0.)];
        assert!(triangles_intersect(a, b, &[]));
        let far = [v(5., 5., 0.), v(6., 5., 0.), v(5., 6., 0.)];
        assert!(!triangles_intersect(a, far, &[]));
    }

    /// Coplanar triangles with edges on one straight line (points along a cube's edge) are
    /// apart when those edges are, touch when the edges touch, overlap when they overlap.
    #[test]
    fn coplanar_triangles_with_collinear_edges_meet_only_where_the_edges_do() {
        let a = [v(0., 0., 0.), v(1., 0., 0.), v(0.3, 1., 0.)];
        let apart = [v(2., 0., 0.), v(3., 0., 0.), v(2.5, 1., 0.)];
        assert!(!triangles_intersect(a, apart, &[]));
        let below = [v(2., 0., 0.), v(3., 0., 0.), v(2.5, -1., 0.)];
        assert!(!triangles_intersect(a, below, &[]));
        // Corners at one spot without a shared vertex: a contact, hence an intersection.
        let touching = [v(1., 0., 0.), v(3., 0., 0.), v(2.5, -1., 0.)];
        assert!(triangles_intersect(a, touching, &[]));
        let overlapping = [v(0.5, 0., 0.), v(2., 0., 0.), v(1.5, 1., 0.)];
        assert!(triangles_intersect(a, overlapping, &[]));
        // Along a line the projection does not keep axis-aligned.
        let r = |p: Vec3| v(p.x * 0.6 - p.y * 0.8, p.x * 0.8 + p.y * 0.6, 0.7 * p.x);
        assert!(!triangles_intersect(a.map(r), apart.map(r), &[]));
        assert!(triangles_intersect(a.map(r), overlapping.map(r), &[]));
    }

    #[test]
    fn fan_neighbours_sharing_a_vertex_do_not_intersect() {
        let s = v(0., 0., 0.);
        let a = [s, v(1., 0., 0.), v(0., 1., 0.)];
        let b = [s, v(0., 1., 0.1), v(-1., 0., 0.)];
        assert!(!triangles_intersect(a, b, &[(0, 0)]));
        // A triangle through the shared vertex that cuts into the other one.
        let c = [s, v(0.5, 0.5, 1.0), v(0.5, 0.5, -1.0)];
        assert!(triangles_intersect(a, c, &[(0, 0)]));
        // Coplanar overlapping corners.
        let d = [s, v(1., 1., 0.), v(1., 0.2, 0.)];
        assert!(triangles_intersect(a, d, &[(0, 0)]));
    }

    #[test]
    fn edge_neighbours_fold_only_when_flat_on_the_same_side() {
        let a = [v(0., 0., 0.), v(1., 0., 0.), v(0.5, 1., 0.)];
        let opposite = [v(1., 0., 0.), v(0., 0., 0.), v(0.5, -1., 0.)];
        assert!(!triangles_intersect(a, opposite, &[(0, 1), (1, 0)]));
        let folded = [v(1., 0., 0.), v(0., 0., 0.), v(0.3, 0.8, 0.)];
        assert!(triangles_intersect(a, folded, &[(0, 1), (1, 0)]));
    }

    #[test]
    fn angles_of_a_right_triangle() {
        let (lo, hi) = min_max_angle(v(0., 0., 0.), v(1., 0., 0.), v(0., 1., 0.));
        assert!((lo - std::f32::consts::FRAC_PI_4).abs() < 1e-5);
        assert!((hi - std::f32::consts::FRAC_PI_2).abs() < 1e-5);
    }
}

#[cfg(test)]
mod ground_truth_tests {
    use super::*;

    /// Reads a binary little-endian PLY with float x y z first and a uchar/int face list.
    pub(crate) fn read_mesh(path: &str) -> Option<(Vec<Vec3>, Vec<[u32; 3]>)> {
        let data = std::fs::read(path).ok()?;
        let end = data.windows(11).position(|w| w == b"end_header\n")? + 11;
        let header = std::str::from_utf8(&data[..end]).ok()?;
        let (mut nv, mut nf, mut props, mut in_v) = (0usize, 0usize, 0usize, false);
        for line in header.lines() {
            let w: Vec<&str> = line.split_whitespace().collect();
            if w.first() == Some(&"element") {
                in_v = w[1] == "vertex";
                if in_v {
                    nv = w[2].parse().ok()?;
                } else if w[1] == "face" {
                    nf = w[2].parse().ok()?;
                }
            } else if w.first() == Some(&"property") && in_v {
                props += 1;
            }
        }
        let f = |o: usize| f32::from_le_bytes(data[o..o + 4].try_into().unwrap());
        let v = (0..nv).map(|i| {
            let o = end + i * props * 4;
            Vec3::new(f(o), f(o + 4), f(o + 8))
        });
        let v: Vec<Vec3> = v.collect();
        let mut o = end + nv * props * 4;
        let mut t = Vec::new();
        for _ in 0..nf {
            let c = data[o] as usize;
            let idx: Vec<u32> = (0..c)
                .map(|k| {
                    i32::from_le_bytes(data[o + 1 + 4 * k..o + 5 + 4 * k].try_into().unwrap())
                        as u32
                })
                .collect();
            o += 1 + 4 * c;
            if c == 3 {
                t.push([idx[0], idx[1], idx[2]]);
            }
        }
        Some((v, t))
    }

    #[test]
    fn a_clean_ground_truth_mesh_has_no_intersecting_neighbours() {
        for name in ["paper_ball_441_gt"] {
            let path = format!("../shared/data/{name}.ply");
            let Some((v, t)) = read_mesh(&path) else {
                eprintln!("SKIPPED: {path} not found");
                continue;
            };
            let mut bad = 0;
            for i in 0..t.len() {
                for j in i + 1..t.len() {
                    let (a, b) = (t[i], t[j]);
                    let shared = shared_corners(&a, &b);
                    let pa = a.map(|k| v[k as usize]);
                    let pb = b.map(|k| v[k as usize]);
                    // The Beethoven truth repeats vertices under other indices and has a few
                    // zero-area faces: neither can occur in our meshes.
                    let flat = |p: [Vec3; 3]| triangle_normal(p[0], p[1], p[2]) == Vec3::ZERO;
                    let aliased = pa.iter().any(|x| pb.contains(x)) && shared.is_empty();
                    if flat(pa) || flat(pb) || aliased {
                        continue;
                    }
                    if triangles_intersect(pa, pb, &shared) {
                        bad += 1;
                        if bad < 5 {
                            eprintln!("{name}: {a:?} {b:?} shared {:?}", &shared[..]);
                        }
                    }
                }
            }
            assert_eq!(bad, 0, "{name}");
        }
    }
}

#[cfg(test)]
mod regression_tests {
    use super::*;

    #[test]
    fn overlapping_fan_triangles_on_a_sphere_grid() {
        let p362 = Vec3::new(0.47552827, 0.3454915, 0.809017);
        let p363 = Vec3::new(0.3454915, 0.47552827, 0.809017);
        let p330 = Vec3::new(0.18163563, 0.559017, 0.809017);
        let p359 = Vec3::new(0.36728603, 0.26684892, 0.8910065);
        let p326 = Vec3::new(0.26684892, 0.36728603, 0.8910065);
        // B lies under A as a chord of the sphere: they do not intersect, they fold. The
        // intersection test must say so; the front's sector test is what refuses B.
        let a = [p362, p363, p326];
        let b = [p359, p362, p330];
        assert!(!triangles_intersect(a, b, &[(0, 1)]));
    }
}
