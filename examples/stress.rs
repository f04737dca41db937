//! A stress run: random clouds of many kinds, each triangulated and checked (edge- and
//! vertex-manifold, consistently oriented, no intersecting pair, the summary's loop count right,
//! no panic). A tool, not a test: the README's robustness figures come from runs of it.
//!
//!     RUSTFLAGS="-C debug-assertions -C overflow-checks" \
//!         cargo run --release --example stress -- FIRST_SEED COUNT
//!
//! (debug assertions also check the front's invariants on every run; timings are then several
//! times a release build's). One line per cloud: `ok`, `SLOW` (over 60 µs per point) or `BAD`
//! with the report, or `PANIC`; the exit code is 1 if any cloud was BAD or panicked. The crops
//! and offsets of real clouds need `../shared/data`; without it those kinds are skipped.
//! `STRESS_DUMP=DIR` writes each cloud as DIR/stress_SEED.xyz instead of meshing it.

use lot::{Params, topology};
use std::f32::consts::TAU;
use std::path::{Path, PathBuf};
use std::time::Instant;

#[path = "../tests/common/xorshift.rs"]
mod xorshift;
use xorshift::{XorShift as Rng, sphere};

type Cloud = Vec<[f32; 3]>;

const REAL_CLOUDS: [&str; 6] = [
    "stanford_bunny_35947",
    "horse_48485",
    "paper_beethoven_2655",
    "cgal_oni_1435",
    "stanford_bunny_rawscans_362272",
    "cgal_kitten_5210",
];

fn load_real_clouds() -> Vec<Cloud> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/data");
    let clouds: Vec<Cloud> = REAL_CLOUDS
        .iter()
        .filter_map(|name| {
            let path = dir.join(format!("{name}.ply"));
            let cloud = lot::io::read_points(&path, &Default::default()).ok()?;
            Some(
                cloud
                    .positions
                    .iter()
                    .map(|p| p.map(|x| x as f32))
                    .collect(),
            )
        })
        .collect();
    if clouds.is_empty() {
        eprintln!(
            "stress: SKIPPING the crops of real clouds: {} not found",
            dir.display()
        );
    }
    clouds
}

/// A box crop of a real cloud, thinned unevenly along x.
fn crop(r: &mut Rng, real: &[Cloud]) -> (String, Cloud) {
    let which = r.below(real.len());
    let src = &real[which];
    let lo = src
        .iter()
        .fold([f32::MAX; 3], |a, p| [0, 1, 2].map(|k| a[k].min(p[k])));
    let hi = src
        .iter()
        .fold([f32::MIN; 3], |a, p| [0, 1, 2].map(|k| a[k].max(p[k])));
    let centre = [0, 1, 2].map(|k| lo[k] + r.unit() * (hi[k] - lo[k]));
    let half = [0, 1, 2].map(|k| (0.15 + 0.6 * r.unit()) * (hi[k] - lo[k]));
    let keep = 0.2 + 0.8 * r.unit();
    let gradient = r.unit() * 3.0;
    let mut out = Vec::new();
    for p in src
        .iter()
        .filter(|p| (0..3).all(|k| (p[k] - centre[k]).abs() <= half[k]))
    {
        let t = ((p[0] - lo[0]) / (hi[0] - lo[0] + 1e-9)).clamp(0.0, 1.0);
        if r.unit() < keep * (1.0 - gradient / 3.0 * t * 0.9) {
            out.push(*p);
        }
    }
    (format!("crop{which} keep{keep:.2} grad{gradient:.1}"), out)
}

