//! The best triangulation of a hole's loop, chosen as a whole by dynamic programming.
//!
//! A loop of L vertices has Catalan(L − 2) triangulations; the classic O(L³) recursion over
//! its sub-polygons (Klincsek's, used for holes by Liepa's filler) finds the best under a
//! measure that composes over the two halves of a split. Ours:
//! - **feasible** when every triangle keeps a positive smallest angle, every new edge is one the
//!   caller allows, and every fold stays within the limit: a triangle against the mesh
//!   triangle across each loop edge it takes and against its neighbours inside the fill, and
//!   every triangle tilted from the loop's mean normal by no more than that limit (a twisted
//!   loop's triangulation can fold over itself while each fold alone looks moderate);
//! - **best** by the largest smallest angle, then by the smallest largest fold.
//!
//! A fold inside the fill depends on the triangles on both sides of an edge, so the state is a
//! sub-polygon with the apex of the triangle on its closing edge (O(L⁴)). The folds against
//! the mesh are what a hole across a ridge needs: there the best-angled triangulation can fold
//! past the limit against the mesh on one side while a slightly worse one stays within it.
//! Chosen by angles alone and checked afterwards, as the filler did before, the hole stayed
//! open (horse: 14 loops → 12).

use glam::Vec3;

/// The triangulation found: triangles as indices into the loop, in the loop's orientation.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct LoopFill {
    pub triangles: Vec<[usize; 3]>,
    /// Its smallest angle (radians).
    pub smallest_angle: f32,
}

/// What a triangulation must respect.
pub(crate) struct FillBounds<'a> {
    /// Per loop edge i → i + 1: the unit normal of the mesh triangle across it, if known.
    pub across: &'a [Option<Vec3>],
    /// The smallest cosine allowed between two adjacent triangles' normals, and between a
    /// triangle's normal and the loop's mean normal.
    pub cos_fold: f32,
    /// The smallest angle any triangle may have (radians); 0 for any positive angle.
    pub min_angle: f32,
}

/// Quality of a sub-triangulation: its smallest angle and its smallest fold cosine.
#[derive(Debug, Clone, Copy)]
struct Quality {
    angle: f32,
    cos_fold: f32,
}

impl Quality {
    const INFEASIBLE: Quality = Quality {
        angle: f32::NEG_INFINITY,
        cos_fold: f32::NEG_INFINITY,
    };
    /// The quality of an empty sub-polygon (a single edge): neutral for `worst`.
    const EDGE: Quality = Quality {
        angle: f32::INFINITY,
        cos_fold: f32::INFINITY,
    };

    fn feasible(self) -> bool {
        self.angle > f32::NEG_INFINITY
    }

    fn worst(self, o: Quality) -> Quality {
        Quality {
            angle: self.angle.min(o.angle),
            cos_fold: self.cos_fold.min(o.cos_fold),
        }
    }

    fn better_than(self, o: Quality) -> bool {
        self.angle > o.angle || (self.angle == o.angle && self.cos_fold > o.cos_fold)
    }
}

/// Loops longer than this are not triangulated as a whole: the search costs O(L⁴) (a few
/// milliseconds at this length), and a sampling gap is far shorter.
pub(crate) const MAX_LOOP_EDGES: usize = 64;

/// The best feasible triangulation of the loop `p` (4 to `MAX_LOOP_EDGES` vertices, in front
/// order), or None. `edge_ok(i, j)` says whether the diagonal between loop vertices i < j may
/// be made.
///
/// The state is a sub-polygon i..=j *with the apex k of its triangle on the edge (i, j)*: the
/// best triangulation of a sub-polygon on its own (the O(L³) recursion's state) may fold too
/// far against its parent while a slightly worse one would not.
#[cfg(test)]
pub(crate) fn best_triangulation(
    p: &[Vec3],
    bounds: &FillBounds,
    edge_ok: impl Fn(usize, usize) -> bool,
) -> Option<LoopFill> {
    best_triangulation_with(p, bounds, edge_ok, &mut FillScratch::default())
}

