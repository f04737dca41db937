//! Shapes that stop the paper's rules (issue 7 items 2 and 3): sharp 90° creases and corners,
//! and a density that varies 1:100 across one surface.

mod common;

use common::{Rng, assert_clean, used_share};
use glam::Vec3;
use lot::Params;

/// The surface of the cube [0, side]³ sampled on a jittered grid of spacing 1 per face; the
/// edges and corners are sampled once.
fn cube(side: usize, jitter: f32, rng: &mut Rng) -> Vec<[f32; 3]> {
    let s = side as f32;
    let mut out = Vec::new();
    for i in 0..=side {
        for j in 0..=side {
            for k in 0..=side {
                let on_face = [i, j, k].iter().any(|&c| c == 0 || c == side);
                if !on_face {
                    continue;
                }
                // Jitter only along the faces the point lies in, so it stays on the surface.
                let mut p = [i as f32, j as f32, k as f32];
                for (axis, c) in [i, j, k].into_iter().enumerate() {
                    if c != 0 && c != side {
                        p[axis] = (p[axis] + jitter * (rng.next_f32() - 0.5)).clamp(0.0, s);
                    }
                }
                out.push(p);
            }
        }
    }
    out
}

/// Distance from `p` (inside or on the cube [0, s]³) to the cube's surface.
fn to_cube_surface(p: Vec3, s: f32) -> f32 {
    let inside = p.min_element().min(s - p.max_element());
    inside.max(0.0)
}

/// The deepest triangle centroid below the cube's surface.
fn deepest_centroid(points: &[[f32; 3]], mesh: &lot::Triangulation, side: f32) -> f32 {
    mesh.triangles
        .iter()
        .map(|t| {
            let c = t
                .iter()
                .map(|&i| Vec3::from(points[i as usize]))
                .sum::<Vec3>()
                / 3.0;
            to_cube_surface(c, side)
        })
        .fold(0.0f32, f32::max)
}

#[test]
fn a_cube_with_sharp_edges_comes_out_closed() {
    for (side, seed) in [(12, 1), (20, 4), (30, 2), (30, 3)] {
        let points = cube(side, 0.3, &mut Rng(seed));
        let mesh = lot::triangulate(&points, &Params::default()).unwrap();
        let report = assert_clean(&points, &mesh);
        let s = &mesh.summary;
        // One piece across all twelve 90° creases and eight corners, the points used, at most
        // two small holes (before the crease-aware sector test: 3–6 pieces, one per face or two,
        // with the creases left open).
        assert_eq!(s.components, 1, "side {side}, seed {seed}: {s:?}");
        assert!(s.boundary_loops <= 2, "side {side}, seed {seed}: {s:?}");
        assert_eq!(report.boundary_loops, s.boundary_loops);
        assert!(
            used_share(&mesh) >= 0.995,
            "side {side}, seed {seed}: {s:?}"
        );
        // No triangle bridges a face or a whole corner region: none sinks a spacing deep.
        let deepest = deepest_centroid(&points, &mesh, side as f32);
        assert!(
            deepest < 1.0,
            "side {side}, seed {seed}: a centroid {deepest} inside"
        );
    }
}

#[test]
#[ignore = "known bug, issue 7 item 2: a triangle joining three faces can cut a cube's corner \
            (it folds 54.7° against each face, inside the paper's 60°)"]
fn no_triangle_cuts_a_cube_corner() {
    let side = 20;
    let points = cube(side, 0.3, &mut Rng(4));
    let mesh = lot::triangulate(&points, &Params::default()).unwrap();
    // A triangle across an edge has vertices on both faces, a spacing or less from the edge;
    // its centroid then sinks at most ~1/3 spacing below the surface. One that cuts a corner,
    // with a vertex on each of three faces a spacing from the corner, sinks ~2/3 spacing.
    let deepest = deepest_centroid(&points, &mesh, side as f32);
    assert!(
        deepest < 0.5,
        "a triangle centroid {deepest} inside the cube"
    );
}

/// A plane whose spacing grows geometrically from `fine` at x = 0 to 10 × `fine` (density
/// 1:100), rows of points at each spacing, jittered.
fn graded_plane(fine: f32, width: f32, rng: &mut Rng) -> Vec<[f32; 3]> {
    let mut out = Vec::new();
    let length = 40.0 * fine * 10.0;
    let mut x = 0.0f32;
    while x <= length {
        let h = fine * 10f32.powf(x / length);
        let mut y = 0.0f32;
        while y <= width {
            out.push([
                x + 0.2 * h * (rng.next_f32() - 0.5),
                y + 0.2 * h * (rng.next_f32() - 0.5),
                0.0,
            ]);
            y += h;
        }
        x += h;
    }
    out
}

#[test]
fn a_density_gradient_of_one_to_a_hundred_meshes_without_holes() {
    let points = graded_plane(0.1, 20.0, &mut Rng(8));
    let mesh = lot::triangulate(&points, &Params::default()).unwrap();
    assert_clean(&points, &mesh);
    assert_eq!(mesh.summary.components, 1, "{:?}", mesh.summary);
    assert_eq!(mesh.summary.boundary_loops, 1, "{:?}", mesh.summary);
    assert!(used_share(&mesh) >= 0.995, "used {}", used_share(&mesh));
    let a = lot::angles::angle_stats(
        &points
            .iter()
            .map(|p| p.map(f64::from))
            .collect::<Vec<[f64; 3]>>(),
        &mesh.triangles,
    );
    assert!(
        a.share_below(0) < 0.01,
        "slivers: {:.2}%",
        100.0 * a.share_below(0)
    );
}
