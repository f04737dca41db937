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
pub(crate) fn best_triangulation(
    p: &[Vec3],
    bounds: &FillBounds,
    edge_ok: impl Fn(usize, usize) -> bool,
) -> Option<LoopFill> {
    let n = p.len();
    if !(4..=MAX_LOOP_EDGES).contains(&n) || bounds.across.len() != n {
        return None;
    }
    let loop_normal = newell_normal(p);
    if loop_normal == Vec3::ZERO {
        return None;
    }
    let normal = |i: usize, k: usize, j: usize| crate::geometry::triangle_normal(p[i], p[k], p[j]);
    let at = |i: usize, j: usize, k: usize| (i * n + j) * n + k;
    // quality[at(i, j, k)]: the best triangulation of i..=j whose triangle on (i, j) is (i, k, j);
    // child[..]: the apices it chose below its edges (i, k) and (k, j).
    let mut quality = vec![Quality::INFEASIBLE; n * n * n];
    let mut child = vec![(usize::MAX, usize::MAX); n * n * n];
    // normals[at(i, j, k)]: the normal of the triangle (i, k, j), kept for the parents' folds.
    let mut normals = vec![Vec3::ZERO; n * n * n];
    // ranked[i * n + j]: the feasible apices of i..=j, best first (L ≤ 64 fits a byte).
    let mut ranked: Vec<Vec<u8>> = vec![Vec::new(); n * n];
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
            if !closing && !edge_ok(i, j) {
                continue;
            }
            for k in i + 1..j {
                // Cheapest first: both sides must have a triangulation at all.
                let open = |a: usize, c: usize| c == a + 1 || !ranked[a * n + c].is_empty();
                if !open(i, k) || !open(k, j) {
                    continue;
                }
                let t = normal(i, k, j);
                if t == Vec3::ZERO || t.dot(loop_normal) < bounds.cos_fold {
                    continue;
                }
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
                let (smallest, _) = crate::geometry::min_max_angle(p[i], p[k], p[j]);
                if smallest <= 0.0 || smallest < bounds.min_angle {
                    continue;
                }
                let (left, l) = below(&quality, &normals, &ranked, i, k, t);
                let (right, r) = below(&quality, &normals, &ranked, k, j, t);
                let q = left.worst(right).worst(Quality {
                    angle: smallest,
                    cos_fold: cos,
                });
                if left.feasible() && right.feasible() && q.cos_fold >= bounds.cos_fold {
                    quality[at(i, j, k)] = q;
                    child[at(i, j, k)] = (l, r);
                    normals[at(i, j, k)] = t;
                }
            }
            let mut apices: Vec<u8> = (i + 1..j)
                .filter(|&k| quality[at(i, j, k)].feasible())
                .map(|k| k as u8)
                .collect();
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
    let (whole, top) = (1..n - 1).map(|k| (quality[at(0, n - 1, k)], k)).fold(
        (Quality::INFEASIBLE, usize::MAX),
        |a, b| {
            if b.0.better_than(a.0) { b } else { a }
        },
    );
    if !whole.feasible() {
        return None;
    }
    let mut triangles = Vec::with_capacity(n - 2);
    let mut stack = vec![(0usize, n - 1, top)];
    while let Some((i, j, k)) = stack.pop() {
        triangles.push([i, k, j]);
        let (l, r) = child[at(i, j, k)];
        if k > i + 1 {
            stack.push((i, k, l));
        }
        if j > k + 1 {
            stack.push((k, j, r));
        }
    }
    Some(LoopFill {
        triangles,
        smallest_angle: whole.angle,
    })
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
}
