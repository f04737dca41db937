//! The degenerate-geometry catalogue (issue 4, item 2): inputs that break naive triangulators.
//! Each case either gives a mesh that keeps every guarantee (indices in range, edge- and
//! vertex-manifold, oriented, no intersecting pairs) or the error that names the problem.

mod common;
use common::*;
use lot::{Error, Params, PointStatus, Triangulation, triangulate, triangulate_f64};
use std::ops::ControlFlow;
use std::time::{Duration, Instant};

fn no_progress() -> impl FnMut(lot::Stage, f32) -> ControlFlow<()> {
    |_, _| ControlFlow::Continue(())
}

/// The guarantees that hold for every mesh, without the intersection count (for the cases whose
/// points are given in f64 and would lose their geometry in f32).
fn assert_topology(n: usize, mesh: &Triangulation) -> lot::topology::MeshReport {
    assert!(mesh.triangles.iter().flatten().all(|&i| (i as usize) < n));
    assert_eq!(mesh.point_status.len(), n);
    let report = lot::topology::analyze(n, &mesh.triangles);
    assert!(
        report.is_clean(),
        "not manifold or not oriented: {report:?}"
    );
    report
}

fn normal(p: &[[f32; 3]], t: [u32; 3]) -> [f64; 3] {
    let [a, b, c] = t.map(|i| p[i as usize].map(f64::from));
    let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let v = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
    let n = [
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
    ];
    let l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    n.map(|x| x / l)
}

#[test]
fn all_collinear_is_a_collinear_error() {
    // Along an axis, along a skew direction, and with repeated points on the line.
    let dirs = [[1.0f32, 0.0, 0.0], [0.3, -0.7, 0.648]];
    for d in dirs {
        let pts: Vec<[f32; 3]> = (0..1000)
            .map(|i| {
                let t = (i % 700) as f32 * 0.01;
                [1.0 + d[0] * t, 2.0 + d[1] * t, 3.0 + d[2] * t]
            })
            .collect();
        match triangulate(&pts, &Params::default()) {
            Err(Error::Collinear { .. }) => {}
            other => panic!("collinear along {d:?}: {other:?}"),
        }
    }
    // Exactly collinear in f64 far from the origin.
    let pts: Vec<[f64; 3]> = (0..500)
        .map(|i| [5e6 + i as f64 * 1e-3, 4e6 + i as f64 * 2e-3, 100.0])
        .collect();
    match triangulate_f64(&pts, &Params::default(), &mut no_progress()) {
        Err(Error::Collinear { .. }) => {}
        other => panic!("collinear at a UTM offset: {other:?}"),
    }
}

#[test]
fn nearly_collinear_is_a_clean_mesh_or_a_clean_error() {
    // A line with perpendicular noise far below the spacing: a sliver strip or a refusal.
    let mut rng = Rng(7);
    for noise in [1e-3f32, 1e-5, 1e-7] {
        let pts: Vec<[f32; 3]> = (0..2000)
            .map(|i| {
                [
                    i as f32 * 0.01,
                    noise * (rng.next_f32() - 0.5),
                    noise * (rng.next_f32() - 0.5),
                ]
            })
            .collect();
        match triangulate(&pts, &Params::default()) {
            Ok(mesh) => {
                assert_topology(pts.len(), &mesh);
            }
            Err(Error::Collinear { .. } | Error::TooFewPoints { .. }) => {}
            Err(e) => panic!("noise {noise}: {e:?}"),
        }
    }
}

#[test]
fn all_coplanar_on_a_tilted_plane_is_one_flat_sheet() {
    // Random points on a plane that is aligned with no axis: every triangle lies in the plane
    // (no fold: its normal is the plane's, up to sign) and nearly every point is used.
    let mut rng = Rng(11);
    let (u, v) = ([0.6f32, 0.8, 0.0], [-0.48f32, 0.36, 0.8]);
    let n = [0.64f64, -0.48, 0.6]; // u × v
    let pts: Vec<[f32; 3]> = (0..3000)
        .map(|_| {
            let (a, b) = (rng.next_f32() * 40.0, rng.next_f32() * 40.0);
            [0, 1, 2].map(|k| 10.0 + a * u[k] + b * v[k])
        })
        .collect();
    let mesh = triangulate(&pts, &Params::default()).unwrap();
    let report = assert_clean(&pts, &mesh);
    assert!(report.triangles > 4000, "{report:?}");
    assert!(used_share(&mesh) >= 0.9, "used {}", used_share(&mesh));
    for &t in &mesh.triangles {
        let m = normal(&pts, t);
        let dot = (m[0] * n[0] + m[1] * n[1] + m[2] * n[2]).abs();
        assert!(
            dot > 0.999,
            "triangle {t:?} leaves the plane: |n·m| = {dot}"
        );
    }
    // One sheet, consistently oriented: all normals on the same side.
    let side = |t| {
        let m = normal(&pts, t);
        m[0] * n[0] + m[1] * n[1] + m[2] * n[2] > 0.0
    };
    if report.components == 1 {
        let first = side(mesh.triangles[0]);
        assert!(mesh.triangles.iter().all(|&t| side(t) == first));
    }
}

