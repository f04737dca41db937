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

/// The stress run's generator (xorshift64), exactly as it made the cloud of seed 1664.
struct XorShift(u64);

impl XorShift {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn unit(&mut self) -> f32 {
        (self.next() >> 40) as f32 / (1u64 << 24) as f32
    }
    fn gaussian(&mut self) -> f32 {
        let (a, b) = (self.unit().max(1e-7), self.unit());
        (-2.0 * a.ln()).sqrt() * (std::f32::consts::TAU * b).cos()
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

fn sphere(r: &mut XorShift, n: usize, centre: [f32; 3], radius: f32) -> Vec<[f32; 3]> {
    (0..n)
        .map(|_| {
            let (x, y, z) = (r.gaussian(), r.gaussian(), r.gaussian());
            let l = (x * x + y * y + z * z).sqrt().max(1e-6);
            [
                centre[0] + radius * x / l,
                centre[1] + radius * y / l,
                centre[2] + radius * z / l,
            ]
        })
        .collect()
}

#[test]
fn interpenetrating_spheres_of_uneven_density_give_no_intersections() {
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
