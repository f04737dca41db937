//! Regression (issue 4, catalogue): two parallel 4 × 4 jittered grids of spacing 1, 0.5 apart
//! (closer than the spacing), must be meshed as two sheets; lot 0.1.0 stitched them: 19 of its 25
//! triangles had vertices on both sheets (30 × 30 grids: 1359 bridging triangles). Fixed by
//! splitting two-layer neighbourhoods (`src/layers.rs`).
//! The full case is `catalogue_degenerate::two_parallel_sheets_closer_than_the_spacing_are_not_stitched`.

mod common;
use common::*;

/// The triangles with corners on both sheets (points below `lower` are the first sheet).
fn joining(mesh: &lot::Triangulation, lower: usize) -> Vec<&[u32; 3]> {
    mesh.triangles
        .iter()
        .filter(|t| {
            let low = t.iter().filter(|&&i| (i as usize) < lower).count();
            low != 0 && low != 3
        })
        .collect()
}

#[test]
fn parallel_sheets_half_a_spacing_apart_are_not_stitched() {
    for gap in [0.5f32, 0.3, 0.1] {
        let mut rng = Rng(5);
        let mut pts = plane(4, 4, &mut rng);
        let lower = pts.len();
        pts.extend(
            plane(4, 4, &mut rng)
                .into_iter()
                .map(|[x, y, _]| [x, y, gap]),
        );
        let mesh = lot::triangulate(&pts, &lot::Params::default()).unwrap();
        let report = lot::topology::analyze(pts.len(), &mesh.triangles);
        assert!(report.is_clean(), "{report:?}");
        let bridging = joining(&mesh, lower);
        assert!(
            bridging.is_empty(),
            "gap {gap}: {} of {} triangles join the sheets, e.g. {:?}",
            bridging.len(),
            mesh.triangles.len(),
            &bridging[..bridging.len().min(3)]
        );
    }
}

#[test]
fn randomly_sampled_sheets_closer_than_the_spacing_are_not_stitched() {
    // Two 1 × 1 sheets of 20000 random points each (spacing ~0.007), 0.004 apart, as a thin
    // plate scanned from both sides. A neighbourhood's own plane tilts towards the side whose
    // points it happens to hold more of, which smeared the two sides' heights together: a third
    // of the points kept the other side's neighbours, and 14% of the triangles joined the sides
    // (9888); split, each point kept about half its row, and the sheets grown from half-rows
    // kept 271 loops, until the rows were refilled from their own sheet.
    let mut rng = Rng(11);
    let gap = 0.004;
    let side = 20_000;
    let pts: Vec<[f32; 3]> = (0..2 * side)
        .map(|i| {
            let z = if i < side { 0.0 } else { gap };
            [rng.next_f32(), rng.next_f32(), z]
        })
        .collect();
    let mesh = lot::triangulate(&pts, &lot::Params::default()).unwrap();
    let report = lot::topology::analyze(pts.len(), &mesh.triangles);
    assert!(report.is_clean(), "{report:?}");
    // A point whose row held only one to three points of the other sheet (too few to count as
    // a layer) kept them, k-NN rows not being symmetric: 137 triangles joined the sheets, all
    // more than 7 spacings in from the rims; the split neighbours' cuts dropped those pairs
    // too (104 left), and keeping the growth from joining any split pair, whose ears and
    // second edges join front vertices through no row, left 6.
    let bridging = joining(&mesh, side).len();
    assert!(
        bridging <= 6,
        "{bridging} of {} triangles join the sheets",
        mesh.triangles.len()
    );
    // The two rims and a few holes (21 before the growth kept split pairs apart, 4 after).
    assert!(report.boundary_loops <= 6, "{report:?}");
}
