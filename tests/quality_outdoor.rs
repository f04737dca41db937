//! Issue 7's uneven density as an outdoor scan has it: a terrestrial scanner 1.5 m above the
//! ground sweeps rays on an angular grid, so the density on the ground falls with the square
//! of the range (1:400 between 1 m and 20 m) and the rows across the rays stretch with it (at
//! 12 m they lie 8 times farther apart than the points along them). Walls and poles stand on
//! the ground on one side; the other side is open ground, which must come out without holes.

mod common;
use common::*;
use glam::Vec3;
use lot::{Params, triangulate};

const SCANNER: Vec3 = Vec3::new(0.0, 0.0, 1.5);
/// Returns beyond this range are dropped, as a scanner's are.
const MAX_RANGE: f32 = 30.0;

/// Boxes (walls, a kerb, a building) and poles (centre, radius, height), all at x > 1.
const BOXES: [([f32; 3], [f32; 3]); 3] = [
    ([5.0, -3.0, 0.0], [9.0, 4.0, 6.0]),
    ([2.0, -10.0, 0.0], [4.0, -8.0, 0.8]),
    ([15.0, 10.0, 0.0], [25.0, 13.0, 10.0]),
];
const POLES: [([f32; 2], f32, f32); 2] = [([3.0, 3.0], 0.15, 4.0), ([3.0, -2.0], 0.08, 2.5)];

/// Distance along the ray `d` from the scanner to the box `lo`..`hi`, if it hits it.
fn hit_box(d: Vec3, lo: Vec3, hi: Vec3) -> Option<f32> {
    let (t0, t1) = ((lo - SCANNER) / d, (hi - SCANNER) / d);
    let (near, far) = (t0.min(t1).max_element(), t0.max(t1).min_element());
    (near > 0.0 && far >= near).then_some(near)
}

/// Distance along the ray `d` to the side of the upright pole at `c`, if it hits it.
fn hit_pole(d: Vec3, c: [f32; 2], radius: f32, height: f32) -> Option<f32> {
    let (ox, oy) = (SCANNER.x - c[0], SCANNER.y - c[1]);
    let a = d.x * d.x + d.y * d.y;
    let b = 2.0 * (ox * d.x + oy * d.y);
    let disc = b * b - 4.0 * a * (ox * ox + oy * oy - radius * radius);
    if a == 0.0 || disc < 0.0 {
        return None;
    }
    let t = (-b - disc.sqrt()) / (2.0 * a);
    let z = SCANNER.z + t * d.z;
    (t > 0.0 && (0.0..=height).contains(&z)).then_some(t)
}

/// The scan: one return per ray on a grid of `step_deg` in azimuth and elevation (from 70°
/// down to 30° up), the nearest surface hit, with Gaussian range noise `noise` (metres).
fn terrestrial_scan(step_deg: f32, noise: f32, rng: &mut Rng) -> Vec<[f32; 3]> {
    let mut points = Vec::new();
    let steps = |from: f32, to: f32| {
        let n = ((to - from) / step_deg) as usize;
        (0..n).map(move |i| (from + i as f32 * step_deg).to_radians())
    };
    for azimuth in steps(0.0, 360.0) {
        for elevation in steps(-70.0, 30.0) {
            let d = Vec3::new(
                elevation.cos() * azimuth.cos(),
                elevation.cos() * azimuth.sin(),
                elevation.sin(),
            );
            let ground = if d.z < 0.0 {
                -SCANNER.z / d.z
            } else {
                f32::INFINITY
            };
            let boxes = BOXES
                .iter()
                .filter_map(|&(lo, hi)| hit_box(d, lo.into(), hi.into()));
            let poles = POLES.iter().filter_map(|&(c, r, h)| hit_pole(d, c, r, h));
            let range = boxes.chain(poles).fold(ground, f32::min);
            if range < MAX_RANGE {
                let range = range + noise * rng.gaussian();
                points.push((SCANNER + d * range).to_array());
            }
        }
    }
    points
}

/// On the open ground: the half away from the walls and poles, between 1 m (outside the
/// scanner's blind disk, 0.55 m) and 12 m of range.
fn on_open_ground(p: [f32; 3]) -> bool {
    let range = p[0].hypot(p[1]);
    p[2].abs() < 0.05 && p[0] < -0.5 && (1.0..12.0).contains(&range)
}

/// Range noise of 2 and 3 mm: a fifth of the spacing on the ground nearest the scanner (1 cm
/// between rays at 1 m). Measured at 4 mm: 99.40% of the points used, 4 edges open on that
/// ground; at 5 mm, 318, where fronts that met there could not be zipped (`--denoise` is for
/// such noise). Figures at 2 and 3 mm: 10 and 18 loops (all true boundaries), 99.89% and
/// 99.71% used.
#[test]
fn a_terrestrial_scan_meshes_its_open_ground_without_holes() {
    for (noise, seed) in [(0.002, 1), (0.003, 2)] {
        let points = terrestrial_scan(0.6, noise, &mut Rng(seed));
        let mesh = triangulate(&points, &Params::default()).expect("triangulates");
        let report = assert_clean(&points, &mesh);
        let used = used_share(&mesh);
        assert!(used >= 0.995, "noise {noise}: used {used}");
        // A hole in the ground shows as boundary edges there: the true boundaries (the blind
        // disk, the range limit, the shadows behind the walls and poles) all lie elsewhere.
        let mut half_edges = std::collections::HashSet::new();
        for t in &mesh.triangles {
            for i in 0..3 {
                half_edges.insert((t[i], t[(i + 1) % 3]));
            }
        }
        let open_ground_rims = half_edges
            .iter()
            .filter(|&&(a, b)| !half_edges.contains(&(b, a)))
            .filter(|&&(a, b)| {
                on_open_ground(points[a as usize]) || on_open_ground(points[b as usize])
            })
            .count();
        assert_eq!(open_ground_rims, 0, "noise {noise}: {report:?}");
    }
}
