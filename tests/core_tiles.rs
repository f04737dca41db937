//! Clouds large enough to be grown as several tiles in parallel (see `tiles`): the seams between
//! tiles are grown shut, the tiles agree on orientation, and the mesh does not depend on the
//! number of threads.

mod common;
use common::*;
use lot::{Params, topology::MeshReport, triangulate};

fn run(points: &[[f32; 3]], threads: usize) -> lot::Triangulation {
    let params = Params {
        threads,
        ..Params::default()
    };
    triangulate(points, &params).expect("triangulates")
}

/// A seam left open, or two tiles facing opposite ways (whose fronts can never be joined),
/// shows as long loops along the tile faces and as separate components; what may remain are
/// the holes any front leaves where it meets itself, a few tens of edges at most, while a seam
/// runs along a tile face of hundreds.
fn assert_seams_closed(points: &[[f32; 3]], mesh: &lot::Triangulation) -> MeshReport {
    let report = assert_clean(points, mesh);
    assert_eq!(mesh.summary.components, 1, "{:?}", mesh.summary);
    assert!(used_share(mesh) >= 0.998, "used {}", used_share(mesh));
    assert!(
        report.longest_boundary_loop <= 2 * Params::default().max_hole_edges,
        "long loops: {report:?}"
    );
    assert!(
        report.boundary_loops * 1000 <= 3 * points.len(),
        "too many holes: {report:?}"
    );
    report
}

#[test]
fn a_sphere_grown_in_tiles_is_one_surface_whatever_the_threads() {
    let points = sphere(150_000, 1.0, [0.0; 3], &mut Rng(5));
    let one = run(&points, 1);
    let two = run(&points, 2);
    assert_eq!(
        one.triangles, two.triangles,
        "the mesh depends on the thread count"
    );
    assert_seams_closed(&points, &one);
}

#[test]
fn a_torus_grown_in_tiles_agrees_on_orientation_across_its_hole() {
    let points = torus(600, 200, 1.0, 0.35, &mut Rng(9));
    assert_seams_closed(&points, &run(&points, 2));
}