/// The search's tables, kept by the caller from one loop to the next. The hole stage runs the
/// search about a million times on the raw Stanford bunny scans (every loop, sweep, widening
/// and attempt); allocating and clearing its L³ tables each time cost more than the search.
/// Nothing in them is read before this search wrote it: an entry is read only for an apex in a
/// `ranked` list, and the lists are cleared first.
#[derive(Default)]
pub(crate) struct FillScratch {
    quality: Vec<Quality>,
    child: Vec<(u8, u8)>,
    normals: Vec<Vec3>,
    ranked: Vec<Vec<u8>>,
    /// Per i < j: whether the diagonal i–j may be made (`edge_ok`, asked once per search).
    diagonal: Vec<bool>,
}

/// No apex below an edge of the loop itself.
const NO_APEX: u8 = u8::MAX;

/// [`best_triangulation`] on the caller's tables.
pub(crate) fn best_triangulation_with(
    p: &[Vec3],
    bounds: &FillBounds,
    edge_ok: impl Fn(usize, usize) -> bool,
    scratch: &mut FillScratch,
) -> Option<LoopFill> {
    search(p, bounds, edge_ok, scratch, true)
}

/// The search, with or without the quick necessary condition first (the tests compare both).
fn search(
    p: &[Vec3],
    bounds: &FillBounds,
    edge_ok: impl Fn(usize, usize) -> bool,
    scratch: &mut FillScratch,
    quick_refusal: bool,
) -> Option<LoopFill> {
    let n = p.len();
    if !(4..=MAX_LOOP_EDGES).contains(&n) || bounds.across.len() != n {
        return None;
    }
    let loop_normal = newell_normal(p);
    if loop_normal == Vec3::ZERO {
        return None;
    }
    let at = |i: usize, j: usize, k: usize| (i * n + j) * n + k;
    // quality[at(i, j, k)]: the best triangulation of i..=j whose triangle on (i, j) is (i, k, j);
    // child[..]: the apices it chose below its edges (i, k) and (k, j).
    // normals[at(i, j, k)]: the normal of the triangle (i, k, j), kept for the parents' folds.
    // ranked[i * n + j]: the feasible apices of i..=j, best first (L ≤ 64 fits a byte).
    let FillScratch {
        quality,
        child,
        normals,
        ranked,
        diagonal,
    } = scratch;
    diagonal.clear();
    diagonal.resize(n * n, false);
    for i in 0..n {
        for j in i + 2..n {
            // The whole loop's closing edge is a loop edge, not a diagonal.
            diagonal[i * n + j] = (i, j) != (0, n - 1) && edge_ok(i, j);
        }
    }
    if quick_refusal && !every_loop_edge_has_a_triangle(p, bounds, loop_normal, diagonal) {
        return None;
    }
    if quality.len() < n * n * n {
        quality.resize(n * n * n, Quality::INFEASIBLE);
        child.resize(n * n * n, (NO_APEX, NO_APEX));
        normals.resize(n * n * n, Vec3::ZERO);
    }
    if ranked.len() < n * n {
        ranked.resize(n * n, Vec::new());
    }
    for r in &mut ranked[..n * n] {
        r.clear();
    }
    // The best of the sub-polygon a..=c under a parent triangle with normal `t`: a loop edge
    // faces the mesh, an inner one the apex chosen below it.
    let below = |quality: &[Quality],
                 normals: &[Vec3],
                 ranked: &[Vec<u8>],
                 a: usize,
                 c: usize,
                 t: Vec3|
     -> (Quality, usize) {
        if c == a + 1 {
            let cos = bounds.across[a].map_or(1.0, |s| t.dot(s));
            return (
                Quality {
                    cos_fold: cos,
                    ..Quality::EDGE
                },
                usize::MAX,
            );
        }
        // The apices in order of their own quality: the first that folds within the limit
        // has the best angle; those of the same angle may still fold less.
        let mut found = (Quality::INFEASIBLE, usize::MAX);
        for &m in &ranked[a * n + c] {
            let own = quality[at(a, c, m as usize)];
            if found.0.feasible() && own.angle < found.0.angle {
                break;
            }
            let q = own.worst(Quality {
                cos_fold: t.dot(normals[at(a, c, m as usize)]),
                ..Quality::EDGE
            });
            if q.cos_fold >= bounds.cos_fold && q.better_than(found.0) {
                found = (q, m as usize);
            }
        }
        found
    };
    for len in 2..n {
        for i in 0..n - len {
            let j = i + len;
            // The whole loop's closing edge is a loop edge, not a diagonal.
            let closing = i == 0 && j == n - 1;
            if !closing && !diagonal[i * n + j] {
                continue;
            }
            let mut apices = std::mem::take(&mut ranked[i * n + j]);
            for k in i + 1..j {
                // Cheapest first: both sides must have a triangulation at all.
                let open = |a: usize, c: usize| c == a + 1 || !ranked[a * n + c].is_empty();
                if !open(i, k) || !open(k, j) {
                    continue;
                }
                let Some((t, smallest)) = lone_triangle(p, bounds, loop_normal, [i, k, j]) else {
                    continue;
                };
                let mut cos = 1.0f32;
                // The whole loop's top triangle also takes the closing loop edge n − 1 → 0.
                if i == 0
                    && j == n - 1
                    && let Some(s) = bounds.across[n - 1]
                {
                    cos = cos.min(t.dot(s));
                }
                if cos < bounds.cos_fold {
                    continue;
                }
                let (left, l) = below(quality, normals, ranked, i, k, t);
                let (right, r) = below(quality, normals, ranked, k, j, t);
                let q = left.worst(right).worst(Quality {
                    angle: smallest,
                    cos_fold: cos,
                });
                if left.feasible() && right.feasible() && q.cos_fold >= bounds.cos_fold {
                    quality[at(i, j, k)] = q;
                    // Apices are loop indices (< 64) or none.
                    let apex = |m: usize| u8::try_from(m).unwrap_or(NO_APEX);
                    child[at(i, j, k)] = (apex(l), apex(r));
                    normals[at(i, j, k)] = t;
                    apices.push(k as u8);
                }
            }
            // Stable: equal qualities keep the order of k, as the scan over k had them.
            apices.sort_by(|&x, &y| {
                let (qx, qy) = (quality[at(i, j, x as usize)], quality[at(i, j, y as usize)]);
                if qx.better_than(qy) {
                    std::cmp::Ordering::Less
                } else if qy.better_than(qx) {
                    std::cmp::Ordering::Greater
                } else {
                    std::cmp::Ordering::Equal
                }
            });
            ranked[i * n + j] = apices;
        }
    }
    // The best apex under the closing edge, the first of its ranking (ties by the smaller apex).
    let top = *ranked[n - 1].first()? as usize;
    let whole = quality[at(0, n - 1, top)];
    let mut triangles = Vec::with_capacity(n - 2);
    let mut stack = vec![(0usize, n - 1, top)];
    while let Some((i, j, k)) = stack.pop() {
        triangles.push([i, k, j]);
        let (l, r) = child[at(i, j, k)];
        if k > i + 1 {
            stack.push((i, k, l as usize));
        }
        if j > k + 1 {
            stack.push((k, j, r as usize));
        }
    }
    Some(LoopFill {
        triangles,
        smallest_angle: whole.angle,
    })
}

