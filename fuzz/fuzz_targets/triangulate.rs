//! `lot::triangulate` (and `triangulate_f64`) on arbitrary clouds and arbitrary parameters: a
//! mesh that keeps every guarantee of the README, or a clean error — never a panic, a hang, an
//! `Error::Internal`, or a mesh that is not manifold and oriented.
//!
//! Input layout: 12 bytes of parameters and mode, then the points. The modes make the
//! degenerate configurations that raw floats almost never hit: lattices of small integers
//! (duplicates, collinear and coplanar subsets) scaled from 2^-60 to 2^60, planes, lines, far
//! offsets through the f64 entry point, and raw f32 bit patterns (NaN, Inf, subnormals).
#![no_main]

use libfuzzer_sys::fuzz_target;
use lot::{Error, Params, PointStatus, Triangulation};
use std::ops::ControlFlow;

const MAX_POINTS: usize = 3000;

fn pick_f32(byte: u8, table: &[f32], raw: [u8; 4]) -> f32 {
    let i = byte as usize;
    if i < table.len() * 24 {
        table[i % table.len()]
    } else {
        f32::from_le_bytes(raw)
    }
}

fn params(p: &[u8; 12]) -> Params {
    let raw = [p[8], p[9], p[10], p[11]];
    Params {
        k: 1 + p[0] as usize % 132,
        max_normal_angle_deg: pick_f32(
            p[1],
            &[
                60.0,
                30.0,
                90.0,
                1.0,
                179.5,
                120.0,
                0.0,
                180.0,
                f32::NAN,
                5.0,
            ],
            raw,
        ),
        min_edge_distance_ratio: pick_f32(
            p[2],
            &[1.0 / 3.0, 0.25, 0.01, 1e-6, 0.9, 2.0, 0.0, -1.0, 50.0],
            raw,
        ),
        max_edge_distance_ratio: pick_f32(
            p[3],
            &[3.0, 2.0, 100.0, 1.0, 10.0, 0.5, 100.5, f32::INFINITY],
            raw,
        ),
        duplicate_tolerance: pick_f32(
            p[4],
            &[1e-4, 0.0, 0.1, 0.05, 1e-7, 0.2, -0.0, f32::NAN],
            raw,
        ),
        max_hole_edges: match p[5] % 8 {
            0 => 2,
            1 => 1001,
            _ => 3 + p[5] as usize * 4,
        },
        reseed: p[6] & 1 == 0,
        threads: 1 + (p[6] >> 1 & 1) as usize,
        max_points: if p[6] & 0x1c == 0 { p[7] as usize } else { 0 },
        denoise: p[6] & 0x20 != 0,
    }
}

fn check(points: usize, params: &Params, result: Result<Triangulation, Error>) {
    let mesh = match result {
        Ok(mesh) => mesh,
        Err(Error::Internal(msg)) => panic!("internal error: {msg}"),
        Err(e) => {
            assert!(!e.to_string().is_empty());
            if params.validate().is_err() {
                assert!(
                    matches!(e, Error::InvalidParameter { .. }),
                    "invalid params, but {e:?}"
                );
            }
            return;
        }
    };
    assert!(
        params.validate().is_ok(),
        "invalid params accepted: {params:?}"
    );
    assert_eq!(mesh.point_status.len(), points, "one status per point");
    assert_eq!(mesh.summary.points, points);
    assert_eq!(mesh.summary.triangles, mesh.triangles.len());
    for t in &mesh.triangles {
        for &v in t {
            assert!((v as usize) < points, "index {v} out of range {points}");
            assert_eq!(
                mesh.point_status[v as usize],
                PointStatus::Used,
                "vertex {v} not Used"
            );
        }
    }
    let report = lot::topology::analyze(points, &mesh.triangles);
    assert!(
        report.is_clean(),
        "not manifold or not oriented: {report:?}"
    );
    let used = mesh
        .point_status
        .iter()
        .filter(|s| **s == PointStatus::Used)
        .count();
    assert_eq!(
        used, report.used_vertices,
        "a point is Used but in no triangle"
    );
    for (i, s) in mesh.point_status.iter().enumerate() {
        if let PointStatus::Duplicate(j) = *s {
            let j = j as usize;
            assert!(j < points && j != i, "point {i} a duplicate of {j}");
            assert!(
                !matches!(mesh.point_status[j], PointStatus::Duplicate(_)),
                "point {i} is a duplicate of {j}, itself a duplicate"
            );
        }
        if let PointStatus::Thinned(j) = *s {
            let j = j as usize;
            assert!(params.denoise, "point {i} thinned without denoising");
            assert!(j < points && j != i, "point {i} thinned for {j}");
            assert!(
                matches!(
                    mesh.point_status[j],
                    PointStatus::Used | PointStatus::Unused
                ),
                "point {i} thinned for {j}, which is {:?}",
                mesh.point_status[j]
            );
        }
        if *s == PointStatus::Outlier {
            assert!(params.denoise, "point {i} an outlier without denoising");
        }
    }
}

