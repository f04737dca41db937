//! The one error type of the library. Every variant says what was wrong with the input or the
//! run in terms a caller can act on; `Display` gives the sentence, the fields give the facts.

use std::fmt;

/// Why a triangulation did not produce a mesh.
#[derive(Debug, Clone, PartialEq)]
pub enum Error {
    /// A parameter is outside its valid range; `name` is the field of [`crate::Params`].
    InvalidParameter { name: &'static str, reason: String },
    /// Point `index` has a NaN or infinite coordinate.
    NonFinite {
        index: usize,
        axis: usize,
        value: f64,
    },
    /// Fewer distinct points than a triangle needs (after merging duplicates).
    TooFewPoints { points: usize, distinct: usize },
    /// More points than the caller's `max_points` limit allows.
    TooManyPoints { points: usize, limit: usize },
    /// The points span no surface: all of them lie on one line (or are one point).
    Collinear { distinct: usize },
    /// The progress callback asked to stop.
    Cancelled,
    /// An allocation failed.
    OutOfMemory { bytes: usize },
    /// A bug: an invariant of the library did not hold. The message says which.
    Internal(String),
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        const AXES: [char; 3] = ['x', 'y', 'z'];
        match self {
            Error::InvalidParameter { name, reason } => {
                write!(f, "invalid parameter `{name}`: {reason}")
            }
            Error::NonFinite { index, axis, value } => write!(
                f,
                "point {index} has a non-finite {} coordinate ({value})",
                AXES[(*axis).min(2)]
            ),
            Error::TooFewPoints { points, distinct } => write!(
                f,
                "too few points: a triangle needs 3 distinct points, got {distinct} distinct of {points}"
            ),
            Error::TooManyPoints { points, limit } => {
                write!(f, "too many points: {points} exceeds the limit of {limit}")
            }
            Error::Collinear { distinct } => write!(
                f,
                "the {distinct} distinct points are collinear: they span no surface to triangulate"
            ),
            Error::Cancelled => write!(f, "cancelled by the progress callback"),
            Error::OutOfMemory { bytes } => write!(f, "out of memory allocating {bytes} bytes"),
            Error::Internal(msg) => write!(f, "internal error (a bug in lot): {msg}"),
        }
    }
}

impl std::error::Error for Error {}
