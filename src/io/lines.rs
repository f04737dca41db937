//! Line splitting, tokens and numbers: the lexing shared by the text formats (XYZ/PTS/ASC, OBJ
//! and the ASCII body of PLY). Works on bytes so that a stray non-UTF-8 byte is an error on its
//! line, not a failure to read the whole file.

/// The lines of a buffer, numbered from 1, without their `\n` or `\r\n`.
pub(super) struct Lines<'a> {
    rest: &'a [u8],
    number: usize,
}

impl<'a> Lines<'a> {
    /// Lines of `bytes`; the first one gets number `first_number`.
    pub(super) fn new(bytes: &'a [u8], first_number: usize) -> Self {
        Lines {
            rest: bytes,
            number: first_number.saturating_sub(1),
        }
    }
}

impl Lines<'_> {
    /// The number the next line gets (one past the last line at the end).
    pub(super) fn next_number(&self) -> usize {
        self.number + 1
    }
}

impl<'a> Iterator for Lines<'a> {
    type Item = (usize, &'a [u8]);

    fn next(&mut self) -> Option<Self::Item> {
        if self.rest.is_empty() {
            return None;
        }
        let (line, rest) = match self.rest.iter().position(|&b| b == b'\n') {
            Some(end) => (&self.rest[..end], &self.rest[end + 1..]),
            None => (self.rest, &self.rest[self.rest.len()..]),
        };
        self.rest = rest;
        self.number += 1;
        let line = line.strip_suffix(b"\r").unwrap_or(line);
        Some((self.number, line))
    }
}

/// Splits on spaces and tabs.
pub(super) fn whitespace_tokens(line: &[u8]) -> impl Iterator<Item = &[u8]> {
    line.split(|&b| b == b' ' || b == b'\t' || b == b'\x0b' || b == b'\x0c')
        .filter(|t| !t.is_empty())
}

/// Splits on spaces, tabs, commas and semicolons (the separators point-cloud exporters use).
pub(super) fn field_tokens(line: &[u8]) -> impl Iterator<Item = &[u8]> {
    line.split(|&b| matches!(b, b' ' | b'\t' | b',' | b';' | b'\x0b' | b'\x0c'))
        .filter(|t| !t.is_empty())
}

/// Leading and trailing ASCII whitespace removed.
pub(super) fn trim(line: &[u8]) -> &[u8] {
    line.trim_ascii()
}

/// A decimal number (`1`, `-2.5`, `1e-3`, `inf`, `nan`). Non-finite values parse: rejecting them
/// is the triangulator's job, which names the point.
pub(super) fn parse_f64(token: &[u8]) -> Option<f64> {
    std::str::from_utf8(token).ok()?.parse::<f64>().ok()
}

/// A non-negative integer (list counts, PTS point counts).
pub(super) fn parse_u64(token: &[u8]) -> Option<u64> {
    std::str::from_utf8(token).ok()?.parse::<u64>().ok()
}

/// The token as the user should see it in a message: lossy UTF-8, cut to 40 characters.
pub(super) fn show(token: &[u8]) -> String {
    let s = String::from_utf8_lossy(token);
    if s.chars().count() > 40 {
        let cut: String = s.chars().take(40).collect();
        format!("\"{cut}...\"")
    } else {
        format!("\"{s}\"")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_are_numbered_and_lose_their_line_ends() {
        let lines: Vec<_> = Lines::new(b"a\r\nb\n\nc", 1).collect();
        assert_eq!(
            lines,
            vec![
                (1, &b"a"[..]),
                (2, &b"b"[..]),
                (3, &b""[..]),
                (4, &b"c"[..])
            ]
        );
        assert_eq!(Lines::new(b"x\n", 7).next(), Some((7, &b"x"[..])));
        assert_eq!(Lines::new(b"", 1).next(), None);
    }

    #[test]
    fn tokens_split_on_the_usual_separators() {
        let t: Vec<_> = field_tokens(b" 1,2\t3 ;4 ").collect();
        assert_eq!(t, vec![&b"1"[..], b"2", b"3", b"4"]);
        let t: Vec<_> = whitespace_tokens(b"1,2 3").collect();
        assert_eq!(t, vec![&b"1,2"[..], b"3"]);
    }

    #[test]
    fn numbers() {
        assert_eq!(parse_f64(b"-1.5e3"), Some(-1500.0));
        assert!(parse_f64(b"nan").unwrap().is_nan());
        assert_eq!(parse_f64(b"1.5f"), None);
        assert_eq!(parse_f64(b"\xff"), None);
        assert_eq!(parse_u64(b"12"), Some(12));
        assert_eq!(parse_u64(b"-1"), None);
        assert_eq!(show(&[b'a'; 50]).len(), 40 + 5);
    }
}
