//! Worst cases stay O(k·n) (issue 4, item 3): identical points, collinear points, and everything in
//! one grid cell with far outliers. The default run uses 100k points with a generous time bound
//! (a quadratic stage would take minutes there); the 1M versions are `#[ignore]`d benchmarks:
//!
//!     cargo test --release --test worst_case_scaling -- --ignored --nocapture
//!
//! which print the time of each case and the ratio to a 4× smaller run (linear: ~4, quadratic: 16).

mod common;
use common::*;
use lot::{Error, Params, PointStatus, Triangulation, triangulate};
use std::time::{Duration, Instant};

/// Generous: each 100k case takes well under a second on one core today.
const BOUND_100K: Duration = Duration::from_secs(30);

fn identical(n: usize) -> Vec<[f32; 3]> {
    vec![[3.0, -2.0, 0.5]; n]
}

fn collinear(n: usize) -> Vec<[f32; 3]> {
    (0..n)
        .map(|i| {
            let t = i as f32 * 1e-3;
            [1.0 + 0.6 * t, 2.0 + 0.8 * t, 5.0]
        })
        .collect()
}

/// `n` points on a sphere of radius 1e-4 (a surface, all in what a bounding-box grid would make
/// one cell), plus 8 outliers at the corners of a cube 2e4 wide.
fn one_cell(n: usize) -> Vec<[f32; 3]> {
    let mut pts = sphere(n, 1e-4, [0.0; 3], &mut Rng(21));
    for c in 0..8 {
        pts.push([0, 1, 2].map(|a| if c >> a & 1 == 1 { 1e4 } else { -1e4 }));
    }
    pts
}

/// `n` random points filling a cube of side 1e-3 (a volume, no surface), plus 8 far outliers.
fn one_cell_volume(n: usize) -> Vec<[f32; 3]> {
    let mut rng = Rng(23);
    let mut pts: Vec<[f32; 3]> = (0..n)
        .map(|_| [rng.next_f32(), rng.next_f32(), rng.next_f32()].map(|c| c * 1e-3))
        .collect();
    for c in 0..8 {
        pts.push([0, 1, 2].map(|a| if c >> a & 1 == 1 { 1e4 } else { -1e4 }));
    }
    pts
}

fn timed(pts: &[[f32; 3]]) -> (Result<Triangulation, Error>, Duration) {
    let params = Params {
        threads: 1,
        ..Params::default()
    };
    let start = Instant::now();
    let r = triangulate(pts, &params);
    (r, start.elapsed())
}

fn check_identical(n: usize) -> Duration {
    let (r, t) = timed(&identical(n));
    assert!(
        matches!(r, Err(Error::TooFewPoints { distinct: 1, .. })),
        "{r:?}"
    );
    t
}

fn check_collinear(n: usize) -> Duration {
    let (r, t) = timed(&collinear(n));
    assert!(matches!(r, Err(Error::Collinear { .. })), "{r:?}");
    t
}

fn check_one_cell(pts: Vec<[f32; 3]>, min_used: f64) -> Duration {
    let (r, t) = timed(&pts);
    let mesh = r.unwrap();
    let report = lot::topology::analyze(pts.len(), &mesh.triangles);
    assert!(report.is_clean(), "{report:?}");
    assert!(
        used_share(&mesh) >= min_used,
        "used {} of the cluster",
        used_share(&mesh)
    );
    // The outliers have nothing to join.
    let n = pts.len();
    assert!(
        (n - 8..n).all(|i| mesh.point_status[i] == PointStatus::Unused),
        "an outlier is meshed"
    );
    t
}

#[test]
fn hundred_thousand_identical_points() {
    let t = check_identical(100_000);
    assert!(t < BOUND_100K, "took {t:?}");
}

#[test]
fn hundred_thousand_collinear_points() {
    let t = check_collinear(100_000);
    assert!(t < BOUND_100K, "took {t:?}");
}

#[test]
fn hundred_thousand_points_in_one_cell_with_far_outliers() {
    let t = check_one_cell(one_cell(100_000), 0.95);
    assert!(t < BOUND_100K, "took {t:?}");
}

#[test]
fn twenty_thousand_points_filling_one_cell_with_far_outliers() {
    // A volume is no surface: the mesh may be poor, but it must be clean and come quickly.
    let t = check_one_cell(one_cell_volume(20_000), 0.0);
    assert!(t < BOUND_100K, "took {t:?}");
}

fn report(name: &str, small: Duration, big: Duration) {
    let ratio = big.as_secs_f64() / small.as_secs_f64().max(1e-6);
    println!(
        "{name}: 250k {:.3} s, 1M {:.3} s, ratio {ratio:.1} (linear 4, quadratic 16)",
        small.as_secs_f64(),
        big.as_secs_f64()
    );
    assert!(big < Duration::from_secs(120), "{name}: 1M took {big:?}");
}

#[test]
#[ignore = "benchmark: 1M points per case, ~1 minute; run with --ignored --nocapture"]
fn million_point_worst_cases() {
    report(
        "identical",
        check_identical(250_000),
        check_identical(1_000_000),
    );
    report(
        "collinear",
        check_collinear(250_000),
        check_collinear(1_000_000),
    );
    report(
        "one cell (sphere of radius 1e-4) + outliers",
        check_one_cell(one_cell(250_000), 0.9),
        check_one_cell(one_cell(1_000_000), 0.9),
    );
    report(
        "one cell (filled cube) + outliers",
        check_one_cell(one_cell_volume(250_000), 0.0),
        check_one_cell(one_cell_volume(1_000_000), 0.0),
    );
}
