//! Mesh writers: PLY (binary little endian or ASCII), OBJ, OFF and binary STL.
//!
//! The vertices written are the cloud's points, all of them, in input order (so the triangles'
//! indices and any per-point status stay valid), with the normals and colours the input had.
//! Coordinates are written as 32-bit floats when that is exact for every point, and as doubles
//! (PLY) or round-trip decimals (text) otherwise, so a double-precision input loses nothing.

use super::atomic::AtomicFile;
use super::error::{IoError, IoErrorKind};
use super::{MeshFormat, PointCloud, WriteOptions};
use std::io::{self, Write};
use std::path::Path;

/// Bytes gathered before each `write_all`, so per-vertex writes are memory copies.
const CHUNK: usize = 1 << 16;

/// Writes the mesh to `path` atomically: the file appears whole or not at all.
pub fn write_mesh(
    path: &Path,
    format: MeshFormat,
    cloud: &PointCloud,
    triangles: &[[u32; 3]],
    options: &WriteOptions,
) -> Result<(), IoError> {
    check_mesh(cloud, triangles).map_err(|message| IoError {
        path: path.to_path_buf(),
        kind: IoErrorKind::InvalidMesh(message),
    })?;
    let os = |e| IoError::os(path, e);
    let mut file = AtomicFile::create(path).map_err(os)?;
    encode_mesh(&mut file, format, cloud, triangles, options).map_err(os)?;
    file.commit().map_err(os)
}

/// Encodes the mesh into any writer (not atomic: see [`write_mesh`] for files). An inconsistent
/// mesh is an `InvalidInput` error before anything is written.
pub fn encode_mesh<W: Write>(
    out: &mut W,
    format: MeshFormat,
    cloud: &PointCloud,
    triangles: &[[u32; 3]],
    options: &WriteOptions,
) -> io::Result<()> {
    check_mesh(cloud, triangles).map_err(|m| io::Error::new(io::ErrorKind::InvalidInput, m))?;
    match format {
        MeshFormat::Ply if options.ascii => ply_ascii(out, cloud, triangles),
        MeshFormat::Ply => ply_binary(out, cloud, triangles),
        MeshFormat::Obj => obj(out, cloud, triangles),
        MeshFormat::Off => off(out, cloud, triangles),
        MeshFormat::Stl => stl(out, cloud, triangles),
    }?;
    out.flush()
}

/// Every triangle indexes an existing vertex, the attribute arrays match the points, and PLY's
/// `int` indices can hold every vertex.
fn check_mesh(cloud: &PointCloud, triangles: &[[u32; 3]]) -> Result<(), String> {
    let n = cloud.positions.len();
    if n > i32::MAX as usize {
        return Err(format!(
            "{n} vertices: more than 32-bit indices can address"
        ));
    }
    if let Some(normals) = &cloud.normals {
        if normals.len() != n {
            return Err(format!("{} normals for {n} points", normals.len()));
        }
    }
    if let Some(colors) = &cloud.colors {
        if colors.len() != n {
            return Err(format!("{} colours for {n} points", colors.len()));
        }
    }
    if let Some((t, tri)) = triangles
        .iter()
        .enumerate()
        .find(|(_, tri)| tri.iter().any(|&v| v as usize >= n))
    {
        return Err(format!(
            "triangle {t} {tri:?} indexes past the {n} vertices"
        ));
    }
    Ok(())
}

fn has_alpha(cloud: &PointCloud) -> bool {
    cloud
        .colors
        .as_ref()
        .is_some_and(|c| c.iter().any(|rgba| rgba[3] != 255))
}

fn ply_header(
    out: &mut impl Write,
    encoding: &str,
    cloud: &PointCloud,
    double: bool,
    triangles: usize,
) -> io::Result<()> {
    let ty = if double { "double" } else { "float" };
    write!(
        out,
        "ply\nformat {encoding} 1.0\ncomment written by lot {}\nelement vertex {}\n\
         property {ty} x\nproperty {ty} y\nproperty {ty} z\n",
        env!("CARGO_PKG_VERSION"),
        cloud.len()
    )?;
    if cloud.normals.is_some() {
        out.write_all(b"property float nx\nproperty float ny\nproperty float nz\n")?;
    }
    if cloud.colors.is_some() {
        out.write_all(b"property uchar red\nproperty uchar green\nproperty uchar blue\n")?;
        if has_alpha(cloud) {
            out.write_all(b"property uchar alpha\n")?;
        }
    }
    write!(
        out,
        "element face {triangles}\nproperty list uchar int vertex_indices\nend_header\n"
    )
}

