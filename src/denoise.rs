//! Optional denoising for raw multi-scan clouds: pick one layer of points out of overlapping,
//! slightly misregistered scans, and leave off-surface outliers out.
//!
//! Where several range images overlap, the surface is sampled by two or more interleaved layers
//! a fraction of the spacing apart. Meshed as they are, neighbouring points sit at random heights
//! across the layers, triangles fold against each other, and the front stops everywhere (the raw
//! Stanford bunny scans: ~7000 boundary loops). Smoothing the points would fix the geometry but
//! not the output, whose vertices must stay the caller's points — and the mesh of a smoothed copy,
//! mapped back to the noisy originals, is no longer guaranteed free of intersections. So this step
//! does not move points; it chooses them:
//!
//! 1. Each point's k nearest neighbours get a tangent plane (principal component analysis) and
//!    over it a least-squares height quadric, so curvature is fitted, not taken for noise. The
//!    RMS height of the neighbourhood over the quadric, σ, measures noise plus the separation
//!    of overlapping layers (which no single smooth sheet fits); the point's own height over it
//!    is its residual.
//! 2. Outliers — a residual above [`OUTLIER_SIGMAS`] × the neighbourhood's typical σ (and above
//!    a fraction of the spacing, so that exact planes do not flag rounding), or a k-NN radius
//!    [`ISOLATION_RATIO`] × its neighbours' — are left out of the mesh.
//! 3. The rest is thinned: points are visited from the smallest residual to the largest (the ones
//!    nearest the local mean surface first) and a point is kept unless a kept point lies within
//!    [`THINNING_SIGMAS`] × σ of it. A triangle's edges are then several noise heights long, so
//!    its normal tilts by ~atan(2/[`THINNING_SIGMAS`]) ≈ 18° (two σ up or down over one edge),
//!    well inside the growth rules' 60°.
//!    A clean cloud has σ far below its spacing and loses no point to thinning.
//!
//! The mesh is then grown, by the ordinary pipeline with every guarantee, on the kept points.
//! Curvature thickens the fitted plane as noise does, so sharply curved regions of a clean cloud
//! are thinned too: denoising is meant for raw scans and is off by default.

use crate::knn::Neighbours;
use glam::{DVec3, Vec3};
use rayon::prelude::*;

/// A point whose residual exceeds this many neighbourhood σ is an outlier (3σ: ~0.3% of
/// Gaussian noise, so genuine surface points are rarely lost).
pub(crate) const OUTLIER_SIGMAS: f32 = 3.0;
/// A residual below this fraction of the local spacing never makes an outlier: on a clean,
/// exactly planar patch σ is rounding noise and any ratio to it is meaningless.
pub(crate) const OUTLIER_MIN_SPACINGS: f32 = 0.25;
/// A point whose k-NN radius is this many times the median of its neighbours' is isolated: a
/// straggler in front of a surface, whose neighbours all lie on the surface.
pub(crate) const ISOLATION_RATIO: f32 = 3.0;
/// Kept points are at least this many σ apart (capped by the k-NN radius, so a very noisy
/// neighbourhood is thinned at most to one point per neighbourhood). Six keeps the tilt of the
/// triangles' normals near 18°; five already lets a noisy double layer fold (the
/// `quality_denoise` tests), eight thins a third more for no fewer holes on the raw bunny scans.
pub(crate) const THINNING_SIGMAS: f32 = 6.0;

/// What the denoising step decided for one point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Verdict {
    /// Meshed.
    Keep,
    /// Off the local surface, or isolated: left out of the mesh.
    Outlier,
    /// Redundant: the given kept point (internal index) lies within the noise radius.
    Covered(u32),
}

/// The local surface fit of one point's neighbourhood.
#[derive(Debug, Clone, Copy)]
struct Fit {
    /// RMS height of the neighbourhood (the point included) over its quadric.
    sigma: f32,
    /// The point's own height over the quadric.
    residual: f32,
    /// The k-NN radius.
    radius: f32,
}

