//! Regression: clouds far from unit size. In lot before this test, a 20000-point unit sphere
//! scaled by 1e30 or 3e38 failed with `Error::Collinear` after merging 345 of its points as
//! duplicates (its squared distances overflow f32); scaled by 1e-30, all but 144 of its points
//! were merged (the products of its edges underflow) before the same error; a unit sphere with
//! two outliers at 1e30 was "collinear" too (the collinearity test's rounding bound overflowed
//! to infinity). The geometry now works on coordinates scaled by a power of two when the
//! cloud's typical size is beyond 2^±20, which changes no rounding: the mesh is the same at
//! every size.

mod common;
use common::*;
use lot::{Params, PointStatus};
use std::ops::ControlFlow;

fn triangulate_f64(points: &[[f64; 3]]) -> lot::Triangulation {
    lot::triangulate_f64(points, &Params::default(), &mut |_, _| {
        ControlFlow::Continue(())
    })
    .unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn a_sphere_meshes_the_same_at_every_power_of_two_scale() {
    let unit: Vec<[f64; 3]> = sphere(2000, 1.0, [0.0; 3], &mut Rng(7))
        .iter()
        .map(|p| p.map(f64::from))
        .collect();
    let reference = triangulate_f64(&unit);
    assert!(
        reference.triangles.len() > 3900,
        "{}",
        reference.triangles.len()
    );
    for e in [-1000, -300, -100, -30, 30, 100, 127, 300, 1000] {
        // In two factors: 2^-1060 alone is subnormal, and powi loses it.
        let (s1, s2) = (2f64.powi(e / 2), 2f64.powi(e - e / 2));
        let scaled: Vec<[f64; 3]> = unit.iter().map(|p| p.map(|c| c * s1 * s2)).collect();
        let mesh = triangulate_f64(&scaled);
        assert_eq!(mesh.triangles, reference.triangles, "scale 2^{e}");
        assert_eq!(mesh.summary.merged_duplicates, 0, "scale 2^{e}");
    }
    // Subnormal coordinates (2^-1060: 14 bits left, a slightly different point set), whose
    // scale back to unit size overflows as a single factor: still one closed surface.
    let (s1, s2) = (2f64.powi(-530), 2f64.powi(-530));
    let subnormal: Vec<[f64; 3]> = unit.iter().map(|p| p.map(|c| c * s1 * s2)).collect();
    let mesh = triangulate_f64(&subnormal);
    assert_eq!(mesh.summary.merged_duplicates, 0);
    assert_eq!(mesh.summary.boundary_loops, 0);
    assert_eq!(mesh.triangles.len(), 2 * unit.len() - 4);
}

#[test]
fn spheres_of_extreme_sizes_in_f32_are_meshed_not_refused() {
    for radius in [1e-30f32, 1e-20, 1e20, 1e30, 3e38] {
        let pts = sphere(2000, radius, [0.0; 3], &mut Rng(7));
        let mesh = lot::triangulate(&pts, &Params::default())
            .unwrap_or_else(|e| panic!("radius {radius}: {e}"));
        assert_eq!(mesh.summary.merged_duplicates, 0, "radius {radius}");
        assert_eq!(mesh.summary.boundary_loops, 0, "radius {radius}");
        assert_clean(&pts, &mesh);
    }
}

#[test]
fn outliers_beyond_f32_squares_are_left_unused() {
    let mut pts = sphere(500, 1.0, [0.0; 3], &mut Rng(3));
    pts.push([1e30, 0.0, 0.0]);
    pts.push([0.0, -1e30, 0.0]);
    let mesh = lot::triangulate(&pts, &Params::default()).unwrap_or_else(|e| panic!("{e}"));
    assert!(mesh.triangles.len() > 950, "{}", mesh.triangles.len());
    assert_eq!(mesh.point_status[500], PointStatus::Unused);
    assert_eq!(mesh.point_status[501], PointStatus::Unused);
}
