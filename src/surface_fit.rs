//! Local surface fits shared by the stages that read a neighbourhood's shape (denoising, the
//! layer split): the least-squares tangent plane (principal component analysis, with a closed
//! form eigen solver for the 3×3 covariance) and the least-squares height quadric over it.

use glam::DVec3;

/// Terms of the height quadric: u², uv, v², u, v, 1.
pub(crate) const QUADRIC_TERMS: usize = 6;

fn quadric_terms(u: f64, v: f64) -> [f64; QUADRIC_TERMS] {
    [u * u, u * v, v * v, u, v, 1.0]
}

pub(crate) fn quadric_at(c: &[f64; QUADRIC_TERMS], u: f64, v: f64) -> f64 {
    quadric_terms(u, v).iter().zip(c).map(|(t, c)| t * c).sum()
}

/// The least-squares height quadric w(u, v) of `points` (the normal equations, solved by
/// Gaussian elimination with partial pivoting), or None when the points cannot determine it
/// (fewer than twice its terms, or degenerate in the tangent plane, such as a line).
pub(crate) fn fit_quadric(
    points: impl Iterator<Item = (f64, f64, f64)>,
    count: usize,
) -> Option<[f64; QUADRIC_TERMS]> {
    if count < 2 * QUADRIC_TERMS {
        return None;
    }
    let mut m = [[0f64; QUADRIC_TERMS + 1]; QUADRIC_TERMS];
    for (u, v, w) in points {
        let phi = quadric_terms(u, v);
        for r in 0..QUADRIC_TERMS {
            for c in 0..QUADRIC_TERMS {
                m[r][c] += phi[r] * phi[c];
            }
            m[r][QUADRIC_TERMS] += phi[r] * w;
        }
    }
    let tiny = 1e-12 * m[QUADRIC_TERMS - 1][QUADRIC_TERMS - 1];
    for col in 0..QUADRIC_TERMS {
        let pivot =
            (col..QUADRIC_TERMS).max_by(|&a, &b| m[a][col].abs().total_cmp(&m[b][col].abs()))?;
        if m[pivot][col].abs() <= tiny {
            return None;
        }
        m.swap(col, pivot);
        let (done, rest) = m.split_at_mut(col + 1);
        let pivot_row = &done[col];
        for row in rest {
            let f = row[col] / pivot_row[col];
            for (x, p) in row[col..].iter_mut().zip(&pivot_row[col..]) {
                *x -= f * p;
            }
        }
    }
    let mut x = [0f64; QUADRIC_TERMS];
    for r in (0..QUADRIC_TERMS).rev() {
        let tail: f64 = (r + 1..QUADRIC_TERMS).map(|c| m[r][c] * x[c]).sum();
        x[r] = (m[r][QUADRIC_TERMS] - tail) / m[r][r];
    }
    Some(x)
}

/// The centroid of `points` and the unit normal of their least-squares plane (the covariance's
/// eigenvector of least spread), or None for fewer than three points.
pub(crate) fn tangent_plane(points: &[DVec3]) -> Option<(DVec3, DVec3)> {
    if points.len() < 3 {
        return None;
    }
    let centroid = points.iter().sum::<DVec3>() / points.len() as f64;
    Some((
        centroid,
        spreads_and_least_axis(covariance(points, centroid)).1,
    ))
}

/// The unit normal of `points`' least-squares plane and their spreads (the covariance's
/// eigenvalues) from the least, across that plane, to the greatest; None for fewer than three
/// points.
pub(crate) fn plane_and_spreads(points: &[DVec3]) -> Option<(DVec3, [f64; 3])> {
    if points.len() < 3 {
        return None;
    }
    let centroid = points.iter().sum::<DVec3>() / points.len() as f64;
    let (spreads, normal) = spreads_and_least_axis(covariance(points, centroid));
    Some((normal, spreads))
}

/// The covariance of `points` about their `centroid`.
fn covariance(points: &[DVec3], centroid: DVec3) -> [[f64; 3]; 3] {
    let count = points.len() as f64;
    // The six distinct sums of the symmetric covariance, divided once: this runs several
    // times per point in the layer split, and per-term divisions were most of its cost.
    let (mut xx, mut xy, mut xz, mut yy, mut yz, mut zz) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    for &d in points {
        let d = d - centroid;
        xx += d.x * d.x;
        xy += d.x * d.y;
        xz += d.x * d.z;
        yy += d.y * d.y;
        yz += d.y * d.z;
        zz += d.z * d.z;
    }
    let [xx, xy, xz, yy, yz, zz] = [xx, xy, xz, yy, yz, zz].map(|s| s / count);
    [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]]
}

