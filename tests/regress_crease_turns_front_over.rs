//! A front that turned over along a sharp crease. Random samplings of boxes put some points a
//! small fraction of the spacing from an edge; the triangles grown there could turn, each
//! within 60° of the last, until the front ran on over a face upside down and met the front
//! that came round the other way with the opposite orientation: a slit of two long loops
//! (a 40,000-point bracket: 4789 triangles facing into the part). See `surface_side`.

mod common;

use common::{Rng, assert_clean};
use glam::Vec3;
use lot::Params;

/// `n` points uniform by area on the surface of the box [0, d]: no point on an edge.
fn random_box(d: [f32; 3], n: usize, rng: &mut Rng) -> Vec<[f32; 3]> {
    let areas = [d[1] * d[2], d[0] * d[2], d[0] * d[1]];
    let total = 2.0 * areas.iter().sum::<f32>();
    (0..n)
        .map(|_| {
            let mut pick = rng.next_f32() * total;
            let mut axis = 0;
            while axis < 2 && pick >= 2.0 * areas[axis] {
                pick -= 2.0 * areas[axis];
                axis += 1;
            }
            let mut p = [0.0f32; 3];
            for (i, c) in p.iter_mut().enumerate() {
                *c = rng.next_f32() * d[i];
            }
            p[axis] = if pick < areas[axis] { 0.0 } else { d[axis] };
            p
        })
        .collect()
}

/// Triangles facing into the box: their normal more than 120° from the outward normal of the
/// face nearest their centroid.
fn facing_in(points: &[[f32; 3]], mesh: &lot::Triangulation, d: [f32; 3]) -> usize {
    mesh.triangles
        .iter()
        .filter(|t| {
            let p = t.map(|v| Vec3::from_array(points[v as usize]));
            let n = (p[1] - p[0]).cross(p[2] - p[0]).normalize_or_zero();
            let c = (p[0] + p[1] + p[2]) / 3.0;
            let hi = Vec3::from_array(d) - c;
            let gaps = [c.x, c.y, c.z, hi.x, hi.y, hi.z];
            let face = (0..6).min_by(|&a, &b| gaps[a].total_cmp(&gaps[b])).unwrap();
            let mut out = Vec3::ZERO;
            out[face % 3] = if face < 3 { -1.0 } else { 1.0 };
            n.dot(out) < -0.5
        })
        .count()
}

#[test]
fn randomly_sampled_boxes_keep_every_face_facing_out() {
    let mut worst = (0, 0);
    for seed in 1..=12u64 {
        for d in [[2.0, 1.0, 0.5], [2.0, 1.0, 0.2], [1.0, 1.0, 1.0]] {
            let mut rng = Rng(seed);
            let points = random_box(d, 10_000, &mut rng);
            let mesh = lot::triangulate(&points, &Params::default()).unwrap();
            assert_clean(&points, &mesh);
            let inward = facing_in(&points, &mesh, d);
            if inward > worst.0 {
                worst = (inward, seed);
            }
        }
    }
    // A triangle across an edge can face either face's way; a face turned over is a patch of
    // tens to thousands.
    assert!(
        worst.0 <= 8,
        "{} triangles face in (seed {})",
        worst.0,
        worst.1
    );
}
