//! The optional denoising step (`Params::denoise`, issue 7 item 5): overlapping noisy scans come
//! out as one layer, outliers are left out and reported, clean clouds are left alone.

mod common;

use common::{Rng, assert_clean};
use lot::{Params, PointStatus};

fn denoising() -> Params {
    Params {
        denoise: true,
        ..Params::default()
    }
}

/// Roughly Gaussian noise of standard deviation `sigma` (the sum of three uniforms).
fn noise(rng: &mut Rng, sigma: f32) -> f32 {
    let u = rng.next_f32() + rng.next_f32() + rng.next_f32() - 1.5;
    u * 2.0 * sigma
}

/// A uniform random point on the unit sphere, pushed radially to `radius`.
fn on_sphere(rng: &mut Rng, radius: f32) -> [f32; 3] {
    let z = 2.0 * rng.next_f32() - 1.0;
    let t = std::f32::consts::TAU * rng.next_f32();
    let r = (1.0 - z * z).sqrt();
    [radius * r * t.cos(), radius * r * t.sin(), radius * z]
}

/// Two "scans" of the unit sphere, `per_scan` random points each, the second misregistered
/// outward by `offset` and both with radial noise `sigma` (both in units of one scan's spacing).
fn double_layer_sphere(per_scan: usize, offset: f32, sigma: f32, rng: &mut Rng) -> Vec<[f32; 3]> {
    let spacing = (4.0 * std::f32::consts::PI / per_scan as f32).sqrt();
    let mut out = Vec::with_capacity(2 * per_scan);
    for scan in 0..2 {
        for _ in 0..per_scan {
            let r = 1.0 + spacing * (scan as f32 * offset + noise(rng, sigma));
            out.push(on_sphere(rng, r));
        }
    }
    out
}

/// Share of triangles whose normal is more than 45° from the radial direction: folds between
/// layers stand on edge, a single layer lies flat on the sphere.
fn share_folded(points: &[[f32; 3]], mesh: &lot::Triangulation) -> f64 {
    let folded = mesh
        .triangles
        .iter()
        .filter(|t| {
            let [a, b, c] = t.map(|i| glam::Vec3::from(points[i as usize]));
            let n = (b - a).cross(c - a).normalize_or_zero();
            let radial = ((a + b + c) / 3.0).normalize_or_zero();
            n.dot(radial).abs() < std::f32::consts::FRAC_1_SQRT_2
        })
        .count();
    folded as f64 / mesh.triangles.len().max(1) as f64
}

#[test]
fn a_noisy_double_layer_sphere_meshes_as_one_closed_layer() {
    let points = double_layer_sphere(12_000, 0.3, 0.1, &mut Rng(7));
    let raw = lot::triangulate(&points, &Params::default()).unwrap();
    let mesh = lot::triangulate(&points, &denoising()).unwrap();
    let report = assert_clean(&points, &mesh);
    let s = &mesh.summary;
    assert_eq!(s.components, 1, "{s:?}");
    assert!(s.boundary_loops <= 3, "{s:?}");
    assert!(report.boundary_loops <= 3);
    assert!(
        s.thinned_points > points.len() / 3,
        "one of two layers should go: {s:?}"
    );
    let folded = share_folded(&points, &mesh);
    assert!(folded < 0.002, "{:.2}% of triangles folded", 100.0 * folded);
    // Meshed as they are, the interleaved layers fold and tear: the step is what makes the
    // difference, not an easy input.
    assert!(
        raw.summary.boundary_loops > 20 * s.boundary_loops.max(1),
        "raw {} loops vs denoised {}",
        raw.summary.boundary_loops,
        s.boundary_loops
    );
}

#[test]
fn far_off_surface_points_are_reported_as_outliers() {
    let mut rng = Rng(11);
    let spacing = (4.0 * std::f32::consts::PI / 8000.0f32).sqrt();
    let mut points: Vec<[f32; 3]> = (0..8000).map(|_| on_sphere(&mut rng, 1.0)).collect();
    let strays: Vec<usize> = (0..40).map(|i| i * 200).collect();
    for &i in &strays {
        points[i] = points[i].map(|c| c * (1.0 + 3.0 * spacing));
    }
    let mesh = lot::triangulate(&points, &denoising()).unwrap();
    assert_clean(&points, &mesh);
    for &i in &strays {
        assert_eq!(mesh.point_status[i], PointStatus::Outlier, "point {i}");
    }
    assert!(
        mesh.summary.outliers < 2 * strays.len(),
        "surface points lost as outliers: {:?}",
        mesh.summary
    );
    assert_eq!(
        mesh.summary.outliers,
        count(&mesh, |s| *s == PointStatus::Outlier)
    );
}

