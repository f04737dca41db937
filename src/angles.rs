//! The shape of a mesh's triangles: how their smallest angles are distributed (what `--stats`
//! reports, and what the mesh-quality tables compare with the peers').

/// Upper edges (degrees) of the histogram bins of the smallest angle; the last bin is 50°–60°
/// (no triangle's smallest angle exceeds 60°).
pub const MIN_ANGLE_BINS_DEG: [f64; 6] = [10.0, 20.0, 30.0, 40.0, 50.0, 60.0];

/// Angle statistics of a triangle mesh.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct AngleStats {
    /// Triangles measured (degenerate ones, with a zero-length edge, count in the first bin).
    pub triangles: usize,
    /// Per bin of [`MIN_ANGLE_BINS_DEG`]: triangles whose smallest angle falls in it.
    pub min_angle_histogram: [usize; 6],
    /// Mean of the smallest angle, in degrees.
    pub mean_min_angle_deg: f64,
    /// Triangles with an angle over 120° (the obtuse slivers).
    pub max_angle_over_120: usize,
}

impl AngleStats {
    /// The share of triangles whose smallest angle is under `MIN_ANGLE_BINS_DEG[bin]`.
    pub fn share_below(&self, bin: usize) -> f64 {
        let below: usize = self.min_angle_histogram[..=bin].iter().sum();
        below as f64 / self.triangles.max(1) as f64
    }
}

/// Measures `triangles` over `points` (indices must be in range).
pub fn angle_stats(points: &[[f64; 3]], triangles: &[[u32; 3]]) -> AngleStats {
    let mut stats = AngleStats {
        triangles: triangles.len(),
        ..Default::default()
    };
    let mut sum = 0.0;
    for t in triangles {
        let p = t.map(|i| glam::DVec3::from_array(points[i as usize]));
        let (lo, hi) = angles_deg(p);
        let bin = MIN_ANGLE_BINS_DEG
            .iter()
            .position(|&edge| lo < edge)
            .unwrap_or(MIN_ANGLE_BINS_DEG.len() - 1);
        stats.min_angle_histogram[bin] += 1;
        sum += lo;
        if hi > 120.0 {
            stats.max_angle_over_120 += 1;
        }
    }
    stats.mean_min_angle_deg = sum / triangles.len().max(1) as f64;
    stats
}

/// The smallest and largest angle of a triangle, in degrees (0 and 180 when degenerate).
fn angles_deg(p: [glam::DVec3; 3]) -> (f64, f64) {
    let mut lo = f64::INFINITY;
    let mut hi: f64 = 0.0;
    for i in 0..3 {
        let (a, b) = (p[(i + 1) % 3] - p[i], p[(i + 2) % 3] - p[i]);
        if a.length_squared() == 0.0 || b.length_squared() == 0.0 {
            return (0.0, 180.0);
        }
        let angle = a.angle_between(b).to_degrees();
        lo = lo.min(angle);
        hi = hi.max(angle);
    }
    (lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_equilateral_and_a_sliver_fall_in_the_end_bins() {
        let h = 3f64.sqrt() / 2.0;
        let points = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.5, h, 0.0],
            [0.5, 0.01, 0.0],
        ];
        let s = angle_stats(&points, &[[0, 1, 2], [0, 1, 3]]);
        assert_eq!(s.min_angle_histogram, [1, 0, 0, 0, 0, 1]);
        assert_eq!(s.max_angle_over_120, 1);
        assert!((s.share_below(0) - 0.5).abs() < 1e-12);
        assert!((s.mean_min_angle_deg - (60.0 + 1.1458) / 2.0).abs() < 1e-3);
    }

    #[test]
    fn a_degenerate_triangle_counts_as_the_worst() {
        let points = [[0.0; 3], [0.0; 3], [1.0, 0.0, 0.0]];
        let s = angle_stats(&points, &[[0, 1, 2]]);
        assert_eq!((s.min_angle_histogram[0], s.max_angle_over_120), (1, 1));
    }
}
