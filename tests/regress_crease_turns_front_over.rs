//! A front that turned over along a sharp crease. Random samplings of solids put some points a
//! small fraction of the spacing from an edge; the triangles grown there could turn, each
//! within 60° of the last, until the front ran on over a face upside down and met the front
//! that came round the other way with the opposite orientation: a slit of two long loops
//! (a 40,000-point bracket: 4789 triangles facing into the part). See `surface_side`.
//!
//! Over these 36 boxes the front turned over on the 2 × 1 × 0.2 one, seed 3 (308 triangles
//! facing in) while the mesh's side was read at the new triangle's corners only, fins by then;
//! at most 3 since it is read over the neighbourhood.

mod common;

use common::{Rng, assert_clean};
use glam::Vec3;
use lot::Params;

/// A flat face of a solid: a corner, two edge vectors and the outward normal.
struct Face {
    corner: Vec3,
    u: Vec3,
    v: Vec3,
    out: Vec3,
}

fn face(corner: [f32; 3], u: [f32; 3], v: [f32; 3], out: [f32; 3]) -> Face {
    Face {
        corner: Vec3::from_array(corner),
        u: Vec3::from_array(u),
        v: Vec3::from_array(v),
        out: Vec3::from_array(out),
    }
}

/// The six faces of the box [0, d].
fn box_faces(d: [f32; 3]) -> Vec<Face> {
    let [x, y, z] = d;
    vec![
        face([0.0; 3], [x, 0.0, 0.0], [0.0, y, 0.0], [0.0, 0.0, -1.0]),
        face([0.0, 0.0, z], [x, 0.0, 0.0], [0.0, y, 0.0], [0.0, 0.0, 1.0]),
        face([0.0; 3], [x, 0.0, 0.0], [0.0, 0.0, z], [0.0, -1.0, 0.0]),
        face([0.0, y, 0.0], [x, 0.0, 0.0], [0.0, 0.0, z], [0.0, 1.0, 0.0]),
        face([0.0; 3], [0.0, y, 0.0], [0.0, 0.0, z], [-1.0, 0.0, 0.0]),
        face([x, 0.0, 0.0], [0.0, y, 0.0], [0.0, 0.0, z], [1.0, 0.0, 0.0]),
    ]
}

/// `n` points uniform by area on `faces` (no point on an edge), each with its face's outward
/// normal.
fn sample(faces: &[Face], n: usize, rng: &mut Rng) -> (Vec<[f32; 3]>, Vec<Vec3>) {
    let areas: Vec<f32> = faces.iter().map(|f| f.u.cross(f.v).length()).collect();
    let total: f32 = areas.iter().sum();
    (0..n)
        .map(|_| {
            let mut pick = rng.next_f32() * total;
            let mut i = 0;
            while i + 1 < faces.len() && pick >= areas[i] {
                pick -= areas[i];
                i += 1;
            }
            let f = &faces[i];
            let p = f.corner + f.u * rng.next_f32() + f.v * rng.next_f32();
            (p.to_array(), f.out)
        })
        .unzip()
}

/// Triangles facing into the solid: their normal more than 120° from the mean outward normal
/// of their corners' faces.
fn facing_in(points: &[[f32; 3]], outward: &[Vec3], mesh: &lot::Triangulation) -> usize {
    mesh.triangles
        .iter()
        .filter(|t| {
            let p = t.map(|v| Vec3::from_array(points[v as usize]));
            let n = (p[1] - p[0]).cross(p[2] - p[0]).normalize_or_zero();
            let out = t
                .iter()
                .map(|&v| outward[v as usize])
                .sum::<Vec3>()
                .normalize_or_zero();
            n.dot(out) < -0.5
        })
        .count()
}

/// The most triangles facing in over the seeds, and the seed.
fn worst_over_seeds(
    faces: &[Face],
    n: usize,
    seeds: std::ops::RangeInclusive<u64>,
) -> (usize, u64) {
    let mut worst = (0, 0);
    for seed in seeds {
        let mut rng = Rng(seed);
        let (points, outward) = sample(faces, n, &mut rng);
        let mesh = lot::triangulate(&points, &Params::default()).unwrap();
        assert_clean(&points, &mesh);
        let inward = facing_in(&points, &outward, &mesh);
        if inward > worst.0 {
            worst = (inward, seed);
        }
    }
    worst
}

/// A triangle across an edge can face either face's way; a face turned over is a patch of
/// tens to thousands.
const STRAY_TRIANGLES: usize = 8;

#[test]
fn randomly_sampled_boxes_keep_every_face_facing_out() {
    for d in [[2.0, 1.0, 0.5], [2.0, 1.0, 0.2], [1.0, 1.0, 1.0]] {
        let (worst, seed) = worst_over_seeds(&box_faces(d), 10_000, 1..=12);
        assert!(
            worst <= STRAY_TRIANGLES,
            "box {d:?}: {worst} triangles face in (seed {seed})"
        );
    }
}
