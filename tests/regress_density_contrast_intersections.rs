//! Regression (issue 4, catalogue): a plane whose 4 × 4 centre is sampled 1000 times denser (per
//! area) than the 20 × 20 grid around it. The mesh is manifold and oriented, but lot 0.1.0 makes
//! 23 pairs of intersecting triangles (397 with a 40 × 40 surround) — on a plane, where the
//! intersection guard should see every neighbour. Ratios 1:10 and 1:100 give none. It passes
//! since an earlier session's work on the intersection guard (found when the ignored tests were
//! re-run; the `ignore` had stayed).
//! The full case is `catalogue_degenerate::density_varying_one_to_a_thousand`.

mod common;
use common::*;

#[test]
fn a_thousandfold_denser_patch_in_a_plane_gives_no_intersections() {
    let mut rng = Rng(17);
    let mut pts = Vec::new();
    for i in 0..20 {
        for j in 0..20 {
            let (x, y) = (i as f32, j as f32);
            if !(8.0..12.0).contains(&x) || !(8.0..12.0).contains(&y) {
                pts.push([x + 0.2 * rng.next_f32(), y + 0.2 * rng.next_f32(), 0.0]);
            }
        }
    }
    let h = 1.0 / 1000f32.sqrt();
    let m = (4.0 / h) as usize;
    for i in 0..m {
        for j in 0..m {
            pts.push([
                8.0 + (i as f32 + 0.2 * rng.next_f32()) * h,
                8.0 + (j as f32 + 0.2 * rng.next_f32()) * h,
                0.0,
            ]);
        }
    }
    let mesh = lot::triangulate(&pts, &lot::Params::default()).unwrap();
    assert_clean(&pts, &mesh);
}
