//! [`PointSource`] over a caller's strided `float` or `double` vertex buffer, read in place.

use super::status::{Failure, lot_status};
use crate::PointSource;
use std::marker::PhantomData;
use std::mem::size_of;

/// A coordinate type a caller buffer may hold.
pub(crate) trait Scalar: Copy + 'static {
    fn to_f64(self) -> f64;
}

impl Scalar for f32 {
    fn to_f64(self) -> f64 {
        self as f64
    }
}

impl Scalar for f64 {
    fn to_f64(self) -> f64 {
        self
    }
}

/// `len` points; point `i` is three `T` at byte offset `i * stride` from `base`.
pub(crate) struct Strided<T> {
    base: *const u8,
    stride: usize,
    len: usize,
    _t: PhantomData<T>,
}

// SAFETY: `Strided` only reads the caller's buffer, which the caller guarantees stays valid
// and unmodified for the whole call (the documented contract of `lot_triangulate*`); shared
// reads from several worker threads are then data-race free.
unsafe impl<T> Sync for Strided<T> {}

impl<T: Scalar> Strided<T> {
    /// Checks the arguments and builds the view. `stride` 0 means packed (`3 * sizeof(T)`).
    ///
    /// # Safety
    ///
    /// Unless `n_points` is 0, `base` must point to a buffer readable at byte offsets
    /// `[i * stride, i * stride + 3 * sizeof(T))` for every `i < n_points`, valid and
    /// unmodified for as long as the view is used.
    pub(crate) unsafe fn new(
        base: *const T,
        n_points: usize,
        stride: usize,
    ) -> Result<Self, Failure> {
        let point_bytes = 3 * size_of::<T>();
        let stride = if stride == 0 { point_bytes } else { stride };
        if stride < point_bytes {
            return Err(Failure::new(
                lot_status::InvalidParameter,
                format!(
                    "invalid parameter `stride_bytes`: {stride} is less than one point \
                     ({point_bytes} bytes); pass 0 for packed points"
                ),
            ));
        }
        if n_points > 0 && base.is_null() {
            return Err(Failure::new(
                lot_status::NullArgument,
                format!("argument `xyz` is NULL but n_points is {n_points}"),
            ));
        }
        let fits = n_points
            .checked_sub(1)
            .map_or(Some(0), |last| {
                last.checked_mul(stride)
                    .and_then(|b| b.checked_add(point_bytes))
            })
            .is_some_and(|bytes| bytes <= isize::MAX as usize);
        if !fits || n_points > u32::MAX as usize {
            return Err(Failure::new(
                lot_status::TooManyPoints,
                format!(
                    "too many points: {n_points} points of stride {stride} cannot be addressed"
                ),
            ));
        }
        Ok(Strided {
            base: base.cast(),
            stride,
            len: n_points,
            _t: PhantomData,
        })
    }
}

impl<T: Scalar> PointSource for Strided<T> {
    fn len(&self) -> usize {
        self.len
    }

    fn point(&self, i: usize) -> [f64; 3] {
        assert!(i < self.len, "point index {i} out of range {}", self.len);
        // SAFETY: `i < len`, so by the contract of `new` the 3 coordinates at byte offset
        // `i * stride` are readable; `new` checked that the offset fits in an isize. Unaligned
        // reads accept any stride and any buffer alignment.
        unsafe {
            let p = self.base.add(i * self.stride).cast::<T>();
            [
                p.read_unaligned().to_f64(),
                p.add(1).read_unaligned().to_f64(),
                p.add(2).read_unaligned().to_f64(),
            ]
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_interleaved_buffer() {
        // x y z nx ny nz per vertex
        let buf: Vec<f32> = (0..12).map(|v| v as f32).collect();
        // SAFETY: two points of stride 24 bytes fit in 48 bytes.
        let s = unsafe { Strided::new(buf.as_ptr(), 2, 24) }.unwrap();
        assert_eq!(s.point(1), [6.0, 7.0, 8.0]);
        // SAFETY: four packed points fit in 48 bytes.
        let s = unsafe { Strided::new(buf.as_ptr(), 4, 0) }.unwrap();
        assert_eq!(s.point(3), [9.0, 10.0, 11.0]);
    }

    #[test]
    fn refuses_bad_arguments() {
        let x = [0.0f64; 3];
        // SAFETY: all of these fail before reading.
        unsafe {
            assert_eq!(
                Strided::new(x.as_ptr(), 1, 8).err().unwrap().status,
                lot_status::InvalidParameter
            );
            assert_eq!(
                Strided::<f64>::new(std::ptr::null(), 1, 0)
                    .err()
                    .unwrap()
                    .status,
                lot_status::NullArgument
            );
            assert!(Strided::<f64>::new(std::ptr::null(), 0, 0).is_ok());
            assert_eq!(
                Strided::new(x.as_ptr(), usize::MAX / 2, 0)
                    .err()
                    .unwrap()
                    .status,
                lot_status::TooManyPoints
            );
        }
    }
}