/// Decides, for every alive point (internal indices), whether it is meshed; dead points (merged
/// duplicates) get `Outlier` and must be ignored by the caller.
pub(crate) fn select(pos: &[Vec3], nbrs: &Neighbours, alive: &[bool]) -> Vec<Verdict> {
    let n = pos.len();
    let fits: Vec<Fit> = (0..n as u32)
        .into_par_iter()
        .map(|i| fit(pos, nbrs, alive, i))
        .collect();
    // Typical σ and radius of each neighbourhood: medians, so one outlier inside a neighbourhood
    // does not raise the bar for itself.
    let typical: Vec<(f32, f32)> = (0..n as u32)
        .into_par_iter()
        .map(|i| {
            let mut sig = Vec::with_capacity(nbrs.k + 1);
            let mut rad = Vec::with_capacity(nbrs.k + 1);
            for j in std::iter::once(i).chain(nbrs.of(i).iter().copied()) {
                if alive[j as usize] {
                    sig.push(fits[j as usize].sigma);
                    rad.push(fits[j as usize].radius);
                }
            }
            (median(&mut sig), median(&mut rad))
        })
        .collect();

    let mut verdict = vec![Verdict::Outlier; n];
    let spacing_of = |f: &Fit| f.radius * (std::f32::consts::PI / nbrs.k as f32).sqrt();
    let mut order: Vec<(f32, u32)> = Vec::with_capacity(n);
    for i in 0..n {
        if !alive[i] {
            continue;
        }
        let (f, (sigma, radius)) = (fits[i], typical[i]);
        let off_surface = f.residual > OUTLIER_SIGMAS * sigma
            && f.residual > OUTLIER_MIN_SPACINGS * spacing_of(&f);
        let isolated = f.radius > ISOLATION_RATIO * radius;
        if !(off_surface || isolated) {
            order.push((f.residual / sigma.max(f32::MIN_POSITIVE), i as u32));
        }
    }
    order.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));

    let reach = |i: u32| (THINNING_SIGMAS * typical[i as usize].0).min(fits[i as usize].radius);
    for &(_, i) in &order {
        let p = pos[i as usize];
        let cover = nbrs.of(i).iter().copied().find(|&j| {
            verdict[j as usize] == Verdict::Keep
                && p.distance(pos[j as usize]) < reach(i).min(reach(j))
        });
        verdict[i as usize] = match cover {
            Some(j) => Verdict::Covered(j),
            None => Verdict::Keep,
        };
    }
    verdict
}

/// Fits a tangent plane and a height quadric to point `i` and its alive neighbours, in f64
/// about their centroid.
fn fit(pos: &[Vec3], nbrs: &Neighbours, alive: &[bool], i: u32) -> Fit {
    let row = nbrs.of(i);
    let p = pos[i as usize];
    let radius = row.last().map_or(0.0, |&j| p.distance(pos[j as usize]));
    let offsets: Vec<DVec3> = std::iter::once(i)
        .chain(row.iter().copied())
        .filter(|&j| alive[j as usize])
        .map(|j| (pos[j as usize] - p).as_dvec3())
        .collect();
    let count = offsets.len() as f64;
    let Some((centroid, normal)) = tangent_plane(&offsets) else {
        return Fit {
            sigma: 0.0,
            residual: 0.0,
            radius,
        };
    };
    let members = || offsets.iter().copied();
    // Heights over the tangent plane, in units of the neighbourhood's radius (conditioning).
    let (t1, t2) = normal.any_orthonormal_pair();
    let scale = members()
        .map(|d| (d - centroid).length())
        .fold(0.0f64, f64::max)
        .max(f64::MIN_POSITIVE);
    let local = |d: DVec3| {
        let d = (d - centroid) / scale;
        (d.dot(t1), d.dot(t2), d.dot(normal))
    };
    let own = local(DVec3::ZERO);
    let Some(quadric) = fit_quadric(members().map(local), count as usize) else {
        let residual = own.2.abs() * scale;
        return Fit {
            sigma: (plane_rms(members().map(local)) * scale) as f32,
            residual: residual as f32,
            radius,
        };
    };
    let height = |(u, v, w): (f64, f64, f64)| w - quadric_at(&quadric, u, v);
    let squares: f64 = members().map(|d| height(local(d)).powi(2)).sum();
    // The quadric spends six of the neighbourhood's degrees of freedom.
    let sigma = (squares / (count - QUADRIC_TERMS as f64).max(1.0)).sqrt() * scale;
    Fit {
        sigma: sigma as f32,
        residual: (height(own).abs() * scale) as f32,
        radius,
    }
}

/// Terms of the height quadric: u², uv, v², u, v, 1.
const QUADRIC_TERMS: usize = 6;