fn ply_binary(out: &mut impl Write, cloud: &PointCloud, triangles: &[[u32; 3]]) -> io::Result<()> {
    let double = !cloud.is_f32_exact();
    let alpha = has_alpha(cloud);
    ply_header(out, "binary_little_endian", cloud, double, triangles.len())?;
    let mut buf = Vec::with_capacity(CHUNK + 64);
    for (i, p) in cloud.positions.iter().enumerate() {
        for &c in p {
            if double {
                buf.extend_from_slice(&c.to_le_bytes());
            } else {
                buf.extend_from_slice(&(c as f32).to_le_bytes());
            }
        }
        if let Some(normals) = &cloud.normals {
            for c in normals[i] {
                buf.extend_from_slice(&c.to_le_bytes());
            }
        }
        if let Some(colors) = &cloud.colors {
            buf.extend_from_slice(&colors[i][..if alpha { 4 } else { 3 }]);
        }
        if buf.len() >= CHUNK {
            out.write_all(&buf)?;
            buf.clear();
        }
    }
    for tri in triangles {
        buf.push(3);
        for &v in tri {
            buf.extend_from_slice(&(v as i32).to_le_bytes());
        }
        if buf.len() >= CHUNK {
            out.write_all(&buf)?;
            buf.clear();
        }
    }
    out.write_all(&buf)
}

/// Writes a coordinate as the shortest decimal that reads back to the same value (as f32 when the
/// cloud is f32-exact, so `0.1f32` prints as `0.1`, not `0.10000000149011612`).
fn coordinate(out: &mut impl Write, c: f64, as_f32: bool) -> io::Result<()> {
    if as_f32 {
        write!(out, "{:?}", c as f32)
    } else {
        write!(out, "{c:?}")
    }
}

fn point(out: &mut impl Write, p: &[f64; 3], as_f32: bool) -> io::Result<()> {
    coordinate(out, p[0], as_f32)?;
    out.write_all(b" ")?;
    coordinate(out, p[1], as_f32)?;
    out.write_all(b" ")?;
    coordinate(out, p[2], as_f32)
}

fn ply_ascii(out: &mut impl Write, cloud: &PointCloud, triangles: &[[u32; 3]]) -> io::Result<()> {
    let as_f32 = cloud.is_f32_exact();
    let alpha = has_alpha(cloud);
    ply_header(out, "ascii", cloud, !as_f32, triangles.len())?;
    for (i, p) in cloud.positions.iter().enumerate() {
        point(out, p, as_f32)?;
        if let Some(normals) = &cloud.normals {
            let [x, y, z] = normals[i];
            write!(out, " {x:?} {y:?} {z:?}")?;
        }
        if let Some(colors) = &cloud.colors {
            let [r, g, b, a] = colors[i];
            write!(out, " {r} {g} {b}")?;
            if alpha {
                write!(out, " {a}")?;
            }
        }
        out.write_all(b"\n")?;
    }
    for [a, b, c] in triangles {
        writeln!(out, "3 {a} {b} {c}")?;
    }
    Ok(())
}

fn obj(out: &mut impl Write, cloud: &PointCloud, triangles: &[[u32; 3]]) -> io::Result<()> {
    let as_f32 = cloud.is_f32_exact();
    writeln!(out, "# written by lot {}", env!("CARGO_PKG_VERSION"))?;
    for p in &cloud.positions {
        out.write_all(b"v ")?;
        point(out, p, as_f32)?;
        out.write_all(b"\n")?;
    }
    if let Some(normals) = &cloud.normals {
        for [x, y, z] in normals {
            writeln!(out, "vn {x:?} {y:?} {z:?}")?;
        }
    }
    // OBJ indices are 1-based; with normals each corner names its vertex's normal too.
    let with_normals = cloud.normals.is_some();
    for tri in triangles {
        let [a, b, c] = tri.map(|v| v as u64 + 1);
        if with_normals {
            writeln!(out, "f {a}//{a} {b}//{b} {c}//{c}")?;
        } else {
            writeln!(out, "f {a} {b} {c}")?;
        }
    }
    Ok(())
}

fn off(out: &mut impl Write, cloud: &PointCloud, triangles: &[[u32; 3]]) -> io::Result<()> {
    let as_f32 = cloud.is_f32_exact();
    writeln!(out, "OFF\n{} {} 0", cloud.len(), triangles.len())?;
    for p in &cloud.positions {
        point(out, p, as_f32)?;
        out.write_all(b"\n")?;
    }
    for [a, b, c] in triangles {
        writeln!(out, "3 {a} {b} {c}")?;
    }
    Ok(())
}