fuzz_target!(|data: &[u8]| {
    let Some((head, body)) = data.split_first_chunk::<12>() else {
        return;
    };
    let params = params(head);
    let mode = head[7] % 6;
    let scale = 2f32.powi((head[8] as i8 as i32).clamp(-60, 60));
    let mut progress = |_: lot::Stage, _: f32| ControlFlow::Continue(());
    match mode {
        // Raw f32 bit patterns.
        0 => {
            let pts: Vec<[f32; 3]> = body
                .chunks_exact(12)
                .take(MAX_POINTS)
                .map(|c| {
                    let f = |i: usize| f32::from_le_bytes([c[i], c[i + 1], c[i + 2], c[i + 3]]);
                    [f(0), f(4), f(8)]
                })
                .collect();
            let r = lot::triangulate(&pts, &params);
            check(pts.len(), &params, r);
            // Deterministic for any thread count (only when the run is cheap enough to repeat).
            if head[9] & 7 == 0 {
                let other = Params {
                    threads: 3 - params.threads,
                    ..params.clone()
                };
                let a = lot::triangulate(&pts, &params)
                    .map(|m| m.triangles)
                    .map_err(|e| e.to_string());
                let b = lot::triangulate(&pts, &other)
                    .map(|m| m.triangles)
                    .map_err(|e| e.to_string());
                assert_eq!(a, b, "the mesh depends on the thread count");
            }
        }
        // Small-integer lattice in 3D, 2D (z = 0) or 1D (a line), scaled.
        1..=3 => {
            let dims = 4 - mode as usize;
            let pts: Vec<[f32; 3]> = body
                .chunks_exact(dims)
                .take(MAX_POINTS)
                .map(|c| {
                    let mut p = [0.0f32; 3];
                    for (a, &b) in c.iter().enumerate() {
                        p[a] = (b as i8) as f32 * scale;
                    }
                    p
                })
                .collect();
            let r = lot::triangulate(&pts, &params);
            check(pts.len(), &params, r);
        }
        // Lattice with sub-unit jitter, far from the origin, through the f64 entry point.
        _ => {
            let offset = [5e6, 1e12, -3.5e7, 1e300][head[10] as usize % 4];
            let step = 1e-3 * 2f64.powi((head[8] as i8 as i32).clamp(-20, 20));
            let pts: Vec<[f64; 3]> = body
                .chunks_exact(3)
                .take(MAX_POINTS)
                .map(|c| {
                    [
                        offset + (c[0] as i8) as f64 * step,
                        offset + (c[1] as i8) as f64 * step,
                        if mode == 4 {
                            0.0
                        } else {
                            (c[2] as i8) as f64 * step * 0.25
                        },
                    ]
                })
                .collect();
            let r = lot::triangulate_f64(&pts, &params, &mut progress);
            check(pts.len(), &params, r);
        }
    }
});