/// Two overlapping, slightly offset spheres of different densities, with noise.
fn noisy_spheres(r: &mut Rng) -> (String, Cloud) {
    let n = 2000 + r.below(20000);
    let noise = r.unit() * 0.02;
    let mut pts = sphere(r, n, [0.0; 3], 1.0);
    let m = r.below(n);
    let offset = [
        r.gaussian() * 0.01,
        r.gaussian() * 0.01,
        r.gaussian() * 0.01,
    ];
    let radius = 1.0 + r.gaussian() * 0.005;
    pts.extend(sphere(r, m, offset, radius));
    for x in pts.iter_mut().flatten() {
        *x += noise * r.gaussian();
    }
    (format!("noisy spheres {n}+{m} noise {noise:.3}"), pts)
}

/// Two unit squares `gap` apart (a plate scanned from both sides), without rims.
fn plate(r: &mut Rng) -> (String, Cloud) {
    let n = 2000 + r.below(15000);
    let gap = 0.002 + r.unit() * 0.05;
    let pts = (0..n)
        .map(|i| {
            let z = if i % 2 == 0 { 0.0 } else { gap };
            [r.unit(), r.unit(), z + r.gaussian() * gap * 0.05]
        })
        .collect();
    (format!("plate {n} gap {gap:.3}"), pts)
}

/// Three planes crossing at the origin: a non-manifold surface.
fn crossing_planes(r: &mut Rng) -> (String, Cloud) {
    let n = 2000 + r.below(15000);
    let pts = (0..n)
        .map(|i| {
            let (a, b) = (r.unit() * 2.0 - 1.0, r.unit() * 2.0 - 1.0);
            match i % 3 {
                0 => [a, b, 0.0],
                1 => [a, 0.0, b],
                _ => [0.0, a, b],
            }
        })
        .collect();
    (format!("crossing planes {n}"), pts)
}

/// A cube's surface on a coarse lattice: many exact duplicates and ties.
fn quantized_cube(r: &mut Rng) -> (String, Cloud) {
    let steps = (5 + r.below(40)) as f32;
    let n = 2000 + r.below(15000);
    let pts = (0..n)
        .map(|_| {
            let face = r.below(6);
            let a = (r.unit() * steps).round() / steps;
            let b = (r.unit() * steps).round() / steps;
            let side = (face % 2) as f32;
            match face / 2 {
                0 => [side, a, b],
                1 => [a, side, b],
                _ => [a, b, side],
            }
        })
        .collect();
    (format!("quantized cube {steps} n{n}"), pts)
}

/// Spheres whose densities differ ten-thousandfold, and far outliers.
fn density_clusters(r: &mut Rng) -> (String, Cloud) {
    let mut pts = sphere(r, 3000, [0.0; 3], 1.0);
    pts.extend(sphere(r, 3000, [0.5, 0.0, 0.0], 0.01));
    pts.extend(sphere(r, 200, [3.0, 0.0, 0.0], 0.5));
    for _ in 0..r.below(50) {
        pts.push([r.gaussian() * 5.0, r.gaussian() * 5.0, r.gaussian() * 5.0]);
    }
    ("density clusters".into(), pts)
}

/// A thin tube along a helix.
fn helix_tube(r: &mut Rng) -> (String, Cloud) {
    use glam::Vec3;
    let n = 3000 + r.below(20000);
    let radius = 0.005 + 0.03 * r.unit();
    let pts = (0..n)
        .map(|_| {
            let t = r.unit() * 12.0;
            let a = r.unit() * TAU;
            let centre = Vec3::new(t.cos() * 0.3, t.sin() * 0.3, t * 0.03);
            let along = Vec3::new(-t.sin() * 0.3, t.cos() * 0.3, 0.03).normalize();
            let out = Vec3::new(t.cos(), t.sin(), 0.0);
            let side = along.cross(out);
            (centre + radius * (a.cos() * out + a.sin() * side)).to_array()
        })
        .collect();
    (format!("helix tube {n} r {radius:.3}"), pts)
}