#[test]
fn two_coincident_clusters_are_too_few_distinct_points() {
    let mut pts = vec![[1.0f32, 2.0, 3.0]; 500];
    pts.extend(vec![[-4.0f32, 0.5, 1e3]; 700]);
    match triangulate(&pts, &Params::default()) {
        Err(Error::TooFewPoints { points, distinct }) => assert_eq!((points, distinct), (1200, 2)),
        other => panic!("{other:?}"),
    }
    // Three clusters: three distinct points, one triangle (or a clean refusal).
    pts.extend(vec![[0.0f32, 7.0, 3.0]; 300]);
    match triangulate(&pts, &Params::default()) {
        Ok(mesh) => {
            assert_topology(pts.len(), &mesh);
            assert!(mesh.triangles.len() <= 1);
        }
        Err(Error::TooFewPoints { .. }) => {}
        Err(e) => panic!("{e:?}"),
    }
}

/// In a cloud of `n` points given twice, interleaved (point i at 2i, its copy at 2i + 1): every
/// copy is reported as a duplicate of its original.
fn assert_second_copies_are_duplicates(mesh: &Triangulation, n: usize) {
    for i in 0..n {
        assert_eq!(
            mesh.point_status[2 * i + 1],
            PointStatus::Duplicate(2 * i as u32),
            "copy of point {i}"
        );
    }
}

#[test]
fn a_cloud_given_twice_meshes_once_and_reports_the_copies() {
    // Two coincident copies of a sphere, interleaved: the second copy is all duplicates of the
    // first, and the mesh is the one of a single copy.
    let one = sphere(1500, 1.0, [0.0; 3], &mut Rng(3));
    let twice: Vec<[f32; 3]> = one.iter().flat_map(|&p| [p, p]).collect();
    let mesh = triangulate(&twice, &Params::default()).unwrap();
    assert_clean(&twice, &mesh);
    assert_second_copies_are_duplicates(&mesh, one.len());
    let single = triangulate(&one, &Params::default()).unwrap();
    assert_eq!(mesh.triangles.len(), single.triangles.len());
    assert!(used_share(&mesh) >= 0.99);
}

#[test]
fn a_cloud_given_twice_a_hair_apart_meshes_as_the_cloud_once() {
    // Two exports of one scan whose coordinates differ in the last digits: every point has a
    // near twin, merged as a duplicate. The twins must not keep their places in the rows of
    // the k nearest (they took half of each, and the torus came out with holes): the mesh is
    // the one of a single copy, triangle for triangle.
    let one = torus(90, 30, 2.0, 0.7, &mut Rng(8));
    let twice: Vec<[f32; 3]> = one
        .iter()
        .flat_map(|&p| [p, [p[0] + 2e-6, p[1] - 1e-6, p[2] + 1e-6]])
        .collect();
    let mesh = triangulate(&twice, &Params::default()).unwrap();
    assert_clean(&twice, &mesh);
    assert_second_copies_are_duplicates(&mesh, one.len());
    let single = triangulate(&one, &Params::default()).unwrap();
    let canonical = |m: &Triangulation, step: u32| {
        let mut t: Vec<[u32; 3]> = m
            .triangles
            .iter()
            .map(|t| {
                let mut s = t.map(|v| v / step);
                s.sort_unstable();
                s
            })
            .collect();
        t.sort_unstable();
        t
    };
    assert_eq!(mesh.summary.boundary_loops, single.summary.boundary_loops);
    assert!(
        canonical(&mesh, 2) == canonical(&single, 1),
        "not the triangles of the cloud once"
    );
}

/// Two parallel jittered grids, `gap` apart along z, spacing 1: the sheets must be meshed each on
/// its own, with no triangle joining them.
fn two_sheets(gap: f32) {
    let mut rng = Rng(5);
    let mut pts = plane(30, 30, &mut rng);
    let lower = pts.len();
    pts.extend(
        plane(30, 30, &mut rng)
            .into_iter()
            .map(|[x, y, _]| [x, y, gap]),
    );
    let mesh = triangulate(&pts, &Params::default()).unwrap();
    let report = assert_clean(&pts, &mesh);
    let bridging = mesh
        .triangles
        .iter()
        .filter(|t| {
            let low = t.iter().filter(|&&i| (i as usize) < lower).count();
            low != 0 && low != 3
        })
        .count();
    assert_eq!(bridging, 0, "gap {gap}: triangles stitch the two sheets");
    assert!(report.components >= 2, "gap {gap}: {report:?}");
    let used_low = (0..lower)
        .filter(|&i| mesh.point_status[i] == PointStatus::Used)
        .count();
    let used_high = (lower..pts.len())
        .filter(|&i| mesh.point_status[i] == PointStatus::Used)
        .count();
    assert!(
        used_low >= lower * 8 / 10 && used_high >= lower * 8 / 10,
        "gap {gap}: used {used_low} and {used_high} of {lower} per sheet"
    );
}