fn quadric_terms(u: f64, v: f64) -> [f64; QUADRIC_TERMS] {
    [u * u, u * v, v * v, u, v, 1.0]
}

fn quadric_at(c: &[f64; QUADRIC_TERMS], u: f64, v: f64) -> f64 {
    quadric_terms(u, v).iter().zip(c).map(|(t, c)| t * c).sum()
}

fn plane_rms(points: impl Iterator<Item = (f64, f64, f64)>) -> f64 {
    let (mut sum, mut n) = (0.0, 0usize);
    for (_, _, w) in points {
        sum += w * w;
        n += 1;
    }
    (sum / n.max(1) as f64).sqrt()
}

/// The least-squares height quadric w(u, v) of `points` (the normal equations, solved by
/// Gaussian elimination with partial pivoting), or None when the points cannot determine it
/// (fewer than twice its terms, or degenerate in the tangent plane, such as a line).
fn fit_quadric(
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
    let count = points.len() as f64;
    let centroid = points.iter().sum::<DVec3>() / count;
    let mut cov = [[0f64; 3]; 3];
    for &d in points {
        let d = d - centroid;
        for (r, row) in cov.iter_mut().enumerate() {
            for (c, v) in row.iter_mut().enumerate() {
                *v += d[r] * d[c] / count;
            }
        }
    }
    Some((centroid, smallest_eigenpair(cov).1))
}

/// The smallest eigenvalue of a symmetric 3×3 matrix and a unit eigenvector for it: the
/// eigenvalues in closed form (the trigonometric solution of the characteristic cubic), the
/// vector as the largest cross product of two rows of A − λI, which are orthogonal to it.
fn smallest_eigenpair(a: [[f64; 3]; 3]) -> (f64, DVec3) {
    let q = (a[0][0] + a[1][1] + a[2][2]) / 3.0;
    let off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
    let diag = (a[0][0] - q).powi(2) + (a[1][1] - q).powi(2) + (a[2][2] - q).powi(2);
    let p = ((diag + 2.0 * off) / 6.0).sqrt();
    if p <= f64::EPSILON * q.abs().max(f64::MIN_POSITIVE) {
        // A multiple of the identity: every direction is an eigenvector.
        return (q, DVec3::Z);
    }
    let b = |r: usize, c: usize| (a[r][c] - if r == c { q } else { 0.0 }) / p;
    let det = b(0, 0) * (b(1, 1) * b(2, 2) - b(1, 2) * b(2, 1))
        - b(0, 1) * (b(1, 0) * b(2, 2) - b(1, 2) * b(2, 0))
        + b(0, 2) * (b(1, 0) * b(2, 1) - b(1, 1) * b(2, 0));
    let phi = (det / 2.0).clamp(-1.0, 1.0).acos() / 3.0;
    let lambda = q + 2.0 * p * (phi + 2.0 * std::f64::consts::PI / 3.0).cos();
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
        (lambda, best / len)
    } else {
        // Two equal smallest eigenvalues (a line-like neighbourhood): any vector orthogonal to
        // the dominant row will do.
        (lambda, rows[0].any_orthonormal_vector())
    }
}

fn median(v: &mut [f32]) -> f32 {
    if v.is_empty() {
        return 0.0;
    }
    let mid = v.len() / 2;
    *v.select_nth_unstable_by(mid, |a, b| a.total_cmp(b)).1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_smallest_eigenpair_of_a_flat_covariance_is_its_normal() {
        // Points spread in the plane x + y + z = 0 (covariance I − nnᵀ, n = (1,1,1)/√3) plus a
        // little thickness along n.
        let n = DVec3::ONE.normalize();
        let cov = |r: usize, c: usize| (if r == c { 1.0 } else { 0.0 }) - 0.99 * n[r] * n[c];
        let a = [0, 1, 2].map(|r| [0, 1, 2].map(|c| cov(r, c)));
        let (lambda, v) = smallest_eigenpair(a);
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
    fn a_diagonal_matrix_gives_its_smallest_entry() {
        let (lambda, v) = smallest_eigenpair([[3.0, 0.0, 0.0], [0.0, 0.5, 0.0], [0.0, 0.0, 2.0]]);
        assert!((lambda - 0.5).abs() < 1e-12);
        assert!(v.dot(DVec3::Y).abs() > 1.0 - 1e-12);
    }
}