#[test]
fn every_thinned_point_names_a_kept_neighbour() {
    let points = double_layer_sphere(3000, 0.3, 0.1, &mut Rng(3));
    let mesh = lot::triangulate(&points, &denoising()).unwrap();
    let spacing = (4.0 * std::f32::consts::PI / 3000.0f32).sqrt();
    let mut thinned = 0;
    for (i, s) in mesh.point_status.iter().enumerate() {
        if let PointStatus::Thinned(by) = *s {
            thinned += 1;
            let kept = mesh.point_status[by as usize];
            assert!(
                matches!(kept, PointStatus::Used | PointStatus::Unused),
                "point {i} thinned in favour of {by}, which is {kept:?}"
            );
            let d = glam::Vec3::from(points[i]).distance(glam::Vec3::from(points[by as usize]));
            assert!(d < 2.0 * spacing, "point {i} is {d} from {by}");
        }
    }
    assert_eq!(thinned, mesh.summary.thinned_points);
}

#[test]
fn a_clean_cloud_is_left_alone() {
    let points = common::plane(40, 40, &mut Rng(5));
    let plain = lot::triangulate(&points, &Params::default()).unwrap();
    let mesh = lot::triangulate(&points, &denoising()).unwrap();
    assert_eq!(mesh.summary.outliers, 0);
    assert_eq!(mesh.summary.thinned_points, 0);
    assert_eq!(mesh.triangles, plain.triangles);
    assert_eq!(mesh.point_status, plain.point_status);
}

#[test]
fn denoising_is_deterministic_across_thread_counts() {
    let points = double_layer_sphere(4000, 0.3, 0.1, &mut Rng(9));
    let one = lot::triangulate(
        &points,
        &Params {
            threads: 1,
            ..denoising()
        },
    )
    .unwrap();
    let two = lot::triangulate(
        &points,
        &Params {
            threads: 2,
            ..denoising()
        },
    )
    .unwrap();
    assert_eq!(one.triangles, two.triangles);
    assert_eq!(one.point_status, two.point_status);
}

#[test]
fn the_raw_bunny_scans_denoised_are_one_clean_layer() {
    let Some(path) = common::shared_cloud("stanford_bunny_rawscans_362272") else {
        return;
    };
    let points = common::read_xyz(&path);
    let mesh = lot::triangulate(&points, &denoising()).unwrap();
    let s = &mesh.summary;
    assert_clean(&points, &mesh);
    assert_eq!(s.components, 1, "{s:?}");
    // CGAL's advancing front leaves 3309 holes here and lot without denoising ~3900.
    assert!(s.boundary_loops < 60, "{s:?}");
    assert!(s.outliers > 0 && s.outliers < s.points / 50, "{s:?}");
    let used = count(&mesh, |p| *p == PointStatus::Used);
    assert!(used > s.points / 8, "only {used} points meshed: {s:?}");
}

fn count(mesh: &lot::Triangulation, f: impl Fn(&PointStatus) -> bool) -> usize {
    mesh.point_status.iter().filter(|s| f(s)).count()
}

#[test]
fn a_clean_curved_cloud_loses_few_points() {
    // The kitten (a clean 5210-point scan with ears and a tail): the noise estimate fits a
    // quadric, so curvature alone does not read as noise (a plane fit thinned a third of it).
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/kitten.ply");
    let points = common::read_xyz(&path);
    let mesh = lot::triangulate(&points, &denoising()).unwrap();
    assert_clean(&points, &mesh);
    let s = &mesh.summary;
    let lost = s.outliers + s.thinned_points;
    assert!(
        lost * 10 < s.points,
        "{lost} of {} points left out",
        s.points
    );
    assert_eq!(s.components, 1, "{s:?}");
}