/// The eigenvalues of a symmetric 3×3 matrix, ascending, and a unit eigenvector for the
/// smallest λ: the eigenvalues in closed form (the trigonometric solution of the characteristic
/// cubic), the vector as the largest cross product of two rows of A − λI, which are orthogonal
/// to it.
fn spreads_and_least_axis(a: [[f64; 3]; 3]) -> ([f64; 3], DVec3) {
    let q = (a[0][0] + a[1][1] + a[2][2]) / 3.0;
    let off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
    let diag = (a[0][0] - q).powi(2) + (a[1][1] - q).powi(2) + (a[2][2] - q).powi(2);
    let p = ((diag + 2.0 * off) / 6.0).sqrt();
    if p <= f64::EPSILON * q.abs().max(f64::MIN_POSITIVE) {
        // A multiple of the identity: every direction is an eigenvector.
        return ([q; 3], DVec3::Z);
    }
    let b = |r: usize, c: usize| (a[r][c] - if r == c { q } else { 0.0 }) / p;
    let det = b(0, 0) * (b(1, 1) * b(2, 2) - b(1, 2) * b(2, 1))
        - b(0, 1) * (b(1, 0) * b(2, 2) - b(1, 2) * b(2, 0))
        + b(0, 2) * (b(1, 0) * b(2, 1) - b(1, 1) * b(2, 0));
    let phi = (det / 2.0).clamp(-1.0, 1.0).acos() / 3.0;
    let lambda = q + 2.0 * p * (phi + 2.0 * std::f64::consts::PI / 3.0).cos();
    let greatest = q + 2.0 * p * phi.cos();
    let spreads = [lambda, 3.0 * q - lambda - greatest, greatest];
    let rows = [0, 1, 2].map(|r| {
        DVec3::new(
            a[r][0] - if r == 0 { lambda } else { 0.0 },
            a[r][1] - if r == 1 { lambda } else { 0.0 },
            a[r][2] - if r == 2 { lambda } else { 0.0 },
        )
    });
    let best = [
        rows[0].cross(rows[1]),
        rows[0].cross(rows[2]),
        rows[1].cross(rows[2]),
    ]
    .into_iter()
    .max_by(|u, v| u.length_squared().total_cmp(&v.length_squared()))
    .unwrap_or(DVec3::Z);
    let len = best.length();
    if len > 0.0 {
        (spreads, best / len)
    } else {
        // Two equal smallest eigenvalues (a line-like neighbourhood): any vector orthogonal to
        // the dominant row will do.
        (spreads, rows[0].any_orthonormal_vector())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_least_axis_of_a_flat_covariance_is_its_normal() {
        // Points spread in the plane x + y + z = 0 (covariance I − nnᵀ, n = (1,1,1)/√3) plus a
        // little thickness along n.
        let n = DVec3::ONE.normalize();
        let cov = |r: usize, c: usize| (if r == c { 1.0 } else { 0.0 }) - 0.99 * n[r] * n[c];
        let a = [0, 1, 2].map(|r| [0, 1, 2].map(|c| cov(r, c)));
        let (spreads, v) = spreads_and_least_axis(a);
        let lambda = spreads[0];
        assert!((lambda - 0.01).abs() < 1e-12, "lambda {lambda}");
        assert!(v.dot(n).abs() > 1.0 - 1e-12, "vector {v}");
    }

    #[test]
    fn the_quadric_fit_recovers_a_paraboloid() {
        let points: Vec<(f64, f64, f64)> = (0..25)
            .map(|i| {
                let (u, v) = ((i % 5) as f64 / 4.0 - 0.5, (i / 5) as f64 / 4.0 - 0.5);
                (
                    u,
                    v,
                    0.5 * u * u - 0.3 * u * v + 0.2 * v * v + 0.1 * u + 0.01,
                )
            })
            .collect();
        let c = fit_quadric(points.iter().copied(), points.len()).unwrap();
        for (got, want) in c.iter().zip([0.5, -0.3, 0.2, 0.1, 0.0, 0.01]) {
            assert!((got - want).abs() < 1e-9, "{c:?}");
        }
        // Collinear in the tangent plane: not enough to determine a quadric.
        let line = (0..25).map(|i| (i as f64 / 24.0, 0.0, 0.0));
        assert!(fit_quadric(line, 25).is_none());
    }

    #[test]
    fn the_spreads_of_a_box_of_points_are_along_its_edges() {
        // The corners of a box 1 × 4 × 2 turned about z by 30°: spreads 1/4, 1, 4 along its
        // short, tall and long edges, the short one the normal.
        let (s, c) = 30f64.to_radians().sin_cos();
        let turn = |p: DVec3| DVec3::new(c * p.x - s * p.y, s * p.x + c * p.y, p.z);
        let points: Vec<DVec3> = (0..8)
            .map(|i| {
                let half = |bit: usize, len: f64| if i & bit == 0 { -len } else { len } / 2.0;
                turn(DVec3::new(half(1, 1.0), half(2, 4.0), half(4, 2.0)))
            })
            .collect();
        let (normal, spreads) = plane_and_spreads(&points).unwrap();
        assert!(normal.dot(turn(DVec3::X)).abs() > 1.0 - 1e-9, "{normal}");
        for (got, want) in spreads.iter().zip([0.25, 1.0, 4.0]) {
            assert!((got - want).abs() < 1e-9, "{spreads:?}");
        }
    }

    #[test]
    fn a_diagonal_matrix_gives_its_smallest_entry() {
        let (spreads, v) =
            spreads_and_least_axis([[3.0, 0.0, 0.0], [0.0, 0.5, 0.0], [0.0, 0.0, 2.0]]);
        assert_eq!(spreads.map(|x| (x * 1e9).round() / 1e9), [0.5, 2.0, 3.0]);
        assert!(v.dot(DVec3::Y).abs() > 1.0 - 1e-12);
    }
}