#[test]
fn two_parallel_sheets_closer_than_the_spacing_are_not_stitched() {
    for gap in [0.5f32, 0.3, 0.1] {
        two_sheets(gap);
    }
}

#[test]
fn a_needle_is_a_clean_mesh() {
    // A thin cylinder, 20 long and 0.02 across, 8 points per ring, rings 0.01 apart (so the
    // rings are closer than the points on a ring), closed by a point at each end.
    let mut pts = Vec::new();
    let rings = 2000;
    for r in 0..rings {
        for s in 0..8 {
            let a = (s as f32 + 0.5 * (r % 2) as f32) / 8.0 * std::f32::consts::TAU;
            pts.push([0.01 * a.cos(), 0.01 * a.sin(), r as f32 * 0.01]);
        }
    }
    pts.push([0.0, 0.0, -0.01]);
    pts.push([0.0, 0.0, rings as f32 * 0.01]);
    let mesh = triangulate(&pts, &Params::default()).unwrap();
    assert_clean(&pts, &mesh);
    assert!(used_share(&mesh) >= 0.9, "used {}", used_share(&mesh));
    // A needle as a point set: a narrow cone of random points.
    let mut rng = Rng(9);
    let cone: Vec<[f32; 3]> = (0..3000)
        .map(|_| {
            let z = rng.next_f32() * 10.0;
            let a = rng.next_f32() * std::f32::consts::TAU;
            let r = 0.001 * z;
            [r * a.cos(), r * a.sin(), z]
        })
        .collect();
    match triangulate(&cone, &Params::default()) {
        Ok(mesh) => {
            assert_clean(&cone, &mesh);
        }
        Err(Error::Collinear { .. }) => {}
        Err(e) => panic!("cone: {e:?}"),
    }
}

/// A gently curved 60 × 60 patch with millimetre spacing, at `offset`.
fn mm_patch(offset: [f64; 3]) -> Vec<[f64; 3]> {
    let mut rng = Rng(13);
    let mut out = Vec::new();
    for i in 0..60 {
        for j in 0..60 {
            let x = (i as f64 + 0.3 * rng.next_f32() as f64) * 1e-3;
            let y = (j as f64 + 0.3 * rng.next_f32() as f64) * 1e-3;
            let z = 0.01 * ((x * 50.0).sin() + (y * 70.0).cos());
            out.push([offset[0] + x, offset[1] + y, offset[2] + z]);
        }
    }
    out
}

#[test]
fn utm_offsets_with_millimetre_spacing_keep_their_millimetres() {
    // 5e6 m east, 4e6 m north, 300 m up: f32 has a 0.5 m step there, f64 a 1 nm one.
    let near = mm_patch([0.0; 3]);
    let far = mm_patch([5.0e6, 4.0e6, 300.0]);
    let reference = triangulate_f64(&near, &Params::default(), &mut no_progress()).unwrap();
    let mesh = triangulate_f64(&far, &Params::default(), &mut no_progress()).unwrap();
    let report = assert_topology(far.len(), &mesh);
    // The geometry, relative to the centre, is checked in f32 for intersections.
    let c = far[0];
    let local: Vec<[f32; 3]> = far
        .iter()
        .map(|p| {
            [
                (p[0] - c[0]) as f32,
                (p[1] - c[1]) as f32,
                (p[2] - c[2]) as f32,
            ]
        })
        .collect();
    assert_eq!(
        lot::topology::intersecting_pairs(&local, &mesh.triangles),
        0
    );
    assert!(
        used_share(&mesh) >= 0.95,
        "used {} ({report:?})",
        used_share(&mesh)
    );
    assert_eq!(mesh.summary.merged_duplicates, 0, "millimetres merged");
    // Within rounding of the centring, the far patch is the near patch.
    let (a, b) = (
        mesh.triangles.len() as f64,
        reference.triangles.len() as f64,
    );
    assert!(
        (a - b).abs() <= 0.01 * b,
        "{a} triangles far from the origin, {b} near it"
    );
}

