//! The errors of the file formats: where in which file, and what was wrong there.
//!
//! A parser works on bytes and knows no path, so it returns a [`ParseError`] that locates the
//! problem inside the content (a line for text, an element index and byte offset for binary).
//! The file-level functions wrap it into an [`IoError`] that adds the path, so the message a user
//! sees reads `bunny.ply: vertex 41 (byte 1020): ...` or `scan.xyz: line 12: ...`.

use std::fmt;
use std::path::{Path, PathBuf};

/// Where inside a file's content a problem was found.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Location {
    /// Nowhere in particular (the file as a whole, for example an empty file).
    File,
    /// A 1-based line of a text format or of a PLY header.
    Line(usize),
    /// Record `index` (0-based) of a PLY element, with the 1-based line (ASCII) or the byte
    /// offset of the record's start (binary) when known.
    Record {
        /// The element's name from the header (`vertex`, `face`, ...).
        element: String,
        /// 0-based index of the record within its element.
        index: u64,
        /// 1-based line of the record (ASCII PLY).
        line: Option<usize>,
        /// Byte offset of the record's start in the file (binary PLY).
        offset: Option<u64>,
    },
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Location::File => Ok(()),
            Location::Line(line) => write!(f, "line {line}"),
            Location::Record {
                element,
                index,
                line,
                offset,
            } => {
                write!(f, "{element} {index}")?;
                match (line, offset) {
                    (Some(line), _) => write!(f, " (line {line})"),
                    (None, Some(offset)) => write!(f, " (byte {offset})"),
                    (None, None) => Ok(()),
                }
            }
        }
    }
}

/// Malformed content: where, and what is wrong.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ParseError {
    /// Where the problem is.
    pub location: Location,
    /// What is wrong, as a sentence fragment without the location.
    pub message: String,
}

impl ParseError {
    pub(crate) fn new(location: Location, message: impl Into<String>) -> Self {
        ParseError {
            location,
            message: message.into(),
        }
    }

    pub(crate) fn at_line(line: usize, message: impl Into<String>) -> Self {
        Self::new(Location::Line(line), message)
    }

    pub(crate) fn whole_file(message: impl Into<String>) -> Self {
        Self::new(Location::File, message)
    }
}

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.location {
            Location::File => write!(f, "{}", self.message),
            _ => write!(f, "{}: {}", self.location, self.message),
        }
    }
}

impl std::error::Error for ParseError {}

/// What went wrong with a file.
#[derive(Debug)]
pub enum IoErrorKind {
    /// The operating system refused (not found, permission, disk full, ...).
    Os(std::io::Error),
    /// The content is malformed or exceeds a limit.
    Parse(ParseError),
    /// The mesh handed to a writer is inconsistent (a triangle indexes a missing vertex, or there
    /// are more vertices than the format can index).
    InvalidMesh(String),
}

/// An error reading or writing a file; `Display` names the file first.
#[derive(Debug)]
pub struct IoError {
    /// The file that was being read or written.
    pub path: PathBuf,
    /// What went wrong.
    pub kind: IoErrorKind,
}

impl IoError {
    pub(crate) fn os(path: &Path, error: std::io::Error) -> Self {
        IoError {
            path: path.to_path_buf(),
            kind: IoErrorKind::Os(error),
        }
    }

    pub(crate) fn parse(path: &Path, error: ParseError) -> Self {
        IoError {
            path: path.to_path_buf(),
            kind: IoErrorKind::Parse(error),
        }
    }
}

impl fmt::Display for IoError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let path = self.path.display();
        match &self.kind {
            IoErrorKind::Os(e) => write!(f, "{path}: {e}"),
            IoErrorKind::Parse(e) => write!(f, "{path}: {e}"),
            IoErrorKind::InvalidMesh(msg) => write!(f, "{path}: invalid mesh: {msg}"),
        }
    }
}

impl std::error::Error for IoError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match &self.kind {
            IoErrorKind::Os(e) => Some(e),
            IoErrorKind::Parse(e) => Some(e),
            IoErrorKind::InvalidMesh(_) => None,
        }
    }
}
