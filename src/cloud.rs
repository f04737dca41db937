//! Input points: the [`PointSource`] trait over caller buffers, validation, and the centred f32
//! copy every later stage works on.

use crate::Error;
use glam::Vec3;

/// Read access to a caller's points. Implemented for `[[f32; 3]]` and `[[f64; 3]]`; the C ABI
/// implements it for strided float and double buffers.
pub trait PointSource: Sync {
    /// Number of points.
    fn len(&self) -> usize;
    /// Whether there are no points.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Point `i` (`i < len()`), in double precision.
    fn point(&self, i: usize) -> [f64; 3];
}

impl PointSource for [[f32; 3]] {
    fn len(&self) -> usize {
        <[[f32; 3]]>::len(self)
    }
    fn point(&self, i: usize) -> [f64; 3] {
        let p = self[i];
        [p[0] as f64, p[1] as f64, p[2] as f64]
    }
}

impl PointSource for [[f64; 3]] {
    fn len(&self) -> usize {
        <[[f64; 3]]>::len(self)
    }
    fn point(&self, i: usize) -> [f64; 3] {
        self[i]
    }
}

impl<T: PointSource + ?Sized> PointSource for &T {
    fn len(&self) -> usize {
        (**self).len()
    }
    fn point(&self, i: usize) -> [f64; 3] {
        (**self).point(i)
    }
}

/// The cloud as the geometry sees it: f32 coordinates relative to the per-axis median, so that
/// a scan at UTM-like offsets (5e6 m) keeps sub-millimetre resolution, and scaled by `scale`
/// when its size is far from 1 (see `scale_for`).
pub(crate) struct Cloud {
    pub positions: Vec<Vec3>,
    /// The power of two the coordinates were multiplied by (1 for most clouds).
    pub scale: Scale,
}

/// A power of two 2^e, applied as two factors 2^(e/2) and 2^(e − e/2): a factor of its own
/// would overflow for the subnormal clouds (e up to 1074) it brings to unit size.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Scale([f64; 2]);

impl Scale {
    pub(crate) const ONE: Scale = Scale([1.0, 1.0]);

    fn power_of_two(e: i32) -> Scale {
        Scale([2f64.powi(e / 2), 2f64.powi(e - e / 2)])
    }

    /// `x` × 2^e, exactly unless the result overflows or underflows.
    pub(crate) fn apply(self, x: f64) -> f64 {
        x * self.0[0] * self.0[1]
    }
}

/// Typical offsets from the centre beyond this power of two (either way) are scaled to about 1.
/// The geometry squares and multiplies lengths in f32: a cloud a few 1e19 units across
/// overflows its squared distances, one whose spacing is under ~1e-10 underflows the products
/// of its edges (every point then looked like a duplicate of every other). Within the band
/// nothing changes, so the results of ordinary clouds stay exactly what they were; beyond it,
/// the scale is a power of two, which changes no rounding, so a cloud meshes the same at any
/// size.
const UNSCALED_MAGNITUDE_LOG2: i32 = 20;

/// The power of two that brings the median of the points' largest offsets from `centre` to
/// [1, 2), if that median lies outside 2^±`UNSCALED_MAGNITUDE_LOG2`; else 1. The median, not the
/// largest offset: a few far outliers must not shrink the bulk of the cloud into underflow.
fn scale_for(source: &dyn PointSource, centre: [f64; 3]) -> Scale {
    let n = source.len();
    let mut offsets: Vec<f64> = (0..n)
        .map(|i| {
            let p = source.point(i);
            (0..3).map(|a| (p[a] - centre[a]).abs()).fold(0.0, f64::max)
        })
        .collect();
    let typical = *offsets.select_nth_unstable_by(n / 2, f64::total_cmp).1;
    if !(typical > 0.0 && typical.is_finite()) {
        return Scale::ONE;
    }
    let e = typical.log2().floor() as i32;
    if e.abs() <= UNSCALED_MAGNITUDE_LOG2 {
        Scale::ONE
    } else {
        Scale::power_of_two(-e)
    }
}

/// Checks every coordinate is finite, then centres the cloud in f64 and stores it in f32.
pub(crate) fn load(source: &dyn PointSource) -> Result<Cloud, Error> {
    use rayon::prelude::*;
    let n = source.len();
    let (lo, hi) = (0..n)
        .into_par_iter()
        .try_fold(
            || ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]),
            |(mut lo, mut hi), i| {
                let p = source.point(i);
                for axis in 0..3 {
                    if !p[axis].is_finite() {
                        return Err((i, axis, p[axis]));
                    }
                    lo[axis] = lo[axis].min(p[axis]);
                    hi[axis] = hi[axis].max(p[axis]);
                }
                Ok((lo, hi))
            },
        )
        .try_reduce(
            || ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]),
            |a, b| {
                Ok((
                    [a.0[0].min(b.0[0]), a.0[1].min(b.0[1]), a.0[2].min(b.0[2])],
                    [a.1[0].max(b.1[0]), a.1[1].max(b.1[1]), a.1[2].max(b.1[2])],
                ))
            },
        )
        .map_err(|_| {
            // Report the lowest bad index, whatever thread found one first.
            let (index, axis, value) = first_non_finite(source);
            Error::NonFinite { index, axis, value }
        })?;
    if n == 0 {
        return Ok(Cloud {
            positions: Vec::new(),
            scale: Scale::ONE,
        });
    }
    // The per-axis median, not the box centre: with a few far outliers the box centre lands
    // between them and the cloud, where f32 cannot resolve the cloud any more; the median
    // stays inside the bulk of the points, which keep full precision.
    let _ = (lo, hi);
    let centre = [0, 1, 2].map(|axis| {
        let mut c: Vec<f64> = (0..n).map(|i| source.point(i)[axis]).collect();
        let mid = n / 2;
        *c.select_nth_unstable_by(mid, f64::total_cmp).1
    });
    let scale = scale_for(source, centre);
    let positions = (0..n)
        .into_par_iter()
        .map(|i| {
            let p = source.point(i);
            Vec3::new(
                scale.apply(p[0] - centre[0]) as f32,
                scale.apply(p[1] - centre[1]) as f32,
                scale.apply(p[2] - centre[2]) as f32,
            )
        })
        .collect();
    Ok(Cloud { positions, scale })
}

fn first_non_finite(source: &dyn PointSource) -> (usize, usize, f64) {
    for i in 0..source.len() {
        let p = source.point(i);
        if let Some(axis) = p.iter().position(|c| !c.is_finite()) {
            return (i, axis, p[axis]);
        }
    }
    (0, 0, f64::NAN) // not reached: called only after a non-finite coordinate was seen
}
