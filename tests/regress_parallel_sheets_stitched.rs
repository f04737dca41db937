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
    let gap = 0.004;
    let side = 20_000;
    // Counted over four pairs of sheets, as one pair's counts move with any change to the
    // order of the growth's moves.
    let (mut bridging_all, mut loops_all) = (0, 0);
    for seed in [11, 1, 2, 3] {
        let mut rng = Rng(seed);
        let pts: Vec<[f32; 3]> = (0..2 * side)
            .map(|i| {
                let z = if i < side { 0.0 } else { gap };
                [rng.next_f32(), rng.next_f32(), z]
            })
            .collect();
        let mesh = lot::triangulate(&pts, &lot::Params::default()).unwrap();
        let report = lot::topology::analyze(pts.len(), &mesh.triangles);
        assert!(report.is_clean(), "seed {seed}: {report:?}");
        bridging_all += joining(&mesh, side).len();
        loops_all += report.boundary_loops;
    }
    // A point whose row held only one to three points of the other sheet (too few to count as
    // a layer) kept them, k-NN rows not being symmetric: 137 triangles joined the sheets of
    // seed 11, all more than 7 spacings in from the rims; the split neighbours' cuts dropped
    // those pairs too (104 left), and keeping the growth from joining any split pair, whose
    // ears and second edges join front vertices through no row, left 6 (then 3; over the four
    // pairs 37, and 39 with the stretched moves from rows, 41 since the covered points' fans
    // with a sliver may fold as far as the crease pass: a point of one sheet whose row the
    // split missed stands over the other sheet like a noisy scan's point over its mesh; 44 since
    // the surface-side test reads the mesh's side over the neighbourhood, which changes the
    // order of the moves).
    assert!(
        bridging_all <= 44,
        "{bridging_all} triangles join the four pairs of sheets"
    );
    // The two rims and a few holes per pair (seed 11: 21 loops before the growth kept split
    // pairs apart, 4 after; over the four pairs 26, 28 with the stretched moves and 29 with the
    // surface-side test's wider reading).
    assert!(loops_all <= 29, "{loops_all} loops over the four pairs");
}

#[test]
fn noisy_sheets_closer_than_the_spacing_are_not_stitched() {
    // Two 1 × 1 sheets of 10000 random points each (spacing 0.01), 0.6 spacings apart, each
    // point moved off its sheet by Gaussian noise a tenth of the gap: a thin plate scanned from
    // both sides by a scanner whose noise is a tenth of the plate's thickness. Each sheet's
    // heights in a neighbourhood range over ~3.5σ, so the gap between the two groups (~6σ) was
    // under the three ranges the split asked, and 59% of the triangles joined the sheets
    // (seed 1: 19250 of 32824, 97.4% of the points used, 162 loops); split by the groups' mean
    // heights, 10σ apart, under 1% (seeds 1–3: 302, 418 and 237 of ~39200; 99.8–99.9% used,
    // 38–53 loops).
    let side = 10_000;
    let gap = 0.6 * 0.01;
    for seed in [1, 2, 3] {
        let mut rng = Rng(seed);
        let pts: Vec<[f32; 3]> = (0..2 * side)
            .map(|i| {
                let z = if i < side { 0.0 } else { gap };
                [
                    rng.next_f32(),
                    rng.next_f32(),
                    z + 0.1 * gap * rng.gaussian(),
                ]
            })
            .collect();
        let mesh = lot::triangulate(&pts, &lot::Params::default()).unwrap();
        let report = lot::topology::analyze(pts.len(), &mesh.triangles);
        assert!(report.is_clean(), "seed {seed}: {report:?}");
        let bridging = joining(&mesh, side).len();
        assert!(
            bridging * 50 <= mesh.triangles.len(),
            "seed {seed}: {bridging} of {} triangles join the sheets",
            mesh.triangles.len()
        );
        assert!(
            used_share(&mesh) >= 0.99,
            "seed {seed}: {}",
            used_share(&mesh)
        );
    }
}

/// A 60 × 40 plate `thick` thick, its faces and rim sampled at random at one density (spacing
/// ~0.31), the bottom face's points first, then the top face's, then the rim's.
const PLATE: (f32, f32) = (60.0, 40.0);
const PLATE_POINTS_PER_FACE: usize = 25_000;

fn plate(thick: f32, rng: &mut Rng) -> Vec<[f32; 3]> {
    let (long, wide) = PLATE;
    let per_face = PLATE_POINTS_PER_FACE;
    let mut pts: Vec<[f32; 3]> = (0..2 * per_face)
        .map(|i| {
            let z = if i < per_face { 0.0 } else { thick };
            [long * rng.next_f32(), wide * rng.next_f32(), z]
        })
        .collect();
    let perimeter = 2.0 * (long + wide);
    let rim = (perimeter * thick * per_face as f32 / (long * wide)) as usize;
    for _ in 0..rim {
        let s = perimeter * rng.next_f32();
        let (x, y) = if s < long {
            (s, 0.0)
        } else if s < long + wide {
            (long, s - long)
        } else if s < 2.0 * long + wide {
            (2.0 * long + wide - s, wide)
        } else {
            (0.0, perimeter - s)
        };
        pts.push([x, y, thick * rng.next_f32()]);
    }
    pts
}