/// A necessary condition of a triangulation, checked in O(L²) before the O(L³) search: every
/// loop edge has a triangle on it that passes the search's tests on its own (its new edges
/// allowed, a positive and large enough smallest angle, within the fold limit of the loop's
/// mean normal and of the mesh across the edge). Most loops the hole stage tries have no
/// triangulation (on the raw bunny scans, 94% of a million searches), nearly always for want
/// of a triangle at one crumpled edge, and the full search proved it slowly.
fn every_loop_edge_has_a_triangle(
    p: &[Vec3],
    bounds: &FillBounds,
    loop_normal: Vec3,
    diagonal: &[bool],
) -> bool {
    let n = p.len();
    // A side of a triangle i < k < j is a loop edge (the next vertex, or the closing edge)
    // or a diagonal the caller allows.
    let side = |a: usize, c: usize| c == a + 1 || (a, c) == (0, n - 1) || diagonal[a * n + c];
    (0..n).all(|a| {
        let (x, y) = if a == n - 1 { (0, n - 1) } else { (a, a + 1) };
        (0..n).filter(|&k| k != x && k != y).any(|k| {
            let mut t = [x, y, k];
            t.sort_unstable();
            let [i, k, j] = t;
            if !(side(i, k) && side(k, j) && side(i, j)) {
                return false;
            }
            lone_triangle(p, bounds, loop_normal, [i, k, j]).is_some_and(|(normal, _)| {
                bounds.across[a].is_none_or(|s| normal.dot(s) >= bounds.cos_fold)
            })
        })
    })
}