/// Binary STL: an 80-byte header (not starting with `solid`, which would make readers take it
/// for ASCII STL), the triangle count, then 50 bytes per triangle with its unit normal.
fn stl(out: &mut impl Write, cloud: &PointCloud, triangles: &[[u32; 3]]) -> io::Result<()> {
    let count = u32::try_from(triangles.len()).map_err(|_| {
        io::Error::new(
            io::ErrorKind::InvalidInput,
            "binary STL holds at most 2^32 - 1 triangles",
        )
    })?;
    let mut header = [b' '; 80];
    let text = format!("binary STL written by lot {}", env!("CARGO_PKG_VERSION"));
    header[..text.len()].copy_from_slice(text.as_bytes());
    out.write_all(&header)?;
    out.write_all(&count.to_le_bytes())?;
    let mut buf = Vec::with_capacity(CHUNK + 64);
    for tri in triangles {
        let [a, b, c] = tri.map(|v| cloud.positions[v as usize]);
        let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let v = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
        let n = [
            u[1] * v[2] - u[2] * v[1],
            u[2] * v[0] - u[0] * v[2],
            u[0] * v[1] - u[1] * v[0],
        ];
        let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        let n = if len > 0.0 {
            n.map(|x| x / len)
        } else {
            [0.0; 3]
        };
        for x in n.iter().chain(&a).chain(&b).chain(&c) {
            buf.extend_from_slice(&(*x as f32).to_le_bytes());
        }
        buf.extend_from_slice(&[0, 0]);
        if buf.len() >= CHUNK {
            out.write_all(&buf)?;
            buf.clear();
        }
    }
    out.write_all(&buf)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::{ReadOptions, parse_ply};

    fn cloud() -> PointCloud {
        PointCloud {
            positions: vec![
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [0.0, 1.0, 0.0],
                [0.1, 0.2, 0.5],
            ],
            normals: Some(vec![[0.0, 0.0, 1.0]; 4]),
            colors: Some(vec![
                [10, 20, 30, 255],
                [1, 2, 3, 255],
                [4, 5, 6, 255],
                [7, 8, 9, 255],
            ]),
        }
    }

    const TRIS: [[u32; 3]; 2] = [[0, 1, 2], [1, 3, 2]];

    fn encode(format: MeshFormat, cloud: &PointCloud, ascii: bool) -> Vec<u8> {
        let mut out = Vec::new();
        encode_mesh(&mut out, format, cloud, &TRIS, &WriteOptions { ascii }).unwrap();
        out
    }

    /// The face element as the reader sees it would need a face reader; read it back here from
    /// the binary layout we wrote, which is also what the CLI tests check.
    fn faces_of_binary_ply(bytes: &[u8], vertex_bytes: usize, n: usize) -> Vec<[u32; 3]> {
        let end = bytes
            .windows(11)
            .position(|w| w == b"end_header\n")
            .unwrap()
            + 11;
        let faces = &bytes[end + vertex_bytes * n..];
        faces
            .chunks_exact(13)
            .map(|r| {
                assert_eq!(r[0], 3);
                let i = |o: usize| i32::from_le_bytes(r[o..o + 4].try_into().unwrap()) as u32;
                [i(1), i(5), i(9)]
            })
            .collect()
    }

    #[test]
    fn binary_ply_round_trips_points_normals_colours_and_faces() {
        let c = cloud();
        let bytes = encode(MeshFormat::Ply, &c, false);
        let back = parse_ply(&bytes, &ReadOptions::default()).unwrap();
        // 0.1 etc. are not f32-exact: written as double, read back exactly.
        assert_eq!(back, c);
        assert_eq!(faces_of_binary_ply(&bytes, 24 + 12 + 3, 4), TRIS.to_vec());
    }

    #[test]
    fn f32_exact_clouds_are_written_as_float() {
        let mut c = cloud();
        c.positions[3] = [0.5, 0.25, 0.125];
        c.normals = None;
        c.colors = None;
        let bytes = encode(MeshFormat::Ply, &c, false);
        assert!(bytes.windows(13).any(|w| w == b"property floa"));
        assert_eq!(faces_of_binary_ply(&bytes, 12, 4), TRIS.to_vec());
        assert_eq!(parse_ply(&bytes, &ReadOptions::default()).unwrap(), c);
    }

    #[test]
    fn ascii_ply_round_trips() {
        let mut c = cloud();
        c.colors.as_mut().unwrap()[2][3] = 128; // alpha is written only when it says something
        let bytes = encode(MeshFormat::Ply, &c, true);
        let text = String::from_utf8(bytes.clone()).unwrap();
        assert!(text.contains("property uchar alpha\n"), "{text}");
        assert!(text.ends_with("3 0 1 2\n3 1 3 2\n"), "{text}");
        assert_eq!(parse_ply(&bytes, &ReadOptions::default()).unwrap(), c);
    }

    #[test]
    fn utm_coordinates_survive_a_round_trip() {
        let c = PointCloud {
            positions: vec![[500_000.001, 5_000_000.002, 100.003]; 4],
            ..Default::default()
        };
        for ascii in [false, true] {
            let back = parse_ply(&encode(MeshFormat::Ply, &c, ascii), &ReadOptions::default());
            assert_eq!(back.unwrap(), c);
        }
        let obj = String::from_utf8(encode(MeshFormat::Obj, &c, false)).unwrap();
        assert!(obj.contains("v 500000.001 5000000.002 100.003\n"), "{obj}");
    }

    #[test]
    fn obj_and_off_text() {
        let mut c = cloud();
        c.positions[3] = [0.5, 0.25, 0.125];
        let obj = String::from_utf8(encode(MeshFormat::Obj, &c, false)).unwrap();
        assert!(obj.contains("v 0.5 0.25 0.125\n"), "{obj}");
        assert!(obj.contains("vn 0.0 0.0 1.0\n"), "{obj}");
        assert!(
            obj.ends_with("f 1//1 2//2 3//3\nf 2//2 4//4 3//3\n"),
            "{obj}"
        );
        let back = crate::io::parse_obj(obj.as_bytes(), &ReadOptions::default()).unwrap();
        assert_eq!(back.positions, c.positions);

        c.normals = None;
        let obj = String::from_utf8(encode(MeshFormat::Obj, &c, false)).unwrap();
        assert!(obj.ends_with("f 1 2 3\nf 2 4 3\n"), "{obj}");

        let off = String::from_utf8(encode(MeshFormat::Off, &c, false)).unwrap();
        assert!(off.starts_with("OFF\n4 2 0\n0.0 0.0 0.0\n"), "{off}");
        assert!(off.ends_with("3 0 1 2\n3 1 3 2\n"), "{off}");
    }

    #[test]
    fn binary_stl_layout_and_normals() {
        let c = cloud();
        let bytes = encode(MeshFormat::Stl, &c, false);
        assert_eq!(bytes.len(), 84 + 50 * 2);
        assert!(!bytes.starts_with(b"solid"));
        assert_eq!(u32::from_le_bytes(bytes[80..84].try_into().unwrap()), 2);
        let f = |o: usize| f32::from_le_bytes(bytes[o..o + 4].try_into().unwrap());
        assert_eq!([f(84), f(88), f(92)], [0.0, 0.0, 1.0]); // normal of (0,0,0) (1,0,0) (0,1,0)
        assert_eq!([f(96 + 12), f(100 + 12), f(104 + 12)], [1.0, 0.0, 0.0]); // 2nd vertex
    }

    #[test]
    fn bad_indices_are_refused_before_writing() {
        let mut out = Vec::new();
        let e = encode_mesh(
            &mut out,
            MeshFormat::Ply,
            &cloud(),
            &[[0, 1, 4]],
            &WriteOptions::default(),
        )
        .unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::InvalidInput);
        assert!(e.to_string().contains("triangle 0"), "{e}");
        assert!(out.is_empty());
    }

    #[test]
    fn write_mesh_is_atomic_on_invalid_input() {
        let dir = std::env::temp_dir().join(format!("lot-writers-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("m.ply");
        let e = write_mesh(
            &path,
            MeshFormat::Ply,
            &cloud(),
            &[[0, 1, 9]],
            &WriteOptions::default(),
        )
        .unwrap_err();
        assert!(matches!(e.kind, IoErrorKind::InvalidMesh(_)));
        assert!(e.to_string().starts_with(&path.display().to_string()));
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
        write_mesh(
            &path,
            MeshFormat::Ply,
            &cloud(),
            &TRIS,
            &WriteOptions::default(),
        )
        .unwrap();
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
        std::fs::remove_dir_all(dir).unwrap();
    }
}
