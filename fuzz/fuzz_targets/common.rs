//! What every reader target checks: a parsed cloud is self-consistent and within the limit, and
//! an error can be displayed (its message is what the CLI prints).

use lot::io::{ParseError, PointCloud, ReadOptions};

/// Splits the first byte off as the `max_points` option: 0 means no limit, else a limit of
/// `byte - 1` points (0..=254), so the limit paths are fuzzed too.
pub fn options(data: &[u8]) -> (ReadOptions, &[u8]) {
    match data.split_first() {
        None => (ReadOptions::default(), data),
        Some((&0, rest)) => (ReadOptions::default(), rest),
        Some((&b, rest)) => (
            ReadOptions {
                max_points: Some(b as usize - 1),
            },
            rest,
        ),
    }
}

pub fn check(result: Result<PointCloud, ParseError>, options: &ReadOptions) {
    match result {
        Ok(cloud) => {
            let n = cloud.positions.len();
            if let Some(normals) = &cloud.normals {
                assert_eq!(normals.len(), n, "one normal per point");
            }
            if let Some(colors) = &cloud.colors {
                assert_eq!(colors.len(), n, "one colour per point");
            }
            if let Some(limit) = options.max_points {
                assert!(n <= limit, "{n} points read past the limit {limit}");
            }
            let _ = cloud.is_f32_exact();
        }
        Err(e) => {
            let message = e.to_string();
            assert!(!message.is_empty(), "an error says what is wrong");
        }
    }
}