/// A real cloud, subsampled, far from the origin.
fn offset(r: &mut Rng, real: &[Cloud]) -> (String, Cloud) {
    let which = r.below(real.len());
    let shift = [1e5 * r.unit(), 1e6 * r.unit(), 3e5];
    let pts = real[which]
        .iter()
        .step_by(1 + r.below(4))
        .map(|p| [0, 1, 2].map(|k| p[k] + shift[k]))
        .collect();
    (format!("offset {which}"), pts)
}

/// A nearly flat strip: one axis squashed, noise down to 1e-6 of its width.
fn flat_strip(r: &mut Rng) -> (String, Cloud) {
    let n = 1000 + r.below(20000);
    let noise = 10f32.powi(-(r.below(7) as i32));
    let pts = (0..n)
        .map(|_| [r.unit(), r.unit() * 0.01, r.gaussian() * noise])
        .collect();
    (format!("flat strip {n} noise {noise:e}"), pts)
}

/// A box with sharp edges, each face at its own density, one with a round cut-out.
fn holed_box(r: &mut Rng) -> (String, Cloud) {
    const DENSITY: [f32; 6] = [1.0, 0.2, 0.5, 1.0, 0.05, 0.8];
    let n = 3000 + r.below(20000);
    let mut pts = Vec::new();
    while pts.len() < n {
        let face = r.below(6);
        if r.unit() > DENSITY[face] {
            continue;
        }
        let (a, b) = (r.unit(), r.unit());
        if face == 0 && (a - 0.5).powi(2) + (b - 0.5).powi(2) < 0.04 {
            continue;
        }
        let side = (face % 2) as f32;
        pts.push(match face / 2 {
            0 => [side * 0.3, a, b],
            1 => [a * 0.3, side, b],
            _ => [a * 0.3, b, side],
        });
    }
    (format!("holed box {n}"), pts)
}

/// Points along parallel lines over a wavy surface (a probe's passes).
fn scan_lines(r: &mut Rng) -> (String, Cloud) {
    let lines = 20 + r.below(200);
    let per = 20 + r.below(300);
    let amplitude = r.unit() * 0.3;
    let mut pts = Vec::new();
    for l in 0..lines {
        let y = l as f32 / lines as f32;
        for i in 0..per {
            let x = i as f32 / per as f32 + r.gaussian() * 0.0005;
            let z = amplitude * (6.0 * x).sin() * (4.0 * y).cos() + r.gaussian() * 0.001;
            pts.push([x, y, z]);
        }
    }
    (format!("scan lines {lines}x{per} amp {amplitude:.2}"), pts)
}

/// A terrestrial scan of a ground plane with a wall: rays on an angular grid from 1.5 m up,
/// density falling with the range squared, with range noise.
fn terrestrial_scan(r: &mut Rng) -> (String, Cloud) {
    let step = (0.4 + r.unit()).to_radians();
    let noise = 0.005 * r.unit();
    let wall_x = 2.0 + 10.0 * r.unit();
    let mut pts = Vec::new();
    let mut azimuth = 0.0f32;
    while azimuth < TAU {
        let mut elevation = (-70f32).to_radians();
        while elevation < 0.5 {
            let d = [
                elevation.cos() * azimuth.cos(),
                elevation.cos() * azimuth.sin(),
                elevation.sin(),
            ];
            let ground = if d[2] < 0.0 {
                -1.5 / d[2]
            } else {
                f32::INFINITY
            };
            let wall = if d[0] > 0.0 {
                wall_x / d[0]
            } else {
                f32::INFINITY
            };
            let range = ground.min(wall);
            if range < 30.0 && 1.5 + range * d[2] < 4.0 {
                let range = range + noise * r.gaussian();
                pts.push([range * d[0], range * d[1], 1.5 + range * d[2]]);
            }
            elevation += step;
        }
        azimuth += step;
    }
    let name = format!(
        "terrestrial scan {:.2}° noise {noise:.4} wall {wall_x:.1}",
        step.to_degrees()
    );
    (name, pts)
}

