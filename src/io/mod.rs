//! File formats: point clouds in (PLY, XYZ/PTS/ASC text, OBJ vertices), meshes out (PLY, OBJ,
//! OFF, STL).
//!
//! This module is the library's only contact with files; the triangulator never does I/O. It
//! never prints and never panics on any input: every malformed file becomes an [`IoError`] whose
//! message names the file and the line (text formats) or the element index and byte offset
//! (binary PLY).
//!
//! Reading works on the whole file in memory (one `read`, then parsing of a byte slice). That is
//! the fastest way to get a 10M-point cloud off the disk, makes every bound check plain slice
//! arithmetic with an exact byte offset for the message, and lets a fuzzer call the parsers
//! ([`parse_ply`], [`parse_text`], [`parse_obj`]) on bytes directly. The cost is the file's size in
//! memory while parsing, next to the cloud itself.
//!
//! Limits on hostile input: no parser allocates from a count in a header beyond what the file can
//! hold. A PLY element of `n` records of at least `s` bytes each must fit in the bytes that follow
//! the header (binary: `n × s`; ASCII: two bytes per property and record), so a header claiming
//! 10^12 vertices fails at once. [`ReadOptions::max_points`] refuses larger clouds before
//! anything is allocated.
//!
//! Writing goes through [`atomic::AtomicFile`]: a temporary file in the target's folder, renamed
//! over the target only when everything was written, removed on any error.

pub mod atomic;
mod error;
mod lines;
mod obj;
mod ply;
mod text;
mod writers;

pub use error::{IoError, IoErrorKind, Location, ParseError};
pub use writers::{encode_mesh, write_mesh};

use std::path::Path;

/// A point cloud as read from a file: positions in double precision (a PLY `double` or a text
/// file's digits are kept: clouds at UTM offsets with millimetre spacing need them), and the
/// per-point normals and colours when the file has them.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PointCloud {
    /// One position per point, in file order.
    pub positions: Vec<[f64; 3]>,
    /// One normal per point (PLY `nx ny nz` or `normal_x normal_y normal_z`), as stored.
    pub normals: Option<Vec<[f32; 3]>>,
    /// One RGBA colour per point (PLY `red green blue [alpha]`); alpha is 255 when absent.
    pub colors: Option<Vec<[u8; 4]>>,
}

impl PointCloud {
    /// Number of points.
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    /// Whether the cloud has no points.
    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }

    /// Whether every coordinate is exactly a 32-bit float, so writing `float` loses nothing.
    /// Writers use `double` (PLY) or 17 significant digits (text) otherwise.
    pub fn is_f32_exact(&self) -> bool {
        self.positions
            .iter()
            .flatten()
            .all(|&c| (c as f32) as f64 == c || c.is_nan())
    }
}

/// Options for the readers.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct ReadOptions {
    /// Refuse files with more points than this (checked against a PLY header before anything is
    /// allocated, and while reading text). `None`: no limit beyond what the file holds.
    pub max_points: Option<usize>,
}

/// The point-cloud formats [`read_points`] understands.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PointFormat {
    /// PLY, ASCII or binary of either endianness; the `vertex` element.
    Ply,
    /// One point per line, `x y z` then ignored columns (`.xyz`, `.pts`, `.asc`, `.txt`, `.csv`).
    Text,
    /// Wavefront OBJ; only the `v` lines.
    Obj,
}

impl PointFormat {
    /// The format an extension names (case-insensitive), if any.
    pub fn from_extension(ext: &str) -> Option<Self> {
        match ext.to_ascii_lowercase().as_str() {
            "ply" => Some(PointFormat::Ply),
            "xyz" | "pts" | "asc" | "txt" | "csv" | "xyzn" | "pwn" => Some(PointFormat::Text),
            "obj" => Some(PointFormat::Obj),
            _ => None,
        }
    }

    /// The format of `content` read from `path`: a file that starts with the PLY magic line is PLY
    /// whatever its name; otherwise the extension decides; otherwise text.
    pub fn detect(path: &Path, content: &[u8]) -> Self {
        if ply::has_magic(content) {
            return PointFormat::Ply;
        }
        path.extension()
            .and_then(|e| e.to_str())
            .and_then(PointFormat::from_extension)
            .unwrap_or(PointFormat::Text)
    }
}

/// The mesh formats [`write_mesh`] writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MeshFormat {
    /// PLY with the input's vertices (and normals and colours) and a `face` element.
    Ply,
    /// Wavefront OBJ (`v`, `vn` when there are normals, `f`).
    Obj,
    /// Object File Format (`OFF`).
    Off,
    /// Binary STL (triangles only: unused points and normals are not stored).
    Stl,
}