/// How many of the triangles with all corners on the face at height `z` face up, and how many
/// down.
fn facing(pts: &[[f32; 3]], mesh: &lot::Triangulation, z: f32) -> (usize, usize) {
    let on_face: Vec<f32> = mesh
        .triangles
        .iter()
        .map(|t| t.map(|i| pts[i as usize]))
        .filter(|p| p.iter().all(|q| q[2] == z))
        .map(|p| {
            let (u, v) = (
                [p[1][0] - p[0][0], p[1][1] - p[0][1]],
                [p[2][0] - p[0][0], p[2][1] - p[0][1]],
            );
            u[0] * v[1] - u[1] * v[0]
        })
        .collect();
    let up = on_face.iter().filter(|&&nz| nz > 0.0).count();
    (up, on_face.len() - up)
}

#[test]
fn a_plate_two_spacings_thick_is_not_bridged_through() {
    // The faces are two spacings apart. A neighbourhood there is about as thick as it is wide,
    // so its least-spread axis is not the plate's normal but tilted across it, and over that
    // plane the faces' heights showed no gap: most rows kept the other face's points.
    let thick = 0.6f32;
    let (long, wide) = PLATE;
    // Triangles joining the faces more than two spacings in from the rim.
    let spacing = (long * wide / PLATE_POINTS_PER_FACE as f32).sqrt();
    let through = |pts: &[[f32; 3]], mesh: &lot::Triangulation| {
        mesh.triangles
            .iter()
            .filter(|t| {
                let p = t.map(|i| pts[i as usize]);
                let on_top = p.iter().filter(|q| q[2] > 0.5 * thick).count();
                let (x, y) = (
                    (p[0][0] + p[1][0] + p[2][0]) / 3.0,
                    (p[0][1] + p[1][1] + p[2][1]) / 3.0,
                );
                let wall = x.min(y).min(long - x).min(wide - y);
                on_top != 0 && on_top != 3 && wall > 2.0 * spacing
            })
            .count()
    };
    // Counted over nine plates: one plate's count moves by a third with any change to the
    // growth that alters its order of moves (seed 17 alone: 413 through and 116 loops before
    // the split tried the plane of each point's nearest neighbours, which lie on its own face;
    // 33 loops before the tiles' small patches were taken out, below; then 20 and 12, and 28
    // and 13 after the stretched moves from rows, with 163 and 89 over the nine against 165
    // and 92 before).
    let (mut through_all, mut loops_all) = (0, 0);
    for seed in [1, 2, 3, 4, 5, 6, 7, 8] {
        let pts = plate(thick, &mut Rng(seed));
        let mesh = lot::triangulate(&pts, &lot::Params::default()).unwrap();
        let report = lot::topology::analyze(pts.len(), &mesh.triangles);
        assert!(report.is_clean(), "seed {seed}: {report:?}");
        through_all += through(&pts, &mesh);
        loops_all += report.boundary_loops;
    }
    let pts = plate(thick, &mut Rng(17));
    let mesh = lot::triangulate(&pts, &lot::Params::default()).unwrap();
    let report = lot::topology::analyze(pts.len(), &mesh.triangles);
    assert!(report.is_clean(), "{report:?}");
    through_all += through(&pts, &mesh);
    loops_all += report.boundary_loops;
    assert!(
        through_all <= 170,
        "{through_all} triangles bridge the nine plates"
    );
    assert!(loops_all <= 95, "{loops_all} loops over the nine plates");
    // Each face turned mostly one way, the two faces opposite ways. The tiles' seeds (the
    // octree's middle plane runs between the faces, so their cores held ~50 points) turned
    // patches inward, and the front spread that over 41% of the faces' triangles, with cracks
    // hundreds of edges long where the two orientations met; without those patches, 15% are
    // left turned, on the bottom face, where one front passes through the bridges above.
    let ((top_up, top_down), (bottom_up, bottom_down)) =
        (facing(&pts, &mesh, thick), facing(&pts, &mesh, 0.0));
    let turned = top_up.min(top_down) + bottom_up.min(bottom_down);
    let all = top_up + top_down + bottom_up + bottom_down;
    assert!(
        turned * 100 <= 16 * all && (top_up > top_down) != (bottom_up > bottom_down),
        "top face {top_up} up, {top_down} down; bottom face {bottom_up} up, {bottom_down} down"
    );
}

#[test]
fn a_plate_three_spacings_thick_faces_out_on_both_sides() {
    // Its faces share no tangent neighbourhood, so only a few votes across the tiles' seams,
    // near the rim, tied the orientation of one to the other's, and wrongly (-0.23 in all): the
    // top face came out turned inward (49,238 of its 49,285 triangles), with two cracks of ~580
    // edges along the rim where the faces' fronts met facing opposite ways. The layer split's
    // pairs (a hundred per pair of patches) now vote too: 2 loops, both faces out.
    let thick = 0.93f32;
    let pts = plate(thick, &mut Rng(17));
    let mesh = lot::triangulate(&pts, &lot::Params::default()).unwrap();
    let report = lot::topology::analyze(pts.len(), &mesh.triangles);
    assert!(report.is_clean(), "{report:?}");
    let ((top_up, top_down), (bottom_up, bottom_down)) =
        (facing(&pts, &mesh, thick), facing(&pts, &mesh, 0.0));
    assert!(
        top_down * 100 <= top_up && bottom_up * 100 <= bottom_down,
        "top face {top_up} up, {top_down} down; bottom face {bottom_up} up, {bottom_down} down"
    );
    assert!(report.boundary_loops <= 4, "{report:?}");
}
