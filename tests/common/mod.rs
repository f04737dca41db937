//! Helpers shared by the integration tests: cloud generators and the checks every mesh must pass.
#![allow(dead_code)]

pub mod xorshift;

use lot::{PointStatus, Triangulation, topology};
use std::f32::consts::TAU;
use std::path::PathBuf;

/// A small deterministic generator (tests must not depend on a crate's random stream).
pub struct Rng(pub u64);

impl Rng {
    pub fn next_f32(&mut self) -> f32 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 40) as f32) / (1u64 << 24) as f32
    }

    /// A standard normal deviate (Box–Muller over two draws).
    pub fn gaussian(&mut self) -> f32 {
        let (a, b) = (self.next_f32().max(1e-7), self.next_f32());
        (-2.0 * a.ln()).sqrt() * (TAU * b).cos()
    }
}

/// Points spread evenly on a sphere (Fibonacci spiral), slightly jittered.
pub fn sphere(n: usize, radius: f32, centre: [f32; 3], rng: &mut Rng) -> Vec<[f32; 3]> {
    sphere_jittered(n, radius, centre, rng, 0.2)
}

/// A Fibonacci sphere with the given jitter of the spiral angle (0: the exact spiral).
pub fn sphere_jittered(
    n: usize,
    radius: f32,
    centre: [f32; 3],
    rng: &mut Rng,
    jitter: f32,
) -> Vec<[f32; 3]> {
    let golden = std::f32::consts::PI * (3.0 - 5f32.sqrt());
    (0..n)
        .map(|i| {
            let z = 1.0 - 2.0 * (i as f32 + 0.5) / n as f32;
            let r = (1.0 - z * z).sqrt();
            let th =
                golden * i as f32 + jitter * (rng.next_f32() - 0.5) * (TAU / (n as f32).sqrt());
            [
                centre[0] + radius * r * th.cos(),
                centre[1] + radius * r * th.sin(),
                centre[2] + radius * z,
            ]
        })
        .collect()
}

/// Points on a torus on a jittered grid.
pub fn torus(nu: usize, nv: usize, big: f32, small: f32, rng: &mut Rng) -> Vec<[f32; 3]> {
    let mut out = Vec::new();
    for i in 0..nu {
        for j in 0..nv {
            let u = (i as f32 + 0.3 * rng.next_f32()) / nu as f32 * TAU;
            let v = (j as f32 + 0.3 * rng.next_f32()) / nv as f32 * TAU;
            let r = big + small * v.cos();
            out.push([r * u.cos(), r * u.sin(), small * v.sin()]);
        }
    }
    out
}

/// A jittered grid on a plane patch.
pub fn plane(nx: usize, ny: usize, rng: &mut Rng) -> Vec<[f32; 3]> {
    let mut out = Vec::new();
    for i in 0..nx {
        for j in 0..ny {
            out.push([
                i as f32 + 0.3 * rng.next_f32(),
                j as f32 + 0.3 * rng.next_f32(),
                0.0,
            ]);
        }
    }
    out
}

/// The checks every result must pass: indices in range, edge- and vertex-manifold,
/// consistently oriented, no intersecting triangles. Returns the topology report.
pub fn assert_clean(points: &[[f32; 3]], mesh: &Triangulation) -> topology::MeshReport {
    assert!(
        mesh.triangles
            .iter()
            .flatten()
            .all(|&i| (i as usize) < points.len())
    );
    let report = topology::analyze(points.len(), &mesh.triangles);
    assert!(
        report.is_clean(),
        "not manifold or not oriented: {report:?}"
    );
    let pairs = topology::intersecting_pairs(points, &mesh.triangles);
    assert_eq!(pairs, 0, "intersecting triangle pairs");
    assert_eq!(report.boundary_loops, mesh.summary.boundary_loops);
    report
}

/// The genus of the mesh the report describes, summed over its components: from
/// V − E + F = 2·components − 2·genus − boundary loops.
pub fn genus(report: &topology::MeshReport) -> i64 {
    (2 * report.components as i64 - report.euler_characteristic - report.boundary_loops as i64) / 2
}

/// Share of non-duplicate points that are vertices of the mesh.
pub fn used_share(mesh: &Triangulation) -> f64 {
    let distinct = mesh
        .point_status
        .iter()
        .filter(|s| !matches!(s, PointStatus::Duplicate(_)))
        .count();
    let used = mesh
        .point_status
        .iter()
        .filter(|s| matches!(s, PointStatus::Used))
        .count();
    used as f64 / distinct.max(1) as f64
}

/// `../shared/data/NAME.ply` when the shared data is beside the repository.
pub fn shared_cloud(name: &str) -> Option<PathBuf> {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/data")
        .join(format!("{name}.ply"));
    if p.exists() {
        Some(p)
    } else {
        eprintln!(
            "SKIPPED: {} is not there (../shared/data is absent); this test checks nothing",
            p.display()
        );
        None
    }
}

/// Reads the x y z of a PLY through the library's reader.
pub fn read_xyz(path: &std::path::Path) -> Vec<[f32; 3]> {
    let cloud = lot::io::read_points(path, &Default::default()).expect("readable cloud");
    cloud
        .positions
        .iter()
        .map(|p| [p[0] as f32, p[1] as f32, p[2] as f32])
        .collect()
}