impl MeshFormat {
    /// The format an extension names (case-insensitive), if any.
    pub fn from_extension(ext: &str) -> Option<Self> {
        match ext.to_ascii_lowercase().as_str() {
            "ply" => Some(MeshFormat::Ply),
            "obj" => Some(MeshFormat::Obj),
            "off" => Some(MeshFormat::Off),
            "stl" => Some(MeshFormat::Stl),
            _ => None,
        }
    }

    /// The format of `path` by its extension, if it names one.
    pub fn from_path(path: &Path) -> Option<Self> {
        path.extension()
            .and_then(|e| e.to_str())
            .and_then(MeshFormat::from_extension)
    }

    /// The usual extension, without the dot.
    pub fn extension(self) -> &'static str {
        match self {
            MeshFormat::Ply => "ply",
            MeshFormat::Obj => "obj",
            MeshFormat::Off => "off",
            MeshFormat::Stl => "stl",
        }
    }
}

/// How [`write_mesh`] encodes the mesh.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct WriteOptions {
    /// PLY only: write ASCII instead of binary little endian.
    pub ascii: bool,
}

/// Reads the point cloud in `path`, choosing the format with [`PointFormat::detect`].
pub fn read_points(path: &Path, options: &ReadOptions) -> Result<PointCloud, IoError> {
    let content = std::fs::read(path).map_err(|e| IoError::os(path, e))?;
    let format = PointFormat::detect(path, &content);
    parse_points(&content, format, options).map_err(|e| IoError::parse(path, e))
}

/// Reads the point cloud in `path` as `format`, whatever its name and content.
pub fn read_points_as(
    path: &Path,
    format: PointFormat,
    options: &ReadOptions,
) -> Result<PointCloud, IoError> {
    let content = std::fs::read(path).map_err(|e| IoError::os(path, e))?;
    parse_points(&content, format, options).map_err(|e| IoError::parse(path, e))
}

/// Parses `content` as `format`. An empty file is an error in every format: no writer produces
/// one, and reading it as an empty cloud would only move the surprise further down.
pub fn parse_points(
    content: &[u8],
    format: PointFormat,
    options: &ReadOptions,
) -> Result<PointCloud, ParseError> {
    if content.is_empty() {
        return Err(ParseError::whole_file("the file is empty"));
    }
    match format {
        PointFormat::Ply => parse_ply(content, options),
        PointFormat::Text => parse_text(content, options),
        PointFormat::Obj => parse_obj(content, options),
    }
}

/// Parses a PLY file's bytes (ASCII, binary little or big endian).
pub fn parse_ply(content: &[u8], options: &ReadOptions) -> Result<PointCloud, ParseError> {
    ply::parse(content, options)
}

/// Parses an XYZ/PTS/ASC text cloud's bytes.
pub fn parse_text(content: &[u8], options: &ReadOptions) -> Result<PointCloud, ParseError> {
    text::parse(content, options)
}

/// Parses the `v` lines of an OBJ file's bytes.
pub fn parse_obj(content: &[u8], options: &ReadOptions) -> Result<PointCloud, ParseError> {
    obj::parse(content, options)
}

/// The error for a cloud larger than [`ReadOptions::max_points`].
fn too_many_points(location: Location, limit: usize) -> ParseError {
    ParseError::new(
        location,
        format!("more than {limit} points, the configured limit (max_points)"),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_by_extension_and_magic() {
        let p = Path::new("scan.XYZ");
        assert_eq!(PointFormat::detect(p, b"1 2 3\n"), PointFormat::Text);
        assert_eq!(
            PointFormat::detect(p, b"ply\nformat ascii 1.0\n"),
            PointFormat::Ply
        );
        assert_eq!(
            PointFormat::detect(Path::new("a.obj"), b"v 1 2 3"),
            PointFormat::Obj
        );
        assert_eq!(
            PointFormat::detect(Path::new("noext"), b"1 2 3"),
            PointFormat::Text
        );
        assert_eq!(
            MeshFormat::from_path(Path::new("m.Stl")),
            Some(MeshFormat::Stl)
        );
        assert_eq!(MeshFormat::from_path(Path::new("m.xyz")), None);
    }

    #[test]
    fn empty_content_is_an_error_in_every_format() {
        for format in [PointFormat::Ply, PointFormat::Text, PointFormat::Obj] {
            let e = parse_points(b"", format, &ReadOptions::default()).unwrap_err();
            assert!(e.to_string().contains("empty"), "{e}");
        }
    }

    #[test]
    fn f32_exactness() {
        let mut c = PointCloud {
            positions: vec![[0.5, 1.0, -2.25]],
            ..Default::default()
        };
        assert!(c.is_f32_exact());
        c.positions.push([5e6 + 0.001, 0.0, 0.0]);
        assert!(!c.is_f32_exact());
    }
}
