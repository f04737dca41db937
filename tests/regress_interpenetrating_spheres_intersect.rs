//! Regression (found 2026-12-25 by a stress run of 1500 random clouds: real crops at uneven
//! density, noisy and double-layer spheres, thin plates, crossing planes, quantized cubes,
//! tubes, far offsets, random parameters; this was the only one not clean).
//!
//! Two unit spheres whose centres are ~0.01 apart, 19787 and 4450 points (density 4.4 : 1),
//! cross each other along a circle. The mesh was manifold and oriented but had 4 intersecting
//! pairs: a hole fill on the sparse sphere made a triangle with 8–11 spacing edges (of the
//! combined cloud), and later a covered point's fan of 4 triangles on the dense sphere went in
//! across it. The intersection guard gathered the triangles near a patch only through the mesh
//! vertices in its corners' k-nearest rows; the long triangle's corners rank 29–86 among the
//! fan's corners' nearest points (beyond k = 24, and the layer split had taken the sparse
//! sphere's points out of those rows anyway), so it was never tested. Two-hop rows and the hole
//! fillers' wide ring still missed it. Fixed by indexing such long triangles in space
//! (`src/long_triangles.rs`).

mod common;

use common::xorshift::{XorShift, sphere};

#[test]
fn interpenetrating_spheres_of_uneven_density_give_no_intersections() {
    // Seed 1664 of the harness as it was then, which drew among 14 kinds (kind 4: the noisy
    // spheres, whose recipe follows); today's `examples/stress.rs` draws among 15.
    let mut r = XorShift(1664u64.wrapping_mul(0x9E3779B97F4A7C15) | 1);
    assert_eq!(r.below(14), 4, "the stress run's cloud kind");
    let n = 2000 + r.below(20000);
    let noise = r.unit() * 0.02;
    let mut pts = sphere(&mut r, n, [0.0; 3], 1.0);
    let m = r.below(n);
    let off = [
        r.gaussian() * 0.01,
        r.gaussian() * 0.01,
        r.gaussian() * 0.01,
    ];
    let radius = 1.0 + r.gaussian() * 0.005;
    pts.extend(sphere(&mut r, m, off, radius));
    for p in &mut pts {
        for x in p.iter_mut() {
            *x += noise * r.gaussian();
        }
    }
    assert_eq!((n, m), (19787, 4450));
    let mesh = lot::triangulate(&pts, &lot::Params::default()).unwrap();
    common::assert_clean(&pts, &mesh);
}
