//! Regression (issue 4, item 3: no input makes lot quadratic): far outliers make the neighbours
//! stage superlinear. A 20k-point sphere of radius 1 takes 0.16 s in `neighbours` (threads: 1);
//! with 8 outliers at the corners of a cube ±1e8 it takes 3.8 s, and 100k points on a sphere of
//! radius 1e-4 with outliers at ±1e4 take 91 s in all
//! (`worst_case_scaling::hundred_thousand_points_in_one_cell_with_far_outliers`).
//! Fixed by sizing and placing the grid from the bulk of the cloud (1st to 99th percentile,
//! origin at the median): 0.48 s and 1.3 s.

mod common;
use common::*;
use lot::Stage;
use std::time::Duration;

fn neighbours_time(pts: &[[f32; 3]]) -> Duration {
    let params = lot::Params {
        threads: 1,
        ..lot::Params::default()
    };
    let mesh = lot::triangulate(pts, &params).unwrap();
    mesh.summary
        .stage_times
        .iter()
        .find(|(s, _)| *s == Stage::Neighbours)
        .map(|&(_, d)| d)
        .unwrap()
}

#[test]
fn far_outliers_do_not_slow_the_neighbour_search() {
    let pts = sphere(20_000, 1.0, [0.0; 3], &mut Rng(21));
    let plain = neighbours_time(&pts);
    let mut with = pts.clone();
    for c in 0..8 {
        with.push([0, 1, 2].map(|a| if c >> a & 1 == 1 { 1e8 } else { -1e8 }));
    }
    let outliers = neighbours_time(&with);
    assert!(
        outliers < plain * 3 + Duration::from_millis(500),
        "neighbours: {plain:?} without the 8 outliers, {outliers:?} with them"
    );
}