/// The tests a triangle (i, k, j) of the loop passes on its own, whatever the rest of the fill:
/// an area, a smallest angle above zero and the bound, and a normal within the fold limit of
/// the loop's mean normal. Returns its normal and smallest angle.
fn lone_triangle(
    p: &[Vec3],
    bounds: &FillBounds,
    loop_normal: Vec3,
    [i, k, j]: [usize; 3],
) -> Option<(Vec3, f32)> {
    let normal = crate::geometry::triangle_normal(p[i], p[k], p[j]);
    if normal == Vec3::ZERO || normal.dot(loop_normal) < bounds.cos_fold {
        return None;
    }
    let (smallest, _) = crate::geometry::min_max_angle(p[i], p[k], p[j]);
    (smallest > 0.0 && smallest >= bounds.min_angle).then_some((normal, smallest))
}

/// Newell's normal of a polygon (unit, or zero when it has no area).
pub(crate) fn newell_normal(p: &[Vec3]) -> Vec3 {
    let n = p.len();
    let mut normal = Vec3::ZERO;
    for i in 0..n {
        let (a, c) = (p[i], p[(i + 1) % n]);
        normal += Vec3::new(
            (a.y - c.y) * (a.z + c.z),
            (a.z - c.z) * (a.x + c.x),
            (a.x - c.x) * (a.y + c.y),
        );
    }
    normal.normalize_or_zero()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn any_edge(_: usize, _: usize) -> bool {
        true
    }

    fn folds(p: &[Vec3], fill: &LoopFill, across: &[Option<Vec3>]) -> f32 {
        let n = p.len();
        let normal = |t: &[usize; 3]| crate::geometry::triangle_normal(p[t[0]], p[t[1]], p[t[2]]);
        let mut worst = 1.0f32;
        for (a, t) in fill.triangles.iter().enumerate() {
            for i in 0..3 {
                let (x, y) = (t[i], t[(i + 1) % 3]);
                // A loop edge x → x + 1 (or n − 1 → 0) faces the mesh.
                if y == (x + 1) % n
                    && let Some(s) = across[x]
                {
                    worst = worst.min(normal(t).dot(s));
                }
                for u in &fill.triangles[a + 1..] {
                    if (0..3).any(|j| u[j] == y && u[(j + 1) % 3] == x) {
                        worst = worst.min(normal(t).dot(normal(u)));
                    }
                }
            }
        }
        worst
    }

    /// A flat unit square, counter-clockwise under +z, with the mesh around it flat too.
    fn unit_square() -> ([Vec3; 4], [Option<Vec3>; 4]) {
        let p = [
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
        ];
        (p, [Some(Vec3::Z); 4])
    }

    #[test]
    fn a_flat_square_gets_two_triangles() {
        let (p, across) = unit_square();
        let bounds = FillBounds {
            across: &across,
            cos_fold: 0.5,
            min_angle: 0.0,
        };
        let fill = best_triangulation(&p, &bounds, any_edge).unwrap();
        assert_eq!(fill.triangles.len(), 2);
        assert!((fill.smallest_angle - std::f32::consts::FRAC_PI_4).abs() < 1e-5);
    }

    #[test]
    fn a_forbidden_diagonal_is_not_used() {
        let (p, across) = unit_square();
        let bounds = FillBounds {
            across: &across,
            cos_fold: 0.5,
            min_angle: 0.0,
        };
        let fill = best_triangulation(&p, &bounds, |i, j| (i, j) != (1, 3)).unwrap();
        assert!(
            fill.triangles
                .iter()
                .all(|t| !(t.contains(&1) && t.contains(&3)))
        );
        assert!(best_triangulation(&p, &bounds, |_, _| false).is_none());
    }

    /// A hole across a right-angled ridge: the loop starts and ends on the ridge and runs
    /// along one face and back along the other, a unit from the ridge. The triangulation with
    /// the best angles folds 102° against a face, beyond the hole limit; one that folds within
    /// it exists and is taken.
    #[test]
    fn a_hole_across_a_ridge_takes_the_triangulation_that_folds_least() {
        let s = std::f32::consts::FRAC_1_SQRT_2;
        let on_a = |y: f32| Vec3::new(-s, y, -s);
        let on_b = |y: f32| Vec3::new(s, y, -s);
        let p = [
            Vec3::ZERO,
            on_b(0.4),
            on_b(0.8),
            Vec3::new(0.0, 1.2, 0.0),
            on_a(0.8),
            on_a(0.4),
        ];
        // Outward normals of the two faces: the mesh beyond the loop's edges.
        let (na, nb) = (Vec3::new(-s, 0.0, s), Vec3::new(s, 0.0, s));
        let across = [nb, nb, nb, na, na, na].map(Some);
        let limit = 80f32.to_radians().cos();
        let bounds = FillBounds {
            across: &across,
            cos_fold: limit,
            min_angle: 0.0,
        };
        let fill = best_triangulation(&p, &bounds, any_edge).unwrap();
        assert_eq!(fill.triangles.len(), p.len() - 2);
        let worst = folds(&p, &fill, &across);
        assert!(worst >= limit, "worst fold {}°", worst.acos().to_degrees());
        // The triangulation with the best angles, folds aside, folds past the limit.
        let any_fold = FillBounds {
            across: &[None; 6],
            cos_fold: -1.0,
            min_angle: 0.0,
        };
        let by_angles = best_triangulation(&p, &any_fold, any_edge).unwrap();
        assert!(by_angles.smallest_angle > fill.smallest_angle);
        assert!(folds(&p, &by_angles, &across) < limit);
    }

    #[test]
    fn a_minimum_angle_is_respected() {
        // A long thin rectangle: every triangulation has angles under 10°.
        let p = [
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(10.0, 0.0, 0.0),
            Vec3::new(10.0, 1.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
        ];
        let across = [Some(Vec3::Z); 4];
        let bounds = FillBounds {
            across: &across,
            cos_fold: 0.5,
            min_angle: 10f32.to_radians(),
        };
        assert!(best_triangulation(&p, &bounds, any_edge).is_none());
        let loose = FillBounds {
            min_angle: 0.0,
            ..bounds
        };
        assert!(best_triangulation(&p, &loose, any_edge).is_some());
    }

    /// Random loops: a wavy ring of 4 to 20 points around +z, its height and the mesh across
    /// each edge jittered, so that some loops have triangulations and some do not.
    fn random_loops(count: usize) -> Vec<(Vec<Vec3>, Vec<Option<Vec3>>)> {
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut rnd = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 40) as f32 / (1u64 << 24) as f32
        };
        (0..count)
            .map(|_| {
                let n = 4 + (rnd() * 17.0) as usize;
                let wave = rnd() * 1.5;
                let p: Vec<Vec3> = (0..n)
                    .map(|i| {
                        let a = std::f32::consts::TAU * (i as f32 + 0.4 * rnd()) / n as f32;
                        let r = 1.0 + 0.5 * (rnd() - 0.5);
                        Vec3::new(r * a.cos(), r * a.sin(), wave * (rnd() - 0.5))
                    })
                    .collect();
                let across = (0..n)
                    .map(|_| {
                        (rnd() < 0.9)
                            .then(|| Vec3::new(rnd() - 0.5, rnd() - 0.5, 0.3 + rnd()).normalize())
                    })
                    .collect();
                (p, across)
            })
            .collect()
    }

    #[test]
    fn the_quick_refusal_and_reused_tables_change_no_result() {
        let mut shared = FillScratch::default();
        let (mut found, mut refused) = (0, 0);
        for (p, across) in random_loops(400) {
            for (fold_deg, min_deg) in [(80.0f32, 0.0f32), (135.0, 10.0), (60.0, 25.0)] {
                let bounds = FillBounds {
                    across: &across,
                    cos_fold: fold_deg.to_radians().cos(),
                    min_angle: min_deg.to_radians(),
                };
                // Some diagonals refused, as a reach bound would.
                let edge_ok = |i: usize, j: usize| p[i].distance(p[j]) < 1.8;
                let full = search(&p, &bounds, edge_ok, &mut FillScratch::default(), false);
                let quick = search(&p, &bounds, edge_ok, &mut shared, true);
                assert_eq!(full, quick, "loop of {} points", p.len());
                match full {
                    Some(_) => found += 1,
                    None => refused += 1,
                }
            }
        }
        // Both outcomes are exercised.
        assert!(
            found > 100 && refused > 100,
            "{found} found, {refused} refused"
        );
    }
}
