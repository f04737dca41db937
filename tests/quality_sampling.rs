//! Issue 7's classes on generated clouds: a uniformly *random* sampling (the hardest for an
//! advancing front: near-coincident points, obtuse Delaunay triangles) comes out nearly closed
//! with few slivers; a noisy random plane has about as few as its Delaunay triangulation;
//! a real opening in a plate stays open while the plate is meshed, a knotted tube comes out
//! closed, and a misregistered multi-scan sphere uses nearly all its points.

mod common;
use common::*;
use lot::{Params, triangulate};

/// `n` points uniformly at random on the unit sphere (normalised Gaussian-free: by z and angle).
fn random_sphere(n: usize, rng: &mut Rng) -> Vec<[f32; 3]> {
    (0..n)
        .map(|_| {
            let z = 2.0 * rng.next_f32() - 1.0;
            let th = std::f32::consts::TAU * rng.next_f32();
            let r = (1.0 - z * z).max(0.0).sqrt();
            [r * th.cos(), r * th.sin(), z]
        })
        .collect()
}

fn share_under_10_degrees(points: &[[f32; 3]], mesh: &lot::Triangulation) -> f64 {
    let p: Vec<[f64; 3]> = points.iter().map(|q| q.map(f64::from)).collect();
    lot::angles::angle_stats(&p, &mesh.triangles).share_below(0)
}

#[test]
fn a_random_sampling_is_nearly_closed_with_few_slivers() {
    let points = random_sphere(40_000, &mut Rng(21));
    let mesh = triangulate(&points, &Params::default()).expect("triangulates");
    let report = assert_clean(&points, &mesh);
    assert!(used_share(&mesh) >= 0.998, "used {}", used_share(&mesh));
    // The Delaunay triangulation of such points has ~6% of triangles under 10°; the paper's
    // rules applied as a filter gave ~15% and a loop per 500 points, the gated rules 7.8%,
    // and the edge flips after them 6.2%.
    let slivers = share_under_10_degrees(&points, &mesh);
    assert!(slivers < 0.067, "slivers {slivers}");
    assert!(
        report.boundary_loops * 2000 <= points.len(),
        "too many holes: {report:?}"
    );
}

/// `n` points uniformly at random on the unit square, raised off it by Gaussian noise of
/// `noise` × their mean spacing (that of a random sampling, half the cell of one point).
fn noisy_random_plane(n: usize, noise: f32, rng: &mut Rng) -> Vec<[f32; 3]> {
    let spacing = 0.5 / (n as f32).sqrt();
    (0..n)
        .map(|_| {
            let (x, y) = (rng.next_f32(), rng.next_f32());
            [x, y, noise * spacing * rng.gaussian()]
        })
        .collect()
}

#[test]
fn a_noisy_random_plane_has_few_slivers() {
    // Noise of a third of the spacing, as a scanner's: the Delaunay triangulation of such points
    // (in the plane, measured in space) has ~3.3% of its triangles under 10° away from the rim,
    // CGAL's advancing front 3.3%. lot: 3.29% and 3.16%; with the flips' bounds until
    // 2026-12-25 (triangles under 10° only, the surface moved by a tenth of an edge at most)
    // 3.51% and 3.39%.
    for seed in [1, 2] {
        let points = noisy_random_plane(30_000, 0.3, &mut Rng(seed));
        let mesh = triangulate(&points, &Params::default()).expect("triangulates");
        assert_clean(&points, &mesh);
        assert!(used_share(&mesh) >= 0.995, "used {}", used_share(&mesh));
        let slivers = share_under_10_degrees(&points, &mesh);
        assert!(slivers < 0.0335, "seed {seed}: slivers {slivers}");
    }
}

#[test]
fn a_round_cut_out_in_a_plate_stays_open() {
    // A jittered grid on a 60 × 60 plate, with a hole of radius 8 spacings in its middle.
    let mut rng = Rng(4);
    let points: Vec<[f32; 3]> = plane(60, 60, &mut rng)
        .into_iter()
        .filter(|p| (p[0] - 30.0).hypot(p[1] - 30.0) > 8.0)
        .collect();
    let mesh = triangulate(&points, &Params::default()).expect("triangulates");
    let report = assert_clean(&points, &mesh);
    assert!(used_share(&mesh) >= 0.995, "used {}", used_share(&mesh));
    // The outer rim and the cut-out, nothing else: the opening (~50 edges round) is not bridged.
    assert_eq!(report.boundary_loops, 2, "{report:?}");
    assert_eq!(report.components, 1, "{report:?}");
    assert!(report.boundary_edges >= 200 + 40, "{report:?}");
}

