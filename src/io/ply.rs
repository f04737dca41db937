//! PLY reader: ASCII, binary little endian and binary big endian; the `vertex` element's `x y z`
//! as any scalar type, `nx ny nz` (or `normal_x ...`) and `red green blue [alpha]` when present;
//! every other property and element skipped, list properties included.
//!
//! Why our own reader and not a PLY crate (the project prefers maintained crates for what is not
//! our field): the maintained one, `ply-rs-bw` 4.0.1, needs Rust 1.87 while we promise 1.85, so
//! it is out for now. Speed would not have decided it: on `igea_1M_sampled.ply` (1M points with
//! normals, 24 MB) it took 36–65 ms on our 2-core machine, and this reader 36–53 ms including the
//! file read, most of which is the kernel mapping fresh pages for the file and the output. What we
//! need of PLY is small and stable (a header, fixed-size records, length-prefixed lists), and
//! owning it lets us guarantee, test and fuzz the limits the project requires:
//!
//! - no allocation from a header count that the file cannot back: in binary, an element of `n`
//!   records of at least `s` bytes must fit in the bytes left (`n × s`), checked before anything
//!   is reserved, so 10^12 claimed vertices fail at once with the index of the first missing
//!   record; in ASCII the reservation is capped at what the bytes can hold (two per property and
//!   record), and a short body fails at the exact line where it ends;
//! - loops are bounded by the file's size: an element without properties is skipped without
//!   iterating, and every record with properties consumes at least one byte;
//! - the reader stops after the `vertex` element: faces and later elements are not needed for a
//!   point cloud, so they are neither parsed nor validated.

use super::error::{Location, ParseError};
use super::lines::{Lines, parse_f64, show, whitespace_tokens};
use super::{PointCloud, ReadOptions, too_many_points};

/// The scalar types of PLY, under both their old and their sized names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn from_name(name: &str) -> Option<Scalar> {
        Some(match name {
            "char" | "int8" => Scalar::I8,
            "uchar" | "uint8" => Scalar::U8,
            "short" | "int16" => Scalar::I16,
            "ushort" | "uint16" => Scalar::U16,
            "int" | "int32" => Scalar::I32,
            "uint" | "uint32" => Scalar::U32,
            "float" | "float32" => Scalar::F32,
            "double" | "float64" => Scalar::F64,
            _ => return None,
        })
    }

    fn size(self) -> usize {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::F64 => 8,
        }
    }

    fn is_integer(self) -> bool {
        !matches!(self, Scalar::F32 | Scalar::F64)
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Scalar(Scalar),
    List { count: Scalar, item: Scalar },
}

#[derive(Debug, Clone)]
struct Property {
    name: String,
    kind: Kind,
}

#[derive(Debug, Clone)]
struct Element {
    name: String,
    count: u64,
    properties: Vec<Property>,
    /// 1-based header line of the `element` statement, for messages about the header's claims.
    header_line: usize,
}

impl Element {
    /// Bytes of one binary record if it has no list, else `None`.
    fn fixed_size(&self) -> Option<usize> {
        self.properties
            .iter()
            .try_fold(0usize, |sum, p| match p.kind {
                Kind::Scalar(s) => Some(sum + s.size()),
                Kind::List { .. } => None,
            })
    }

    /// The fewest bytes a binary record can take (every list empty).
    fn min_size(&self) -> usize {
        self.properties
            .iter()
            .map(|p| match p.kind {
                Kind::Scalar(s) => s.size(),
                Kind::List { count, .. } => count.size(),
            })
            .sum()
    }

