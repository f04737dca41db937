//! The real clouds of `../shared/data` (see its MANIFEST.md). Each test says loudly when the data
//! is absent (a user's fresh clone); CI has it. The small clouds are also committed under
//! `tests/data/` and tested there unconditionally.

mod common;
use common::*;
use lot::{Params, triangulate};
use std::path::PathBuf;

fn committed(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

fn run(path: &std::path::Path) -> (Vec<[f32; 3]>, lot::Triangulation, lot::topology::MeshReport) {
    eprintln!("cloud {}", path.display());
    let pts = read_xyz(path);
    let mesh = triangulate(&pts, &Params::default()).expect("triangulates");
    let report = assert_clean(&pts, &mesh);
    (pts, mesh, report)
}

#[test]
fn kitten_is_closed_with_genus_one() {
    let (_, mesh, report) = run(&committed("kitten.ply"));
    assert_eq!(report.boundary_loops, 0, "{report:?}");
    assert_eq!(report.euler_characteristic, 0);
    assert_eq!(report.components, 1);
    assert_eq!(mesh.summary.unused_points, 0);
}

#[test]
fn half_sphere_keeps_exactly_its_one_boundary() {
    let (_, mesh, report) = run(&committed("half.ply"));
    assert_eq!(report.boundary_loops, 1, "{report:?}");
    assert_eq!(report.components, 1);
    assert_eq!(mesh.summary.unused_points, 0);
}

#[test]
fn ball_gives_the_papers_760_triangles_closed_genus_zero() {
    let (_, mesh, report) = run(&committed("ball.ply"));
    // 441 grid points, 382 geometrically distinct (the poles and the seam repeat).
    assert_eq!(mesh.summary.merged_duplicates, 59);
    assert_eq!(mesh.triangles.len(), 760);
    assert_eq!(report.boundary_loops, 0);
    assert_eq!(report.euler_characteristic, 2);
    assert_eq!(report.components, 1);
    assert_eq!(mesh.summary.unused_points, 0);
}

#[test]
fn bunny_sample_is_manifold_and_oriented() {
    let (_, mesh, _) = run(&committed("bun0.ply"));
    assert!(used_share(&mesh) >= 0.95, "{}", used_share(&mesh));
}

#[test]
fn every_shared_cloud_is_manifold_oriented_and_free_of_intersections() {
    for name in [
        "cgal_oni_1435",
        "paper_beethoven_2655",
        "stanford_bunny_35947",
        "horse_48485",
    ] {
        let Some(path) = shared_cloud(name) else {
            continue;
        };
        let (pts, mesh, report) = run(&path);
        eprintln!(
            "{name}: {} triangles, {} loops, {} components",
            mesh.triangles.len(),
            report.boundary_loops,
            report.components
        );
        // Issue 2's bar (Beethoven, the lowest, at 99.6%).
        assert!(
            used_share(&mesh) >= 0.99,
            "{name}: used {}",
            used_share(&mesh)
        );
        // Models closed but for a few holes face outward, as closed ones do: the Stanford
        // bunny, whose five true holes kept it from counting as closed, came out inside out
        // (its largest tile patch's seed guessed inward); the caps over its holes close it now.
        let volume = enclosed_volume(&pts, &mesh);
        assert!(volume > 0.0, "{name}: encloses {volume}, inside out");
    }
}

/// Issue 2 wants the closed models closed; they are not yet. These are the loops they keep
/// (the fold-aware hole triangulation took the horse from 14 to 12, the bunny from 8 to 6, igea
/// from 4 to 3, the late hole sweeps the horse to 11) and the points they leave out (the points
/// under the mesh took the horse from 16 to 15, the bunny from 6 to 5; their cavities grown
/// across folds the horse to 10, igea to 0, the bunny to 2; the crease pass's 135° folds took
/// the horse to 10 loops but 16 unused, igea to 1 loop, the bunny to 5, its true holes; the
/// covered points' fans without the free-sector test the horse to 15 unused, the bunny to 1;
/// the hole sweeps allowed to close over free points last the horse to 9 loops, 12 unused;
/// their fills folding as far as the crease pass with 10° triangles to 8 loops, 14 unused;
/// the growth refusing stacked triangles igea 1M, a random sampling, from 178 loops and 27
/// unused to 6 and 16; the covered points' fans folding as far as the crease pass unless they
/// hold a sliver, the horse to 8 unused, igea 1M to 14, the bunny to 0; the last hole sweeps
/// judging fills by the stacking guard rather than the free sectors igea 1M to 5 loops; the
/// quadrilateral holes let their diagonals reach past the fillers' bound, igea 1M to 1; the
/// relaxed pass's stretched moves along rows, igea 1M to 0 loops; the flat ends of parts capped,
/// the horse's three hoof soles, to 5 loops; the folds next to a hole taken out with it, igea
/// to 0 loops and 1 unused; islands grown wrong side out taken out and regrown, the horse to 4
/// loops and 3 unused): more is a regression.
#[test]
fn closed_models_keep_no_more_loops_than_measured() {
    for (name, at_most, unused_at_most) in [
        ("horse_48485", 4, 3),
        ("igea_134345", 0, 1),
        ("igea_1M_sampled", 0, 14),
        // The truth's own five, the holes in its base (one point more unused since the growth
        // keeps the layer split's pairs apart: its base folds back there).
        ("stanford_bunny_35947", 5, 1),
    ] {
        let Some(path) = shared_cloud(name) else {
            continue;
        };
        let (_, mesh, report) = run(&path);
        assert!(
            report.boundary_loops <= at_most,
            "{name}: {} loops, at most {at_most} expected",
            report.boundary_loops
        );
        assert!(
            mesh.summary.unused_points <= unused_at_most,
            "{name}: {} points unused, at most {unused_at_most} expected",
            mesh.summary.unused_points
        );
    }
}

/// The raw multi-scan bunny without denoising: ten overlapping noisy scans, where every
/// interpolating peer breaks (CGAL's advancing front leaves 3309 holes and spans triangles out to
/// the outliers, ball pivoting leaves bowties). lot's mesh stays clean; these are the loops and
/// unused points measured when the hole sweeps were let close over free points and fold as far
/// as the crease pass with 10° triangles (before: 4316 loops, 7109 unused), then the growth
/// refusing stacked triangles (3315 loops, 6895 unused, 21 components before), and the layer
/// split finding tilted two-layer neighbourhoods (6897 unused before), then the covered points'
/// fans folding as far as the crease pass unless they hold a sliver (6907 unused before: 98.1%
/// of the points used, under issue 2's 99%): more is a regression.
#[test]
fn raw_scans_without_denoising_stay_clean_with_no_more_loops_than_measured() {
    let Some(path) = shared_cloud("stanford_bunny_rawscans_362272") else {
        return;
    };
    let (_, mesh, report) = run(&path);
    // 3249 and 3513 before the growth kept the layer split's pairs apart; 3251, 3520 and 19
    // components before the last hole sweeps judged fills by the stacking guard rather than
    // the free sectors (2588 and 3382 before the split looked at thick neighbourhoods' nearest
    // points; 2589, 3384 and 15 components before the tiles' patches of fewer than k points
    // were left to the seam growth, which took the outdoor scan's boundary edges down by 15%
    // and fixed the plate of `regress_parallel_sheets_stitched`; 2593 and 3430 before the
    // quadrilateral holes let their diagonals reach past the fillers' bound; 2591, 3433 and 14
    // components before the repairs removed all the triangles they meant to; 2368, 3431 and 12
    // components before the relaxed pass's stretched moves along rows, which change the order
    // of the moves and so these counts a little either way: igea 1M lost its last loop; 2372,
    // 1803 unused and 13 components before the folds next to a hole were taken out with it,
    // which leaves four more specks of 4-10 triangles among the scans' outliers; 1534 loops,
    // 99.45% used and 17 components before the growth refused triangles facing against the
    // plane of their neighbourhood, which leaves three more specks of 3-6 triangles; 1516
    // loops and 99.43% used before that test read the mesh's side over the neighbourhood
    // rather than at the triangle's corners; 1415 loops, 2206 unused and 20 components before
    // the layer split also read two height groups whose means stand 8 pooled deviations apart
    // as two layers, which leaves three more patches of 10-39 triangles on a second layer;
    // 1414 loops and 2356 unused before the loops every filler left were let fold across a
    // ridge of 20°, 1237 and 2348 before the fans of points under the mesh were: issue 7's
    // 99.5% of the points used is met since; 1218 and 1592 before the islands grown wrong side
    // out were regrown).
    assert!(report.boundary_loops <= 1213, "{report:?}");
    assert!(
        mesh.summary.unused_points <= 1588,
        "{} points unused",
        mesh.summary.unused_points
    );
    assert!(used_share(&mesh) >= 0.995, "{:.4} used", used_share(&mesh));
    assert!(report.components <= 23, "{report:?}");
}

#[test]
fn horse_is_one_component() {
    // A seed stuck inside a hole used to stay a one- or two-triangle speck of its own.
    let Some(path) = shared_cloud("horse_48485") else {
        return;
    };
    let (_, mesh, report) = run(&path);
    assert_eq!(report.components, 1, "{report:?}");
    assert!(used_share(&mesh) >= 0.999, "used {}", used_share(&mesh));
}

#[test]
fn beethoven_merges_its_134_exact_duplicates() {
    let Some(path) = shared_cloud("paper_beethoven_2655") else {
        return;
    };
    let pts = read_xyz(&path);
    let mesh = triangulate(&pts, &Params::default()).unwrap();
    assert_eq!(mesh.summary.merged_duplicates, 134);
}

/// The volume a mesh encloses, from its vertices' centroid (a mesh with holes encloses it
/// nearly all the same when the holes are small).
fn enclosed_volume(pts: &[[f32; 3]], mesh: &lot::Triangulation) -> f64 {
    let centre = mesh
        .triangles
        .iter()
        .flatten()
        .map(|&i| glam::DVec3::from(pts[i as usize].map(f64::from)))
        .sum::<glam::DVec3>()
        / (3 * mesh.triangles.len()).max(1) as f64;
    mesh.triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| glam::DVec3::from(pts[i as usize].map(f64::from)) - centre);
            a.dot(b.cross(c)) / 6.0
        })
        .sum()
}
