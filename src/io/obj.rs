//! Wavefront OBJ as a point cloud: the `v x y z [w]` lines, in order. Every other statement
//! (faces, normals, texture coordinates, groups, materials) is ignored: OBJ normals are bound to
//! face corners, not to vertices, so they do not describe the points.

use super::error::ParseError;
use super::lines::{Lines, parse_f64, show, trim, whitespace_tokens};
use super::{Location, PointCloud, ReadOptions, too_many_points};

pub(super) fn parse(content: &[u8], options: &ReadOptions) -> Result<PointCloud, ParseError> {
    let limit = options.max_points.unwrap_or(usize::MAX);
    let mut positions = Vec::new();
    for (number, line) in Lines::new(content, 1) {
        let mut tokens = whitespace_tokens(trim(line));
        if tokens.next() != Some(b"v") {
            continue;
        }
        let mut xyz = [0.0; 3];
        for (axis, value) in xyz.iter_mut().enumerate() {
            let token = tokens.next().ok_or_else(|| {
                ParseError::at_line(
                    number,
                    format!("a `v` line needs 3 coordinates, found {axis}"),
                )
            })?;
            *value = parse_f64(token).ok_or_else(|| {
                ParseError::at_line(
                    number,
                    format!(
                        "coordinate {}: expected a number, found {}",
                        axis + 1,
                        show(token)
                    ),
                )
            })?;
        }
        if positions.len() == limit {
            return Err(too_many_points(Location::Line(number), limit));
        }
        positions.push(xyz);
    }
    Ok(PointCloud {
        positions,
        normals: None,
        colors: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(s: &str) -> Result<PointCloud, ParseError> {
        parse(s.as_bytes(), &ReadOptions::default())
    }

    #[test]
    fn only_v_lines_count() {
        let c = read(
            "# cube\nmtllib x.mtl\nv 1 2 3\nvn 0 0 1\nvt 0.5 0.5\n  v\t4 5 6 1.0\nf 1 2 3\nvp 1\n",
        )
        .unwrap();
        assert_eq!(c.positions, vec![[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]);
    }

    #[test]
    fn malformed_v_lines_name_the_line() {
        let e = read("v 1 2 3\nv 1 2\n").unwrap_err();
        assert_eq!(e.location, Location::Line(2));
        let e = read("\n\nv 1 x 3\n").unwrap_err();
        assert_eq!(e.location, Location::Line(3));
        assert!(e.to_string().contains("\"x\""), "{e}");
    }
}
