//! Shared by the benchmarks: seeded point generators (uniform on a sphere and a torus), a
//! binary PLY writer for the peers, and the process's memory figures from `/proc/self/status`.
#![allow(dead_code)]

use std::io::{self, Write};
use std::path::Path;

/// splitmix64: tiny, seeded, the same stream on every machine (no `rand` dependency, so the
/// clouds stay identical whatever crate versions the lock file picks).
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng(seed)
    }
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The synthetic shapes of the scaling series.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    /// Unit sphere.
    Sphere,
    /// Torus with radii R = 1, r = 0.35 (area-uniform by rejection).
    Torus,
}

impl Shape {
    pub fn parse(s: &str) -> Option<Shape> {
        match s {
            "sphere" => Some(Shape::Sphere),
            "torus" => Some(Shape::Torus),
            _ => None,
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            Shape::Sphere => "sphere",
            Shape::Torus => "torus",
        }
    }
}

pub const TORUS_R: f64 = 1.0;
pub const TORUS_TUBE: f64 = 0.35;

/// `n` points uniformly distributed over the surface of `shape`, reproducible from `seed`.
pub fn generate(shape: Shape, n: usize, seed: u64) -> Vec<[f32; 3]> {
    let mut rng = Rng::new(seed ^ (shape as u64 + 1).wrapping_mul(0x2545_f491_4f6c_dd1d));
    let tau = std::f64::consts::TAU;
    let mut pts = Vec::with_capacity(n);
    while pts.len() < n {
        match shape {
            Shape::Sphere => {
                let z = 2.0 * rng.unit() - 1.0;
                let phi = tau * rng.unit();
                let r = (1.0 - z * z).max(0.0).sqrt();
                pts.push([(r * phi.cos()) as f32, (r * phi.sin()) as f32, z as f32]);
            }
            Shape::Torus => {
                // Area element ∝ (R + r cos θ): accept θ with that probability.
                let theta = tau * rng.unit();
                let phi = tau * rng.unit();
                let w = rng.unit();
                let ring = TORUS_R + TORUS_TUBE * theta.cos();
                if w * (TORUS_R + TORUS_TUBE) > ring {
                    continue;
                }
                pts.push([
                    (ring * phi.cos()) as f32,
                    (ring * phi.sin()) as f32,
                    (TORUS_TUBE * theta.sin()) as f32,
                ]);
            }
        }
    }
    pts
}

/// Writes `points` as a binary little-endian PLY with `float x y z` (what every peer reads).
pub fn write_ply(path: &Path, points: &[[f32; 3]]) -> io::Result<()> {
    let mut f = io::BufWriter::new(std::fs::File::create(path)?);
    write!(
        f,
        "ply\nformat binary_little_endian 1.0\ncomment lot bench generator\nelement vertex {}\n\
         property float x\nproperty float y\nproperty float z\nend_header\n",
        points.len()
    )?;
    for p in points {
        for c in p {
            f.write_all(&c.to_le_bytes())?;
        }
    }
    f.flush()
}

/// A `/proc/self/status` field in bytes (`VmRSS`, `VmHWM`), when the platform has it.
pub fn status_bytes(field: &str) -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with(field))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// Resets the peak RSS (`VmHWM`) to the current RSS (Linux: `5` into `/proc/self/clear_refs`),
/// so the peak measured afterwards belongs to what runs afterwards. False when not possible.
pub fn reset_peak_rss() -> bool {
    std::fs::write("/proc/self/clear_refs", "5").is_ok()
}

/// Whether criterion runs for real (`cargo bench` passes `--bench`) rather than as a quick check
/// (`cargo test`, which runs every bench target once at small sizes).
pub fn full_run() -> bool {
    std::env::args().any(|a| a == "--bench")
}