    fn record(&self, index: u64) -> Location {
        Location::Record {
            element: self.name.clone(),
            index,
            line: None,
            offset: None,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Encoding {
    Ascii,
    Binary { big_endian: bool },
}

struct Header {
    encoding: Encoding,
    elements: Vec<Element>,
    /// Byte offset of the first byte after `end_header`'s line.
    body: usize,
    /// 1-based line number of the body's first line (ASCII messages).
    body_line: usize,
}

/// Whether `content` starts with the PLY magic line.
pub(super) fn has_magic(content: &[u8]) -> bool {
    content.starts_with(b"ply\n") || content.starts_with(b"ply\r\n")
}

fn parse_header(content: &[u8]) -> Result<Header, ParseError> {
    if !has_magic(content) {
        return Err(ParseError::at_line(
            1,
            "not a PLY file: the first line is not `ply`",
        ));
    }
    let mut encoding = None;
    let mut elements: Vec<Element> = Vec::new();
    let mut offset = 0;
    let mut number = 0;
    loop {
        let rest = &content[offset..];
        if rest.is_empty() {
            return Err(ParseError::whole_file(
                "the PLY header has no `end_header` line",
            ));
        }
        let end = rest.iter().position(|&b| b == b'\n');
        let line = &rest[..end.unwrap_or(rest.len())];
        offset += end.map_or(rest.len(), |e| e + 1);
        number += 1;
        let err = |message: String| ParseError::at_line(number, message);
        let text = std::str::from_utf8(line)
            .map_err(|_| err("the PLY header contains a byte that is not text".into()))?;
        let mut words = text.split_ascii_whitespace();
        match words.next() {
            None | Some("comment") | Some("obj_info") => {}
            Some("ply") if number == 1 => {}
            Some("format") => {
                encoding = Some(match words.next() {
                    Some("ascii") => Encoding::Ascii,
                    Some("binary_little_endian") => Encoding::Binary { big_endian: false },
                    Some("binary_big_endian") => Encoding::Binary { big_endian: true },
                    other => {
                        return Err(err(format!(
                            "unknown PLY format {}",
                            show(other.unwrap_or("").as_bytes())
                        )));
                    }
                });
            }
            Some("element") => {
                let (Some(name), Some(count)) = (words.next(), words.next()) else {
                    return Err(err("expected `element NAME COUNT`".into()));
                };
                let count = count.parse::<u64>().map_err(|_| {
                    err(format!(
                        "element `{name}`: the count {} is not a non-negative integer",
                        show(count.as_bytes())
                    ))
                })?;
                elements.push(Element {
                    name: name.to_string(),
                    count,
                    properties: Vec::new(),
                    header_line: number,
                });
            }
            Some("property") => {
                let Some(element) = elements.last_mut() else {
                    return Err(err("a `property` line before any `element` line".into()));
                };
                let scalar = |word: Option<&str>| {
                    let word = word.unwrap_or("");
                    Scalar::from_name(word).ok_or_else(|| {
                        err(format!("unknown property type {}", show(word.as_bytes())))
                    })
                };
                let first = words.next();
                let kind = if first == Some("list") {
                    let count = scalar(words.next())?;
                    let item = scalar(words.next())?;
                    if !count.is_integer() {
                        return Err(err("a list's count type must be an integer type".into()));
                    }
                    Kind::List { count, item }
                } else {
                    Kind::Scalar(scalar(first)?)
                };
                let name = words
                    .next()
                    .ok_or_else(|| err("the property has no name".into()))?;
                element.properties.push(Property {
                    name: name.to_string(),
                    kind,
                });
            }
            Some("end_header") => break,
            Some(other) => {
                return Err(err(format!(
                    "unknown PLY header keyword {}",
                    show(other.as_bytes())
                )));
            }
        }
    }
    let encoding =
        encoding.ok_or_else(|| ParseError::whole_file("the PLY header has no `format` line"))?;
    Ok(Header {
        encoding,
        elements,
        body: offset,
        body_line: number + 1,
    })
}

/// Slots of the values the reader keeps from a vertex record.
const X: usize = 0;
const NX: usize = 3;
const RED: usize = 6;
const ALPHA: usize = 9;
const SLOTS: usize = 10;

/// Which vertex properties fill which slot, and what comes out.
struct VertexLayout {
    /// `(slot, property index)` for every property the reader keeps.
    wanted: Vec<(usize, usize)>,
    has_normals: bool,
    has_colors: bool,
    /// The colour channels' types, to scale floats in [0, 1] and 16-bit channels.
    color_types: [Scalar; 4],
}

fn vertex_layout(element: &Element) -> Result<VertexLayout, ParseError> {
    let find = |names: &[&str]| -> Result<Option<(usize, Scalar)>, ParseError> {
        match element
            .properties
            .iter()
            .enumerate()
            .find(|(_, p)| names.contains(&p.name.as_str()))
        {
            None => Ok(None),
            Some((i, p)) => match p.kind {
                Kind::Scalar(s) => Ok(Some((i, s))),
                Kind::List { .. } => Err(ParseError::at_line(
                    element.header_line,
                    format!("vertex property `{}` is a list, not a number", p.name),
                )),
            },
        }
    };
    let mut wanted = Vec::with_capacity(SLOTS);
    for (axis, name) in ["x", "y", "z"].into_iter().enumerate() {
        let (i, _) = find(&[name])?.ok_or_else(|| {
            ParseError::at_line(
                element.header_line,
                format!("the vertex element has no property `{name}`"),
            )
        })?;
        wanted.push((X + axis, i));
    }
    let normal = [
        find(&["nx", "normal_x"])?,
        find(&["ny", "normal_y"])?,
        find(&["nz", "normal_z"])?,
    ];
    let has_normals = normal.iter().all(Option::is_some);
    if has_normals {
        wanted.extend(
            normal
                .iter()
                .flatten()
                .enumerate()
                .map(|(a, &(i, _))| (NX + a, i)),
        );
    }
    let color = [
        find(&["red", "diffuse_red"])?,
        find(&["green", "diffuse_green"])?,
        find(&["blue", "diffuse_blue"])?,
        find(&["alpha", "diffuse_alpha"])?,
    ];
    let has_colors = color[..3].iter().all(Option::is_some);
    let mut color_types = [Scalar::U8; 4];
    if has_colors {
        for (c, found) in color.iter().enumerate() {
            if let Some((i, t)) = *found {
                wanted.push((RED + c, i));
                color_types[c] = t;
            }
        }
    }
    Ok(VertexLayout {
        wanted,
        has_normals,
        has_colors,
        color_types,
    })
}

/// Colour channel value to 8 bits: floats are taken as [0, 1], 16-bit channels are scaled, and
/// other integers are clamped.
fn color_channel(value: f64, ty: Scalar) -> u8 {
    let v = match ty {
        Scalar::F32 | Scalar::F64 => value * 255.0,
        Scalar::U16 => value / 257.0,
        _ => value,
    };
    // NaN becomes 0 under `as`; the clamp keeps the rest in range.
    v.round().clamp(0.0, 255.0) as u8
}

/// The cloud being filled, with the layout that says what each record gives.
struct Builder {
    cloud: PointCloud,
    layout: VertexLayout,
}

impl Builder {
    fn new(layout: VertexLayout, count: usize) -> Self {
        // `count` is bounded by the file's size (checked by the callers), so reserving is safe.
        let cloud = PointCloud {
            positions: Vec::with_capacity(count),
            normals: layout.has_normals.then(|| Vec::with_capacity(count)),
            colors: layout.has_colors.then(|| Vec::with_capacity(count)),
        };
        Builder { cloud, layout }
    }

    #[inline]
    fn push(&mut self, v: &[f64; SLOTS]) {
        self.cloud.positions.push([v[X], v[X + 1], v[X + 2]]);
        if let Some(normals) = &mut self.cloud.normals {
            normals.push([v[NX] as f32, v[NX + 1] as f32, v[NX + 2] as f32]);
        }
        if let Some(colors) = &mut self.cloud.colors {
            let t = &self.layout.color_types;
            colors.push([
                color_channel(v[RED], t[0]),
                color_channel(v[RED + 1], t[1]),
                color_channel(v[RED + 2], t[2]),
                color_channel(v[ALPHA], t[3]),
            ]);
        }
    }
}

pub(super) fn parse(content: &[u8], options: &ReadOptions) -> Result<PointCloud, ParseError> {
    let header = parse_header(content)?;
    let Some(vertex) = header.elements.iter().position(|e| e.name == "vertex") else {
        return Err(ParseError::whole_file(
            "the PLY header declares no `vertex` element",
        ));
    };
    let element = &header.elements[vertex];
    let layout = vertex_layout(element)?;
    if let Some(limit) = options.max_points {
        if element.count > limit as u64 {
            return Err(too_many_points(Location::Line(element.header_line), limit));
        }
    }
    match header.encoding {
        Encoding::Binary { big_endian } => {
            let mut at = header.body;
            for skipped in &header.elements[..vertex] {
                at = skip_binary(content, at, skipped, big_endian)?;
            }
            read_binary_vertices(content, at, element, layout, big_endian)
        }
        Encoding::Ascii => {
            let body = &content[header.body..];
            let mut lines = Lines::new(body, header.body_line);
            for skipped in &header.elements[..vertex] {
                skip_ascii(&mut lines, skipped)?;
            }
            read_ascii_vertices(&mut lines, body.len(), element, layout)
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Binary

/// One scalar at `at` in `bytes`. The callers have checked that the bytes are there.
#[inline(always)]
fn scalar(bytes: &[u8], at: usize, ty: Scalar, big_endian: bool) -> f64 {
    macro_rules! decode {
        ($t:ty, $n:literal) => {{
            let mut raw = [0u8; $n];
            raw.copy_from_slice(&bytes[at..at + $n]);
            (if big_endian {
                <$t>::from_be_bytes(raw)
            } else {
                <$t>::from_le_bytes(raw)
            }) as f64
        }};
    }
    match ty {
        Scalar::I8 => decode!(i8, 1),
        Scalar::U8 => decode!(u8, 1),
        Scalar::I16 => decode!(i16, 2),
        Scalar::U16 => decode!(u16, 2),
        Scalar::I32 => decode!(i32, 4),
        Scalar::U32 => decode!(u32, 4),
        Scalar::F32 => decode!(f32, 4),
        Scalar::F64 => decode!(f64, 8),
    }
}

/// Fails unless `count` records of at least `min_size` bytes fit in the bytes from `at`.
fn check_fits(
    content: &[u8],
    at: usize,
    element: &Element,
    min_size: usize,
) -> Result<(), ParseError> {
    let available = (content.len() - at) as u64;
    let needed = element.count.checked_mul(min_size as u64);
    if needed.is_some_and(|n| n <= available) {
        return Ok(());
    }
    let fixed = element.fixed_size() == Some(min_size);
    let message = format!(
        "the file ends inside this record: the header declares {} `{}` records of {}{} bytes, \
         but only {} bytes remain",
        element.count,
        element.name,
        if fixed { "" } else { "at least " },
        min_size,
        available
    );
    // With fixed-size records the first incomplete one is known exactly.
    let index = available / min_size as u64;
    Err(ParseError::new(
        Location::Record {
            element: element.name.clone(),
            index,
            line: None,
            offset: fixed.then_some(at as u64 + index * min_size as u64),
        },
        message,
    ))
}

/// The byte length of the binary record at `at`, walking its lists; an error names the record.
fn binary_record_len(
    content: &[u8],
    at: usize,
    element: &Element,
    index: u64,
    big_endian: bool,
    offsets: &mut Vec<usize>,
) -> Result<usize, ParseError> {
    let fail = |message: &str| {
        let mut location = element.record(index);
        if let Location::Record { offset, .. } = &mut location {
            *offset = Some(at as u64);
        }
        ParseError::new(location, message)
    };
    let available = content.len() - at;
    offsets.clear();
    let mut len = 0usize;
    for property in &element.properties {
        offsets.push(len);
        let size = match property.kind {
            Kind::Scalar(s) => s.size(),
            Kind::List { count, item } => {
                if len + count.size() > available {
                    return Err(fail("the file ends inside this record"));
                }
                let n = scalar(content, at + len, count, big_endian);
                if n < 0.0 {
                    return Err(fail(&format!(
                        "list `{}` has a negative length ({n})",
                        property.name
                    )));
                }
                // `n` is an integer below 2^32: the product cannot overflow a u64.
                let bytes = n as u64 * item.size() as u64;
                usize::try_from(bytes)
                    .ok()
                    .and_then(|b| b.checked_add(count.size()))
                    .ok_or_else(|| fail("the file ends inside this record"))?
            }
        };
        len = len
            .checked_add(size)
            .filter(|&l| l <= available)
            .ok_or_else(|| fail("the file ends inside this record"))?;
    }
    Ok(len)
}

/// Skips a binary element that precedes the vertices; returns the offset after it.
fn skip_binary(
    content: &[u8],
    at: usize,
    element: &Element,
    big_endian: bool,
) -> Result<usize, ParseError> {
    let min = element.min_size();
    check_fits(content, at, element, min)?;
    if let Some(size) = element.fixed_size() {
        // `check_fits` proved count × size ≤ the bytes left: no overflow.
        return Ok(at + element.count as usize * size);
    }
    let mut at = at;
    let mut offsets = Vec::new();
    for index in 0..element.count {
        at += binary_record_len(content, at, element, index, big_endian, &mut offsets)?;
    }
    Ok(at)
}

fn read_binary_vertices(
    content: &[u8],
    at: usize,
    element: &Element,
    layout: VertexLayout,
    big_endian: bool,
) -> Result<PointCloud, ParseError> {
    let types: Vec<Scalar> = element
        .properties
        .iter()
        .map(|p| match p.kind {
            Kind::Scalar(s) => s,
            Kind::List { count, .. } => count, // never wanted: vertex_layout refuses lists
        })
        .collect();
    check_fits(content, at, element, element.min_size())?;
    let count = element.count as usize; // bounded by the file size, see check_fits
    let mut builder = Builder::new(layout, count);
    let mut values = [0.0f64; SLOTS];
    values[ALPHA] = 255.0;
    if let Some(size) = element.fixed_size() {
        let mut offsets = Vec::with_capacity(element.properties.len());
        let mut sum = 0;
        for t in &types {
            offsets.push(sum);
            sum += t.size();
        }
        let wanted: Vec<(usize, usize, Scalar)> = builder
            .layout
            .wanted
            .iter()
            .map(|&(slot, p)| (slot, offsets[p], types[p]))
            .collect();
        let body = &content[at..at + count * size];
        if size == 0 {
            // A vertex element whose properties take no bytes cannot exist (x y z are required).
            return Ok(builder.cloud);
        }
        // The common layout (float coordinates and normals, no colours) is most of the files we
        // see: read it column by column, without the per-value type dispatch of the general loop
        // below, which gives the same values. This halves the time of a 1M-point file.
        let mut offset = [0usize; NX + 3];
        for &(slot, off, _) in &wanted {
            if slot < offset.len() {
                offset[slot] = off;
            }
        }
        let all_f32 = wanted
            .iter()
            .all(|&(slot, _, t)| slot < NX + 3 && t == Scalar::F32);
        if all_f32 {
            let f = |r: &[u8], o: usize| {
                let raw = [r[o], r[o + 1], r[o + 2], r[o + 3]];
                (if big_endian {
                    f32::from_be_bytes(raw)
                } else {
                    f32::from_le_bytes(raw)
                }) as f64
            };
            let records = body.chunks_exact(size);
            let [ox, oy, oz, onx, ony, onz] = offset;
            builder
                .cloud
                .positions
                .extend(records.clone().map(|r| [f(r, ox), f(r, oy), f(r, oz)]));
            if let Some(normals) = &mut builder.cloud.normals {
                normals.extend(
                    records.map(|r| [f(r, onx) as f32, f(r, ony) as f32, f(r, onz) as f32]),
                );
            }
        } else {
            for record in body.chunks_exact(size) {
                for &(slot, off, t) in &wanted {
                    values[slot] = scalar(record, off, t, big_endian);
                }
                builder.push(&values);
            }
        }
        return Ok(builder.cloud);
    }
    let mut at = at;
    let mut offsets = Vec::with_capacity(element.properties.len());
    for index in 0..element.count {
        let len = binary_record_len(content, at, element, index, big_endian, &mut offsets)?;
        for &(slot, p) in &builder.layout.wanted {
            values[slot] = scalar(content, at + offsets[p], types[p], big_endian);
        }
        builder.push(&values);
        at += len;
    }
    Ok(builder.cloud)
}

// ---------------------------------------------------------------------------------------------
// ASCII: one record per line (blank lines tolerated), tokens separated by whitespace.

/// How many records to reserve for: the header's count, capped by what `available` bytes can
/// hold (an ASCII record takes at least two bytes per property: a digit and a separator). Not an
/// error when exceeded: parsing then stops at the exact line where the file runs out.
fn ascii_capacity(element: &Element, available: usize) -> usize {
    let min = 2 * element.properties.len().max(1) as u64;
    element.count.min((available as u64 + 1) / min) as usize
}

/// The next non-blank line, or an error saying the element was cut short.
fn next_record<'a>(
    lines: &mut Lines<'a>,
    element: &Element,
    index: u64,
) -> Result<(usize, &'a [u8]), ParseError> {
    for (number, line) in lines.by_ref() {
        if !line.trim_ascii().is_empty() {
            return Ok((number, line));
        }
    }
    Err(ParseError::new(
        Location::Record {
            element: element.name.clone(),
            index,
            line: Some(lines.next_number()),
            offset: None,
        },
        format!(
            "the file ends after {index} of the {} `{}` records the header declares",
            element.count, element.name
        ),
    ))
}

fn skip_ascii(lines: &mut Lines, element: &Element) -> Result<(), ParseError> {
    if element.properties.is_empty() {
        return Ok(()); // such records hold no tokens: nothing to skip
    }
    for index in 0..element.count {
        next_record(lines, element, index)?;
    }
    Ok(())
}

fn read_ascii_vertices(
    lines: &mut Lines,
    available: usize,
    element: &Element,
    layout: VertexLayout,
) -> Result<PointCloud, ParseError> {
    let count = ascii_capacity(element, available);
    // Each slot of a property, so one pass over the tokens fills the values.
    let mut slot_of = vec![None; element.properties.len()];
    for &(slot, p) in &layout.wanted {
        slot_of[p] = Some(slot);
    }
    let mut builder = Builder::new(layout, count);
    let mut values = [0.0f64; SLOTS];
    values[ALPHA] = 255.0;
    for index in 0..element.count {
        let (number, line) = next_record(lines, element, index)?;
        let fail = |message: String| {
            ParseError::new(
                Location::Record {
                    element: element.name.clone(),
                    index,
                    line: Some(number),
                    offset: None,
                },
                message,
            )
        };
        let mut tokens = whitespace_tokens(line);
        let mut number_token = |what: &str| -> Result<f64, ParseError> {
            let token = tokens
                .next()
                .ok_or_else(|| fail(format!("the line ends before {what}")))?;
            parse_f64(token)
                .ok_or_else(|| fail(format!("{what}: expected a number, found {}", show(token))))
        };
        for (property, slot) in element.properties.iter().zip(&slot_of) {
            match property.kind {
                Kind::Scalar(_) => {
                    let v = number_token(&format!("property `{}`", property.name))?;
                    if let Some(slot) = slot {
                        values[*slot] = v;
                    }
                }
                Kind::List { .. } => {
                    let what = format!("the length of list `{}`", property.name);
                    let n = number_token(&what)?;
                    if !(n >= 0.0 && n.fract() == 0.0) {
                        return Err(fail(format!("{what} is not a non-negative integer ({n})")));
                    }
                    // Bounded by the tokens on this line: each item needs one.
                    for _ in 0..(n as u64).min(line.len() as u64 + 1) {
                        number_token(&format!("an item of list `{}`", property.name))?;
                    }
                }
            }
        }
        if let Some(extra) = tokens.next() {
            return Err(fail(format!(
                "more values than the header's {} properties (first extra {})",
                element.properties.len(),
                show(extra)
            )));
        }
        builder.push(&values);
    }
    Ok(builder.cloud)
}

#[cfg(test)]
mod tests;
