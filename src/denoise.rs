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
use crate::surface_fit::{QUADRIC_TERMS, fit_quadric, quadric_at, tangent_plane};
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
    let radius = nbrs.radius2_of(i, pos).sqrt();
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

fn plane_rms(points: impl Iterator<Item = (f64, f64, f64)>) -> f64 {
    let (mut sum, mut n) = (0.0, 0usize);
    for (_, _, w) in points {
        sum += w * w;
        n += 1;
    }
    (sum / n.max(1) as f64).sqrt()
}

fn median(v: &mut [f32]) -> f32 {
    if v.is_empty() {
        return 0.0;
    }
    let mid = v.len() / 2;
    *v.select_nth_unstable_by(mid, |a, b| a.total_cmp(b)).1
}