#[test]
fn utm_offsets_in_f32_collapse_cleanly() {
    // The same patch given as f32 has lost its millimetres before lot sees it: the points
    // collapse onto a few values; the answer must still be a clean mesh or a clean error.
    let pts: Vec<[f32; 3]> = mm_patch([5.0e6, 4.0e6, 300.0])
        .iter()
        .map(|p| p.map(|c| c as f32))
        .collect();
    match triangulate(&pts, &Params::default()) {
        Ok(mesh) => {
            assert_topology(pts.len(), &mesh);
        }
        Err(Error::TooFewPoints { .. } | Error::Collinear { .. }) => {}
        Err(e) => panic!("{e:?}"),
    }
}

#[test]
fn a_million_identical_points_fail_fast_with_too_few_points() {
    let pts = vec![[0.25f32, -1.5, 1e6]; 1_000_000];
    let start = Instant::now();
    match triangulate(&pts, &Params::default()) {
        Err(Error::TooFewPoints { points, distinct }) => {
            assert_eq!((points, distinct), (1_000_000, 1))
        }
        other => panic!("{other:?}"),
    }
    let took = start.elapsed();
    assert!(took < Duration::from_secs(10), "took {took:?}");
    // Plus two other points: three distinct points, at most one triangle.
    let mut pts = pts;
    pts.push([1.25, -1.5, 1e6]);
    pts.push([0.25, -0.5, 1e6]);
    let start = Instant::now();
    match triangulate(&pts, &Params::default()) {
        Ok(mesh) => {
            assert_topology(pts.len(), &mesh);
            assert!(mesh.triangles.len() <= 1);
            assert_eq!(mesh.summary.merged_duplicates, 999_999);
        }
        Err(Error::TooFewPoints { .. }) => {}
        Err(e) => panic!("{e:?}"),
    }
    let took = start.elapsed();
    assert!(took < Duration::from_secs(10), "took {took:?}");
}

#[test]
fn k_larger_than_n() {
    // 3 to 30 points with k from the default up to the largest allowed.
    for n in [3usize, 4, 5, 9, 16, 30] {
        let side = (n as f32).sqrt().ceil() as usize;
        let pts: Vec<[f32; 3]> = (0..n)
            .map(|i| [(i % side) as f32, (i / side) as f32, 0.01 * (i % 3) as f32])
            .collect();
        for k in [24usize, 64, 128] {
            let params = Params {
                k,
                ..Params::default()
            };
            match triangulate(&pts, &params) {
                Ok(mesh) => {
                    assert_clean(&pts, &mesh);
                    if n >= 9 {
                        assert!(!mesh.triangles.is_empty(), "n {n}, k {k}: no triangle");
                    }
                }
                Err(Error::Collinear { .. }) if n <= side => {}
                Err(e) => panic!("n {n}, k {k}: {e:?}"),
            }
        }
    }
    // k = 128 on a sphere of 100 points: every point sees all the others.
    let pts = sphere(100, 1.0, [0.0; 3], &mut Rng(1));
    let params = Params {
        k: 128,
        ..Params::default()
    };
    let mesh = triangulate(&pts, &params).unwrap();
    assert_clean(&pts, &mesh);
    assert!(used_share(&mesh) >= 0.9, "used {}", used_share(&mesh));
}

#[test]
fn density_varying_one_to_a_thousand() {
    // A plane: a 40 × 40 grid of spacing 1 around a 4 × 4 square sampled 1000 times denser
    // (spacing 1/√1000 ≈ 0.032, 16 000 points). Both regions must be meshed, in bounded time.
    let mut rng = Rng(17);
    let mut pts = Vec::new();
    for i in 0..40 {
        for j in 0..40 {
            let (x, y) = (i as f32, j as f32);
            if !(18.0..22.0).contains(&x) || !(18.0..22.0).contains(&y) {
                pts.push([x + 0.2 * rng.next_f32(), y + 0.2 * rng.next_f32(), 0.0]);
            }
        }
    }
    let sparse = pts.len();
    let h = 1.0 / 1000f32.sqrt();
    let m = (4.0 / h) as usize;
    for i in 0..m {
        for j in 0..m {
            pts.push([
                18.0 + (i as f32 + 0.2 * rng.next_f32()) * h,
                18.0 + (j as f32 + 0.2 * rng.next_f32()) * h,
                0.0,
            ]);
        }
    }
    let start = Instant::now();
    let mesh = triangulate(&pts, &Params::default()).unwrap();
    let took = start.elapsed();
    assert!(took < Duration::from_secs(20), "took {took:?}");
    assert_clean(&pts, &mesh);
    let used = |r: std::ops::Range<usize>| {
        let len = r.len();
        r.filter(|&i| mesh.point_status[i] == PointStatus::Used)
            .count() as f64
            / len as f64
    };
    let (s, d) = (used(0..sparse), used(sparse..pts.len()));
    assert!(s >= 0.85 && d >= 0.85, "used: sparse {s}, dense {d}");
}
