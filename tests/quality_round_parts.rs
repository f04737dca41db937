//! Round parts with square rims (a cylinder, a pipe, a flange), sampled uniformly at random by
//! area from a tessellated export of the part: the mesh must face out of the part everywhere
//! away from the rims. A front that turns over at a rim grows an island facing into the part,
//! cut off from the rest of its face by a long loop (see `islands`).

mod common;
use common::{Rng, assert_clean, genus};
use std::f32::consts::TAU;

/// A closed profile in the (r, z) half-plane, counter-clockwise, so that its outward normal
/// is the segment direction turned clockwise.
struct Part {
    name: &'static str,
    profile: &'static [[f32; 2]],
    genus: i64,
}

const PARTS: [Part; 3] = [
    Part {
        name: "cylinder",
        profile: &[[0.0, 0.0], [1.0, 0.0], [1.0, 1.5], [0.0, 1.5]],
        genus: 0,
    },
    Part {
        name: "pipe",
        profile: &[[0.6, 0.0], [1.0, 0.0], [1.0, 1.5], [0.6, 1.5]],
        genus: 1,
    },
    Part {
        name: "flange",
        profile: &[
            [0.3, 0.0],
            [1.5, 0.0],
            [1.5, 0.3],
            [0.7, 0.3],
            [0.7, 1.5],
            [0.3, 1.5],
        ],
        genus: 1,
    },
];

/// Facets round the axis, as a CAD part's tessellated export has them (the cloud is sampled
/// from the export, as a probe file or a simulated scan often is).
const FACETS: usize = 256;

fn segments(part: &Part) -> impl Iterator<Item = ([f32; 2], [f32; 2])> + '_ {
    let p = part.profile;
    (0..p.len()).map(move |i| (p[i], p[(i + 1) % p.len()]))
}

/// `n` points uniform by area on the surface of revolution of the part's profile.
fn sample(part: &Part, n: usize, rng: &mut Rng) -> Vec<[f32; 3]> {
    // A segment sweeps a frustum of area π (r0 + r1) × length.
    let areas: Vec<f32> = segments(part)
        .map(|(a, b)| (a[0] + b[0]) * ((b[0] - a[0]).hypot(b[1] - a[1])))
        .collect();
    let total: f32 = areas.iter().sum();
    (0..n)
        .map(|_| {
            let mut pick = rng.next_f32() * total;
            let mut s = 0;
            while s + 1 < areas.len() && pick >= areas[s] {
                pick -= areas[s];
                s += 1;
            }
            let (a, b) = segments(part).nth(s).unwrap();
            // Along the segment the density grows with r: invert the CDF of r(t) = r0 + t·dr.
            let (r0, dr) = (a[0], b[0] - a[0]);
            let u = rng.next_f32();
            let t = if dr.abs() < 1e-6 {
                u
            } else {
                ((r0 * r0 + u * (2.0 * r0 * dr + dr * dr)).sqrt() - r0) / dr
            };
            let (r, z) = (r0 + t * dr, a[1] + t * (b[1] - a[1]));
            // On the facet of a tessellated export: the chord between the facet's corners.
            let at = FACETS as f32 * rng.next_f32();
            let (k, f) = (at.floor(), at.fract());
            let (a0, a1) = (TAU * k / FACETS as f32, TAU * (k + 1.0) / FACETS as f32);
            let x = (1.0 - f) * a0.cos() + f * a1.cos();
            let y = (1.0 - f) * a0.sin() + f * a1.sin();
            [r * x, r * y, z]
        })
        .collect()
}

/// The outward normal of the part at the profile segment nearest to (r, z), and the distance
/// from (r, z) to the nearest corner of the profile.
fn outward(part: &Part, r: f32, z: f32) -> ([f32; 2], f32) {
    let mut best = (f32::INFINITY, [0.0, 0.0]);
    for (a, b) in segments(part) {
        let (dx, dz) = (b[0] - a[0], b[1] - a[1]);
        let len2 = dx * dx + dz * dz;
        let t = (((r - a[0]) * dx + (z - a[1]) * dz) / len2).clamp(0.0, 1.0);
        let d = (r - a[0] - t * dx).hypot(z - a[1] - t * dz);
        if d < best.0 {
            let len = len2.sqrt();
            best = (d, [dz / len, -dx / len]);
        }
    }
    let corner = part
        .profile
        .iter()
        .map(|c| (r - c[0]).hypot(z - c[1]))
        .fold(f32::INFINITY, f32::min);
    (best.1, corner)
}

/// Triangles farther than `margin` from every rim whose normal faces into the part.
fn facing_in(part: &Part, points: &[[f32; 3]], mesh: &lot::Triangulation, margin: f32) -> usize {
    mesh.triangles
        .iter()
        .filter(|t| {
            let p = t.map(|i| glam::Vec3::from(points[i as usize]));
            let normal = (p[1] - p[0]).cross(p[2] - p[0]);
            let c = (p[0] + p[1] + p[2]) / 3.0;
            let r = c.truncate().length();
            let (n, corner) = outward(part, r, c.z);
            let radial = if r > 0.0 {
                c.truncate() / r
            } else {
                glam::Vec2::X
            };
            let out = glam::Vec3::new(radial.x * n[0], radial.y * n[0], n[1]);
            corner > margin && normal.dot(out) < 0.0
        })
        .count()
}

#[test]
fn randomly_sampled_round_parts_face_out_of_the_part_and_keep_their_genus() {
    let mut inward = 0;
    let mut long_loops = 0;
    for part in &PARTS {
        for seed in 1..=6u64 {
            let mut rng = Rng(seed * 7919 + part.name.len() as u64);
            let points = sample(part, 30_000, &mut rng);
            let mesh = lot::triangulate(&points, &lot::Params::default()).unwrap();
            let report = assert_clean(&points, &mesh);
            let s = &mesh.summary;
            // 30,000 points over ~16 square units: a spacing of ~0.025; two of them off the rims.
            let wrong = facing_in(part, &points, &mesh, 0.06);
            let longest = report.longest_boundary_loop;
            println!(
                "{} seed {seed}: {} loops (longest {longest}), genus {}, {wrong} triangles facing in",
                part.name,
                s.boundary_loops,
                genus(&report)
            );
            assert_eq!(s.components, 1, "{} seed {seed}: {s:?}", part.name);
            inward += wrong;
            long_loops += usize::from(longest > 16);
            if s.boundary_loops == 0 {
                assert_eq!(genus(&report), part.genus, "{} seed {seed}", part.name);
            }
        }
    }
    assert_eq!(inward, 0, "{inward} triangles face into the parts");
    assert_eq!(
        long_loops, 0,
        "{long_loops} parts keep a loop of more than 16 edges"
    );
}

#[test]
fn a_front_turned_over_at_a_rim_leaves_no_island_facing_into_the_part() {
    // A draw on which the front crossed the top rim through a triangle standing sideways and
    // grew 523 triangles over the wall facing in, cut off by a loop of 128 edges.
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/faceted_cylinder.ply");
    let points = common::read_xyz(&path);
    let mesh = lot::triangulate(&points, &lot::Params::default()).unwrap();
    let report = assert_clean(&points, &mesh);
    let wrong = facing_in(&PARTS[0], &points, &mesh, 0.06);
    assert_eq!(
        wrong, 0,
        "{wrong} triangles face into the cylinder: {:?}",
        mesh.summary
    );
    assert!(
        report.longest_boundary_loop <= 16,
        "a loop of {} edges: {:?}",
        report.longest_boundary_loop,
        mesh.summary
    );
    assert_eq!(genus(&report), 0);
}