fn generate(r: &mut Rng, real: &[Cloud]) -> (String, Cloud) {
    let (name, mut pts) = loop {
        match r.below(15) {
            0..=3 if !real.is_empty() => break crop(r, real),
            4 => break noisy_spheres(r),
            5 => break plate(r),
            6 => break crossing_planes(r),
            7 => break quantized_cube(r),
            8 => break density_clusters(r),
            9 => break terrestrial_scan(r),
            10 => break helix_tube(r),
            11 if !real.is_empty() => break offset(r, real),
            12 => break flat_strip(r),
            13 => break holed_box(r),
            14 => break scan_lines(r),
            // A crop or an offset without the shared clouds: draw again.
            _ => continue,
        }
    };
    // Sometimes: exact duplicates of random points.
    if r.below(4) == 0 && !pts.is_empty() {
        for _ in 0..pts.len() / 20 {
            let i = r.below(pts.len());
            pts.push(pts[i]);
        }
    }
    (name, pts)
}

/// Random parameters, one run in four; denoising one in five.
fn parameters(r: &mut Rng) -> Params {
    let mut params = Params::default();
    if r.below(5) == 0 {
        params.denoise = true;
    }
    if r.below(4) == 0 {
        params.k = 6 + r.below(60);
        params.max_normal_angle_deg = 20.0 + 150.0 * r.unit();
        params.max_hole_edges = 3 + r.below(60);
        params.reseed = r.below(3) != 0;
    }
    params
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (Some(first), Some(count)) = (
        args.get(1).and_then(|s| s.parse::<u64>().ok()),
        args.get(2).and_then(|s| s.parse::<u64>().ok()),
    ) else {
        eprintln!("usage: stress FIRST_SEED COUNT");
        std::process::exit(2);
    };
    let dump = std::env::var_os("STRESS_DUMP").map(PathBuf::from);
    let real = load_real_clouds();
    let mut failures = 0;
    for seed in first..first + count {
        let mut r = Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1);
        let (name, pts) = generate(&mut r, &real);
        if let Some(dir) = &dump {
            write_xyz(&dir.join(format!("stress_{seed}.xyz")), &pts);
            continue;
        }
        let params = parameters(&mut r);
        let start = Instant::now();
        let result = std::panic::catch_unwind(|| lot::triangulate(&pts, &params));
        let seconds = start.elapsed().as_secs_f64();
        let n = pts.len();
        match result {
            Err(_) => {
                failures += 1;
                println!("PANIC seed {seed} {name} n {n}");
            }
            Ok(Err(e)) => println!("error seed {seed} {name} n {n}: {e}"),
            Ok(Ok(mesh)) => {
                let report = topology::analyze(n, &mesh.triangles);
                let pairs = topology::intersecting_pairs(&pts, &mesh.triangles);
                let bad = !report.is_clean()
                    || pairs > 0
                    || report.boundary_loops != mesh.summary.boundary_loops;
                let micros = seconds * 1e6 / n.max(1) as f64;
                let verdict = if bad {
                    "BAD"
                } else if micros > 60.0 {
                    "SLOW"
                } else {
                    "ok"
                };
                println!(
                    "{verdict} seed {seed} {name} k {} denoise {} n {n} triangles {} loops {} \
                     pairs {pairs} {seconds:.2} s {micros:.1} µs/point",
                    params.k,
                    params.denoise,
                    mesh.triangles.len(),
                    mesh.summary.boundary_loops,
                );
                if bad {
                    failures += 1;
                    println!("   {report:?}");
                }
            }
        }
    }
    if failures > 0 {
        std::process::exit(1);
    }
}

fn write_xyz(path: &Path, pts: &[[f32; 3]]) {
    let text: String = pts
        .iter()
        .map(|p| format!("{} {} {}\n", p[0], p[1], p[2]))
        .collect();
    if let Err(e) = std::fs::write(path, text) {
        eprintln!("stress: cannot write {}: {e}", path.display());
        std::process::exit(2);
    }
}
