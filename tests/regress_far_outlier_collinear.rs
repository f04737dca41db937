//! Regression: one far outlier makes a whole cloud "collinear". A 50-point sphere of radius 1 plus
//! one point at (1e7, 0, 0) fails with `Error::Collinear { distinct: 51 }` in lot 0.1.0 (at 1e6
//! it gives the sphere's 96 triangles). The points span a surface; the outlier should only be
//! left unused. Same through `triangulate_f64`, where precision is no excuse.

mod common;
use common::*;
use lot::PointStatus;
use std::ops::ControlFlow;

#[test]
fn one_far_outlier_does_not_make_a_sphere_collinear() {
    for far in [1e6f32, 1e7, 1e8] {
        let mut pts = sphere(50, 1.0, [0.0; 3], &mut Rng(21));
        pts.push([far, 0.0, 0.0]);
        let mesh = lot::triangulate(&pts, &lot::Params::default())
            .unwrap_or_else(|e| panic!("outlier at {far}: {e:?}"));
        assert!(
            mesh.triangles.len() >= 90,
            "outlier at {far}: {} triangles",
            mesh.triangles.len()
        );
        assert_eq!(mesh.point_status[50], PointStatus::Unused);
        let pts64: Vec<[f64; 3]> = pts.iter().map(|p| p.map(f64::from)).collect();
        let mesh = lot::triangulate_f64(&pts64, &lot::Params::default(), &mut |_, _| {
            ControlFlow::Continue(())
        })
        .unwrap_or_else(|e| panic!("f64, outlier at {far}: {e:?}"));
        assert!(mesh.triangles.len() >= 90);
    }
}

/// A second object far away is not a line either: a 400-point sphere with a 100-point one
/// 1e7 away along a skew axis gave `Error::Collinear` whenever the test's first point was on
/// the far sphere (its rounding bound was 16 ulp of 1e7 and a millionth of the distance to that
/// point, ~30 units, for every point of the near sphere). The near sphere meshes closed; the
/// far one, rounded to f32 a unit apart around the median, meshes as it can, cleanly.
#[test]
fn a_far_second_object_does_not_make_a_sphere_collinear() {
    for (seed, dir) in [
        (3u64, [1.0f64, 0.0, 0.0]),
        (4, [-1.0, 0.0, 0.0]),
        (5, [0.6, -0.48, 0.64]),
        (6, [-0.6, 0.48, -0.64]),
    ] {
        let near = sphere(400, 1.0, [0.0; 3], &mut Rng(seed));
        let far = sphere(100, 1.0, [0.0; 3], &mut Rng(seed + 1));
        let mut pts: Vec<[f64; 3]> = near.iter().map(|p| p.map(f64::from)).collect();
        pts.extend(
            far.iter()
                .map(|p| [0, 1, 2].map(|i| p[i] as f64 + 1e7 * dir[i])),
        );
        let mesh = lot::triangulate_f64(&pts, &lot::Params::default(), &mut |_, _| {
            ControlFlow::Continue(())
        })
        .unwrap_or_else(|e| panic!("far sphere along {dir:?}: {e:?}"));
        // Checked with the far sphere moved back to 10 in f64: in f32 at 1e7 its points are a unit
        // apart, where the guard's exact test saw them as they are.
        let back: Vec<[f32; 3]> = pts
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let shift = if i < 400 { 0.0 } else { 1e7 - 10.0 };
                [0, 1, 2].map(|a| (p[a] - shift * dir[a]) as f32)
            })
            .collect();
        assert_clean(&back, &mesh);
        let on_near = mesh
            .triangles
            .iter()
            .filter(|t| t.iter().all(|&v| v < 400))
            .count();
        assert_eq!(on_near, 2 * 400 - 4, "far sphere along {dir:?}");
    }
}
