//! XYZ, PTS and ASC text clouds: one point per line, `x y z` first, then any columns we ignore
//! (normals, intensity, colour: their meaning differs between exporters, so guessing would be
//! worse than dropping them).
//!
//! Tolerated, because real exporters write them: separators of spaces, tabs, commas or
//! semicolons; comment lines starting with `#` or `//`; blank lines; lines holding a single
//! integer (the point count of a PTS file, before each scan in multi-scan files); and one header
//! line of column names (`X,Y,Z`) before the first point. Anything else that is not three numbers
//! is an error naming the line.

use super::error::ParseError;
use super::lines::{Lines, field_tokens, parse_f64, parse_u64, show, trim};
use super::{Location, PointCloud, ReadOptions, too_many_points};

/// Guessed bytes per line, to reserve roughly once without trusting anything in the file.
const BYTES_PER_LINE_GUESS: usize = 32;

pub(super) fn parse(content: &[u8], options: &ReadOptions) -> Result<PointCloud, ParseError> {
    let limit = options.max_points.unwrap_or(usize::MAX);
    let mut positions = Vec::with_capacity((content.len() / BYTES_PER_LINE_GUESS).min(limit));
    let mut header_allowed = true;
    for (number, line) in Lines::new(content, 1) {
        let line = trim(line);
        if line.is_empty() || line.starts_with(b"#") || line.starts_with(b"//") {
            continue;
        }
        let mut tokens = field_tokens(line);
        let first: [Option<&[u8]>; 3] = [tokens.next(), tokens.next(), tokens.next()];
        let [Some(tx), Some(ty), Some(tz)] = first else {
            let found = first.iter().flatten().count();
            if found == 1 && first[0].and_then(parse_u64).is_some() {
                continue; // a PTS point count
            }
            return Err(ParseError::at_line(
                number,
                format!("expected at least 3 values (x y z), found {found}"),
            ));
        };
        let values = [parse_f64(tx), parse_f64(ty), parse_f64(tz)];
        let [Some(x), Some(y), Some(z)] = values else {
            if header_allowed && values.iter().all(Option::is_none) {
                header_allowed = false;
                continue; // column names before the first point
            }
            let (column, token) = values
                .iter()
                .zip([tx, ty, tz])
                .enumerate()
                .find_map(|(i, (v, t))| v.is_none().then_some((i + 1, t)))
                .unwrap_or((1, tx));
            return Err(ParseError::at_line(
                number,
                format!("column {column}: expected a number, found {}", show(token)),
            ));
        };
        header_allowed = false;
        if positions.len() == limit {
            return Err(too_many_points(Location::Line(number), limit));
        }
        positions.push([x, y, z]);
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
    fn separators_comments_and_extra_columns() {
        let c = read(
            "# a comment\n// another\n\n1 2 3\n4\t5\t6 0 0 1\n7,8,9,255,0,0\r\n 10 ; 11 ; 12 \n",
        )
        .unwrap();
        assert_eq!(
            c.positions,
            vec![
                [1.0, 2.0, 3.0],
                [4.0, 5.0, 6.0],
                [7.0, 8.0, 9.0],
                [10.0, 11.0, 12.0]
            ]
        );
        assert!(c.normals.is_none() && c.colors.is_none());
    }

    #[test]
    fn pts_count_lines_and_a_header_line_are_skipped() {
        let c = read("2\n1 2 3 -1000 10 20 30\n4 5 6 -990 1 2 3\n1\n7 8 9 0\n").unwrap();
        assert_eq!(c.len(), 3);
        let c = read("X,Y,Z,Intensity\n1,2,3,4\n").unwrap();
        assert_eq!(c.positions, vec![[1.0, 2.0, 3.0]]);
    }

    #[test]
    fn many_digits_keep_double_precision() {
        let c = read("5000000.001 4000000.002 100.003\n").unwrap();
        assert_eq!(c.positions[0], [5000000.001, 4000000.002, 100.003]);
    }

    #[test]
    fn a_bad_token_names_its_line_and_column() {
        let e = read("1 2 3\n4 five 6\n").unwrap_err();
        assert_eq!(e.location, Location::Line(2));
        assert!(e.to_string().contains("line 2: column 2"), "{e}");
        assert!(e.to_string().contains("\"five\""), "{e}");
        // Only the first data line may be a header.
        let e = read("x y z\nx y z\n").unwrap_err();
        assert_eq!(e.location, Location::Line(2));
    }

    #[test]
    fn too_few_columns_is_an_error() {
        let e = read("1 2 3\n1 2\n").unwrap_err();
        assert_eq!(e.location, Location::Line(2));
        assert!(e.message.contains("found 2"), "{e}");
    }

    #[test]
    fn comments_only_is_an_empty_cloud() {
        assert!(read("# nothing\n\n").unwrap().is_empty());
    }

    #[test]
    fn the_point_limit_is_enforced() {
        let options = ReadOptions {
            max_points: Some(2),
        };
        assert_eq!(parse(b"1 2 3\n4 5 6\n", &options).unwrap().len(), 2);
        let e = parse(b"1 2 3\n4 5 6\n7 8 9\n", &options).unwrap_err();
        assert_eq!(e.location, Location::Line(3));
    }
}
