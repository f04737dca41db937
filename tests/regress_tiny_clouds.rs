//! Regression: the smallest clouds that span a surface came out empty. Three points gave no
//! triangle and the four corners of a square none either: the seed triangle was made, then the
//! hole stage dissolved it as a "speck" — a component of one or two triangles, which on a real
//! scan is a seed stuck in a hole the fronts around it left. A speck is now dissolved only when
//! other mesh lies among its points' neighbours. (Two triangles 100 units apart in a six-point
//! cloud still lose one: with six points, every point's neighbours are all the others.)

use lot::{Params, PointStatus};

fn mesh(points: &[[f32; 3]]) -> lot::Triangulation {
    lot::triangulate(points, &Params::default()).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn three_points_make_one_triangle() {
    let m = mesh(&[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]);
    assert_eq!(m.triangles.len(), 1);
    assert_eq!(m.summary.boundary_loops, 1);
    assert!(m.point_status.iter().all(|s| *s == PointStatus::Used));
}

#[test]
fn a_square_makes_two_triangles() {
    let m = mesh(&[
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [1.0, 1.0, 0.0],
    ]);
    assert_eq!(m.triangles.len(), 2);
    assert_eq!(m.summary.boundary_loops, 1);
    assert!(m.point_status.iter().all(|s| *s == PointStatus::Used));
}
