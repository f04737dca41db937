//! The stress harness's generator (`examples/stress.rs`, which includes this file), shared with
//! the regression tests that regenerate a cloud it found: xorshift64, so that a cloud is
//! reproducible from its seed alone.

use std::f32::consts::TAU;

pub struct XorShift(pub u64);

impl XorShift {
    pub fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    pub fn unit(&mut self) -> f32 {
        (self.next() >> 40) as f32 / (1u64 << 24) as f32
    }
    pub fn gaussian(&mut self) -> f32 {
        let (a, b) = (self.unit().max(1e-7), self.unit());
        (-2.0 * a.ln()).sqrt() * (TAU * b).cos()
    }
    pub fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// `n` points uniformly at random on the sphere of `radius` about `centre` (normalised
/// Gaussian directions).
pub fn sphere(r: &mut XorShift, n: usize, centre: [f32; 3], radius: f32) -> Vec<[f32; 3]> {
    (0..n)
        .map(|_| {
            let d = [r.gaussian(), r.gaussian(), r.gaussian()];
            let len = d.iter().map(|x| x * x).sum::<f32>().sqrt().max(1e-6);
            [0, 1, 2].map(|a| centre[a] + radius * d[a] / len)
        })
        .collect()
}
