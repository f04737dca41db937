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
