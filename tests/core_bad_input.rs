//! Bad input gets a clear error that names what is wrong, and nothing else happens.

use lot::{Error, Params, triangulate};

#[test]
fn empty_one_and_two_points_are_too_few() {
    for n in 0..3 {
        let pts: Vec<[f32; 3]> = (0..n).map(|i| [i as f32, 0.0, 0.0]).collect();
        match triangulate(&pts, &Params::default()) {
            Err(Error::TooFewPoints { points, distinct }) => assert_eq!((points, distinct), (n, n)),
            other => panic!("{n} points: {other:?}"),
        }
    }
}

#[test]
fn identical_points_are_too_few_distinct_points() {
    let pts = vec![[1.5f32, -2.0, 3.0]; 1000];
    let err = triangulate(&pts, &Params::default()).unwrap_err();
    assert_eq!(
        err,
        Error::TooFewPoints {
            points: 1000,
            distinct: 1
        }
    );
    assert!(err.to_string().contains("1 distinct of 1000"));
}

#[test]
fn collinear_points_are_refused() {
    let pts: Vec<[f32; 3]> = (0..50)
        .map(|i| [i as f32, 2.0 * i as f32, -(i as f32)])
        .collect();
    assert!(matches!(
        triangulate(&pts, &Params::default()),
        Err(Error::Collinear { distinct: 50 })
    ));
}

#[test]
fn non_finite_coordinates_name_the_point() {
    for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
        let mut pts: Vec<[f32; 3]> = (0..30)
            .map(|i| [(i % 6) as f32, (i / 6) as f32, 0.0])
            .collect();
        pts[17][1] = bad;
        let err = triangulate(&pts, &Params::default()).unwrap_err();
        assert!(
            matches!(
                err,
                Error::NonFinite {
                    index: 17,
                    axis: 1,
                    ..
                }
            ),
            "{err:?}"
        );
        assert!(err.to_string().contains("point 17"), "{err}");
    }
}

#[test]
fn invalid_parameters_name_the_parameter() {
    let pts: Vec<[f32; 3]> = (0..30)
        .map(|i| [(i % 6) as f32, (i / 6) as f32, 0.0])
        .collect();
    let cases: Vec<(Params, &str)> = vec![
        (
            Params {
                k: 2,
                ..Params::default()
            },
            "k",
        ),
        (
            Params {
                max_normal_angle_deg: 0.0,
                ..Params::default()
            },
            "max_normal_angle_deg",
        ),
        (
            Params {
                max_normal_angle_deg: f32::NAN,
                ..Params::default()
            },
            "max_normal_angle_deg",
        ),
        (
            Params {
                min_edge_distance_ratio: -1.0,
                ..Params::default()
            },
            "min_edge_distance_ratio",
        ),
        (
            Params {
                max_edge_distance_ratio: 0.1,
                ..Params::default()
            },
            "max_edge_distance_ratio",
        ),
        (
            Params {
                duplicate_tolerance: 0.5,
                ..Params::default()
            },
            "duplicate_tolerance",
        ),
        (
            Params {
                max_hole_edges: 2,
                ..Params::default()
            },
            "max_hole_edges",
        ),
    ];
    for (p, name) in cases {
        match triangulate(&pts, &p) {
            Err(Error::InvalidParameter { name: got, .. }) => assert_eq!(got, name),
            other => panic!("{name}: {other:?}"),
        }
    }
}

#[test]
fn a_point_limit_is_enforced_before_any_work() {
    let pts: Vec<[f32; 3]> = (0..30)
        .map(|i| [(i % 6) as f32, (i / 6) as f32, 0.0])
        .collect();
    let err = triangulate(
        &pts,
        &Params {
            max_points: 10,
            ..Params::default()
        },
    )
    .unwrap_err();
    assert_eq!(
        err,
        Error::TooManyPoints {
            points: 30,
            limit: 10
        }
    );
}

#[test]
fn a_coplanar_patch_triangulates_as_a_plane() {
    let pts: Vec<[f32; 3]> = (0..400)
        .map(|i| [(i % 20) as f32 * 0.5, (i / 20) as f32 * 0.5, 7.0])
        .collect();
    let mesh = triangulate(&pts, &Params::default()).unwrap();
    assert_eq!(mesh.triangles.len(), 2 * 19 * 19);
    assert_eq!(mesh.summary.boundary_loops, 1);
}

#[test]
fn cancelling_from_the_callback_stops_the_run() {
    let pts: Vec<[f32; 3]> = (0..10_000)
        .map(|i| [(i % 100) as f32, (i / 100) as f32, 0.0])
        .collect();
    let mut calls = 0;
    let r = lot::triangulate_with_progress(&pts, &Params::default(), &mut |_, _| {
        calls += 1;
        if calls >= 3 {
            std::ops::ControlFlow::Break(())
        } else {
            std::ops::ControlFlow::Continue(())
        }
    });
    assert_eq!(r.unwrap_err(), Error::Cancelled);
}

#[test]
fn duplicates_are_merged_and_reported() {
    let mut pts: Vec<[f32; 3]> = (0..100)
        .map(|i| [(i % 10) as f32, (i / 10) as f32, 0.0])
        .collect();
    pts.push(pts[5]);
    pts.push([pts[7][0] + 1e-6, pts[7][1], 0.0]);
    let mesh = triangulate(&pts, &Params::default()).unwrap();
    assert_eq!(mesh.point_status[100], lot::PointStatus::Duplicate(5));
    assert_eq!(mesh.point_status[101], lot::PointStatus::Duplicate(7));
    assert_eq!(mesh.summary.merged_duplicates, 2);
    assert_eq!(mesh.triangles.len(), 162);
}