/// `n` points at random on a tube of radius `tube` around the (2, 3) torus knot of radius 2,
/// uniform along the knot's length and around the tube.
fn knotted_tube(n: usize, tube: f32, rng: &mut Rng) -> Vec<[f32; 3]> {
    use glam::Vec3;
    let knot = |t: f32| {
        let r = 2.0 + (3.0 * t).cos();
        Vec3::new(r * (2.0 * t).cos(), r * (2.0 * t).sin(), (3.0 * t).sin())
    };
    let speed = |t: f32| (knot(t + 1e-3) - knot(t - 1e-3)).length() / 2e-3;
    // The knot's speed lies between 3 and 5.
    let fastest = 5.0;
    let mut points = Vec::with_capacity(n);
    while points.len() < n {
        let t = std::f32::consts::TAU * rng.next_f32();
        if rng.next_f32() * fastest > speed(t) {
            continue;
        }
        let along = (knot(t + 1e-3) - knot(t - 1e-3)).normalize();
        let (u, v) = along.any_orthonormal_pair();
        let phi = std::f32::consts::TAU * rng.next_f32();
        let p = knot(t) + tube * (phi.cos() * u + phi.sin() * v);
        points.push(p.to_array());
    }
    points
}

#[test]
fn a_random_sampling_of_a_knotted_tube_comes_out_closed() {
    // A tube about 35 spacings round, whose strands pass within a few tube radii of each
    // other. Where fronts met on it, long chords under the curved surface and the triangles of
    // another front over them stacked into pleats, each with two loops beside it that no
    // filler could close: 12 loops, before the growth refused stacked triangles.
    let points = knotted_tube(50_000, 0.12, &mut Rng(5));
    let mesh = triangulate(&points, &Params::default()).expect("triangulates");
    let report = assert_clean(&points, &mesh);
    assert!(used_share(&mesh) >= 0.999, "used {}", used_share(&mesh));
    assert_eq!(report.components, 1, "{report:?}");
    assert!(report.boundary_loops <= 2, "{report:?}");
}

#[test]
fn a_thin_knotted_tube_comes_out_closed() {
    // The same knot as a tube about 12 spacings round. Where the front met itself around the
    // tube, the gap left was an annulus between two short loops ringing the tube, and the growth
    // would not join them: the join of two short loops of one component adds a handle, which
    // it refuses (that is a tunnel of topological noise where the loops are holes); a loop that
    // rings a tube is no hole (its triangles face away from its centre, along its plane).
    for seed in [5, 6] {
        let points = knotted_tube(10_500, 0.06, &mut Rng(seed));
        let mesh = triangulate(&points, &Params::default()).expect("triangulates");
        let report = assert_clean(&points, &mesh);
        assert_eq!(report.components, 1, "seed {seed}: {report:?}");
        // A closed tube is a torus: genus one, whatever small holes are left in it (two rings
        // around the tube, before, left a cylinder of genus zero).
        assert_eq!(genus(&report), 1, "seed {seed}: {report:?}");
        // Few holes: seed 5 left 2 loops until the hole repairs removed every triangle they
        // meant to, and 3 (of at most 5 edges) since; over seeds 1 to 16 that change took the
        // loops from 31 to 25.
        assert!(report.boundary_loops <= 3, "seed {seed}: {report:?}");
    }
}

/// A unit sphere seen by six scans, as a raw multi-scan cloud is: each scan samples at random
/// the part of the sphere facing it, with radial noise of a tenth of the spacing, and is
/// misregistered by a shift of 0.3 spacing, so that where scans overlap the points form
/// crumpled layers a fraction of a spacing apart.
fn multi_scan_sphere(per_scan: usize, rng: &mut Rng) -> Vec<[f32; 3]> {
    let scans = 6;
    let spacing = (4.0 * std::f32::consts::PI / (scans * per_scan) as f32 * 2.5).sqrt();
    let unit = |rng: &mut Rng| {
        let z = 2.0 * rng.next_f32() - 1.0;
        let th = std::f32::consts::TAU * rng.next_f32();
        let r = (1.0 - z * z).max(0.0).sqrt();
        glam::Vec3::new(r * th.cos(), r * th.sin(), z)
    };
    let mut points = Vec::new();
    for _ in 0..scans {
        let view = unit(rng);
        let shift = unit(rng) * 0.3 * spacing;
        let mut taken = 0;
        while taken < per_scan {
            let p = unit(rng);
            if p.dot(view) <= 0.1 {
                continue;
            }
            // The sum of four uniforms: close enough to a normal deviate of σ ≈ 0.58.
            let noise: f32 = (0..4).map(|_| rng.next_f32() - 0.5).sum::<f32>() / 0.58;
            points.push((p * (1.0 + 0.1 * spacing * noise) + shift).to_array());
            taken += 1;
        }
    }
    points
}

#[test]
fn a_misregistered_multi_scan_sphere_is_meshed_from_nearly_all_its_points() {
    let points = multi_scan_sphere(6000, &mut Rng(5));
    let mesh = triangulate(&points, &Params::default()).expect("triangulates");
    assert_clean(&points, &mesh);
    // The points a scan puts a fraction of a spacing off the mesh go into it with the fans that
    // such a crumpled surface needs (99.2%; 98.1% when those fans could fold only as the paper's
    // rule 1 lets, unless no triangle of theirs was under 25°).
    let used = used_share(&mesh);
    assert!(used >= 0.99, "used {used}");
    // Its crumpled spots leave small loops whose fills fold within the crease pass's bound but
    // out of the free sectors of tilted fans: 201 loops, 300 when the last hole sweeps asked
    // for the sectors rather than the stacking guard; 203 since the tiles' patches of fewer
    // than k points are left to the seam growth.
    let loops = mesh.summary.boundary_loops;
    assert!(loops <= 203, "{loops} loops");
}
