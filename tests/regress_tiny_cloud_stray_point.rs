//! Regression: in a cloud of fewer than k + 1 points every row holds every point, so one stray
//! reading far away (a scanner's sentinel value, a typo in a probe file) was the farthest
//! neighbour of all the others, and the duplicate tolerance, relative to that distance, merged
//! them all: a triangle plus a point at (1e6, 0, 0) failed with "got 2 distinct of 4", a
//! 20-point patch plus one at 1e6 with "got 1 distinct of 21". Their points are distinct and
//! a spacing apart; only the stray point should be left out.

use lot::PointStatus;

/// A 5 × 4 grid of unit spacing in the plane z = 0, each point nudged so no four are cocircular.
fn patch() -> Vec<[f32; 3]> {
    (0..20)
        .map(|i| {
            let (x, y) = ((i % 5) as f32, (i / 5) as f32);
            let nudge = 0.05 * ((i * 7 % 5) as f32 - 2.0) / 2.0;
            [x + nudge, y - nudge, 0.0]
        })
        .collect()
}

fn assert_stray_left_out(clean: &[[f32; 3]], far: f32) {
    let expected = lot::triangulate(clean, &lot::Params::default())
        .expect("the clean points mesh")
        .triangles;
    let mut pts = clean.to_vec();
    pts.push([far, 0.0, 0.0]);
    let mesh = lot::triangulate(&pts, &lot::Params::default())
        .unwrap_or_else(|e| panic!("{} points and one at {far}: {e}", clean.len()));
    assert_eq!(mesh.summary.merged_duplicates, 0, "stray at {far}");
    assert!(
        !mesh
            .point_status
            .iter()
            .any(|s| matches!(s, PointStatus::Duplicate(_))),
        "stray at {far}: a point was merged"
    );
    assert_eq!(mesh.point_status[clean.len()], PointStatus::Unused);
    assert_eq!(mesh.triangles, expected, "stray at {far}: the mesh changed");
}

#[test]
fn a_triangle_with_a_far_stray_point_is_still_a_triangle() {
    let tri = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
    for far in [1e4f32, 1e6, 1e30] {
        assert_stray_left_out(&tri, far);
    }
}

#[test]
fn a_small_patch_with_a_far_stray_point_meshes_as_without_it() {
    for far in [1e4f32, 1e6, 1e30] {
        assert_stray_left_out(&patch(), far);
    }
}
