//! Tests of the PLY reader on hand-made files: every encoding and scalar type, skipped elements
//! and lists, and every way a file can be broken or hostile.

use super::*;
use std::time::{Duration, Instant};

fn read(bytes: &[u8]) -> Result<PointCloud, ParseError> {
    parse(bytes, &ReadOptions::default())
}

/// A binary PLY: `header` (without `ply`/`format`/`end_header`) and the body.
fn binary(big_endian: bool, header: &str, body: &[u8]) -> Vec<u8> {
    let format = if big_endian {
        "binary_big_endian"
    } else {
        "binary_little_endian"
    };
    let mut v = format!("ply\nformat {format} 1.0\n{header}end_header\n").into_bytes();
    v.extend_from_slice(body);
    v
}

fn f32s(values: &[f32], big_endian: bool) -> Vec<u8> {
    values
        .iter()
        .flat_map(|v| {
            if big_endian {
                v.to_be_bytes()
            } else {
                v.to_le_bytes()
            }
        })
        .collect()
}

const XYZ_FLOAT: &str = "element vertex 2\nproperty float x\nproperty float y\nproperty float z\n";

#[test]
fn binary_little_and_big_endian_floats() {
    let values = [1.0, 2.0, 3.0, -4.5, 5.25, 6.0];
    for big in [false, true] {
        let c = read(&binary(big, XYZ_FLOAT, &f32s(&values, big))).unwrap();
        assert_eq!(
            c.positions,
            vec![[1.0, 2.0, 3.0], [-4.5, 5.25, 6.0]],
            "big={big}"
        );
        assert!(c.normals.is_none() && c.colors.is_none());
    }
}

#[test]
fn double_coordinates_keep_their_precision() {
    let header = "element vertex 1\nproperty double x\nproperty double y\nproperty double z\n";
    let p = [500_000.001_f64, 5_000_000.002, 100.003];
    for big in [false, true] {
        let body: Vec<u8> = p
            .iter()
            .flat_map(|v| {
                if big {
                    v.to_be_bytes()
                } else {
                    v.to_le_bytes()
                }
            })
            .collect();
        assert_eq!(
            read(&binary(big, header, &body)).unwrap().positions,
            vec![p]
        );
    }
}

#[test]
fn every_scalar_type_reads_as_a_coordinate() {
    let header = "element vertex 1\nproperty char x\nproperty uchar y\nproperty short z\n\
                  property ushort a\nproperty int b\nproperty uint c\nproperty int8 d\n";
    let mut body = vec![0xFEu8, 200];
    body.extend_from_slice(&(-300i16).to_le_bytes());
    body.extend_from_slice(&60000u16.to_le_bytes());
    body.extend_from_slice(&(-70000i32).to_le_bytes());
    body.extend_from_slice(&4_000_000_000u32.to_le_bytes());
    body.push(1);
    assert_eq!(
        read(&binary(false, header, &body)).unwrap().positions,
        vec![[-2.0, 200.0, -300.0]]
    );
    let header = "element vertex 1\nproperty int32 z\nproperty uint16 y\nproperty float64 x\n";
    let mut body = (-7i32).to_be_bytes().to_vec();
    body.extend_from_slice(&9u16.to_be_bytes());
    body.extend_from_slice(&0.5f64.to_be_bytes());
    assert_eq!(
        read(&binary(true, header, &body)).unwrap().positions,
        vec![[0.5, 9.0, -7.0]]
    );
}

#[test]
fn normals_and_colours_are_carried_and_other_properties_skipped() {
    let header = "element vertex 2\nproperty float x\nproperty float y\nproperty float z\n\
                  property float confidence\nproperty float nx\nproperty float ny\nproperty float nz\n\
                  property uchar red\nproperty uchar green\nproperty uchar blue\n";
    let mut body = Vec::new();
    for i in 0..2 {
        let f = i as f32;
        body.extend(f32s(&[f, f + 1.0, f + 2.0, 0.9, 0.0, 0.0, 1.0], false));
        body.extend([10 + i as u8, 20, 30]);
    }
    let c = read(&binary(false, header, &body)).unwrap();
    assert_eq!(c.positions, vec![[0.0, 1.0, 2.0], [1.0, 2.0, 3.0]]);
    assert_eq!(c.normals, Some(vec![[0.0, 0.0, 1.0]; 2]));
    assert_eq!(c.colors, Some(vec![[10, 20, 30, 255], [11, 20, 30, 255]]));
}

#[test]
fn float_and_16_bit_colours_are_scaled_and_pcl_normals_recognised() {
    let text = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n\
                property float z\nproperty float normal_x\nproperty float normal_y\n\
                property float normal_z\nproperty float red\nproperty float green\n\
                property ushort blue\nproperty float alpha\nend_header\n\
                1 2 3 0 1 0 1.0 0.5 65535 0\n";
    let c = read(text.as_bytes()).unwrap();
    assert_eq!(c.normals, Some(vec![[0.0, 1.0, 0.0]]));
    assert_eq!(c.colors, Some(vec![[255, 128, 255, 0]]));
}

#[test]
fn elements_before_the_vertices_are_skipped_lists_included() {
    // A face element first (some exporters do this), with variable-length lists, and a
    // propertyless element claiming a huge count, which must cost nothing.
    let header = "element nothing 1000000000000\nelement face 2\nproperty list uchar int vertex_indices\n\
                  property uchar flags\n";
    let mut body = vec![3u8];
    for i in [0i32, 1, 2] {
        body.extend(i.to_le_bytes());
    }
    body.push(7);
    body.push(0); // an empty list
    body.push(7);
    let mut header = header.to_string();
    header.push_str(XYZ_FLOAT);
    body.extend(f32s(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0], false));
    let c = read(&binary(false, &header, &body)).unwrap();
    assert_eq!(c.positions, vec![[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]);

    let ascii = format!(
        "ply\nformat ascii 1.0\nelement face 2\nproperty list uchar int vertex_indices\n\
         {XYZ_FLOAT}element edge 1\nproperty int a\nend_header\n3 0 1 2\n\n4 0 1 2 3\n1 2 3\n4 5 6\n"
    );
    let c = read(ascii.as_bytes()).unwrap();
    assert_eq!(c.positions, vec![[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]);
}

#[test]
fn a_list_in_the_vertex_element_is_walked() {
    let header = "element vertex 2\nproperty list uchar float extra\nproperty float x\n\
                  property float y\nproperty float z\n";
    let mut body = vec![2u8];
    body.extend(f32s(&[9.0, 9.0, 1.0, 2.0, 3.0], false));
    body.push(0);
    body.extend(f32s(&[4.0, 5.0, 6.0], false));
    let c = read(&binary(false, header, &body)).unwrap();
    assert_eq!(c.positions, vec![[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]);
}

#[test]
fn ascii_with_comments_and_crlf() {
    let text = "ply\r\nformat ascii 1.0\r\ncomment made by hand\r\nobj_info nothing\r\n\
                element vertex 2\r\nproperty double x\r\nproperty double y\r\nproperty double z\r\n\
                element face 0\r\nproperty list uchar int vertex_indices\r\nend_header\r\n\
                5000000.001 1e-3 -2\r\n  0.5\t0.25   0.125  \r\n";
    let c = read(text.as_bytes()).unwrap();
    assert_eq!(
        c.positions,
        vec![[5000000.001, 1e-3, -2.0], [0.5, 0.25, 0.125]]
    );
}

#[test]
fn truncated_binary_names_the_first_incomplete_vertex() {
    let mut bytes = binary(
        false,
        XYZ_FLOAT,
        &f32s(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0], false),
    );
    let body = bytes.len() - 24;
    bytes.truncate(bytes.len() - 5);
    let e = read(&bytes).unwrap_err();
    assert_eq!(
        e.location,
        Location::Record {
            element: "vertex".into(),
            index: 1,
            line: None,
            offset: Some(body as u64 + 12),
        }
    );
    assert!(e.to_string().starts_with("vertex 1 (byte "), "{e}");
}

#[test]
fn truncated_list_names_its_record() {
    let header = format!("element face 2\nproperty list uchar int vertex_indices\n{XYZ_FLOAT}");
    let mut body = vec![3u8];
    for i in [0i32, 1, 2] {
        body.extend(i.to_le_bytes());
    }
    body.extend([200u8, 1, 2, 3]); // claims 200 ints, has under one
    let e = read(&binary(false, &header, &body)).unwrap_err();
    assert!(
        matches!(e.location, Location::Record { ref element, index: 1, .. } if element == "face"),
        "{e}"
    );
}

#[test]
fn truncated_ascii_names_the_line_and_vertex() {
    let text = format!("ply\nformat ascii 1.0\n{XYZ_FLOAT}end_header\n1 2 3\n");
    let e = read(text.as_bytes()).unwrap_err();
    assert_eq!(
        e.location,
        Location::Record {
            element: "vertex".into(),
            index: 1,
            line: Some(9),
            offset: None,
        }
    );
    assert!(e.to_string().contains("after 1 of the 2"), "{e}");
}

#[test]
fn non_numeric_ascii_tokens_name_the_line() {
    let text = format!("ply\nformat ascii 1.0\n{XYZ_FLOAT}end_header\n1 2 3\n4 abc 6\n");
    let e = read(text.as_bytes()).unwrap_err();
    let message = e.to_string();
    assert!(
        message.starts_with("vertex 1 (line 9): property `y`"),
        "{message}"
    );
    assert!(message.contains("\"abc\""), "{message}");
    let text = format!("ply\nformat ascii 1.0\n{XYZ_FLOAT}end_header\n1 2 3\n4 5 6 7\n");
    assert!(
        read(text.as_bytes())
            .unwrap_err()
            .to_string()
            .contains("line 9")
    );
}

#[test]
fn hostile_counts_fail_fast_without_allocating() {
    let start = Instant::now();
    let huge =
        "element vertex 1000000000000\nproperty float x\nproperty float y\nproperty float z\n";
    let e = read(&binary(false, huge, &[0u8; 36])).unwrap_err();
    assert!(e.message.contains("1000000000000"), "{e}");
    assert!(
        matches!(e.location, Location::Record { index: 3, .. }),
        "{e}"
    );
    // Overflowing count × size.
    let overflow = "element vertex 18446744073709551615\nproperty double x\nproperty double y\n\
                    property double z\n";
    assert!(read(&binary(true, overflow, &[])).is_err());
    // A list element whose records would each need at least one byte.
    let lists = format!("element face 999999999999\nproperty list uchar int v\n{XYZ_FLOAT}");
    assert!(read(&binary(false, &lists, &[0u8; 100])).is_err());
    // ASCII: the reservation is capped by the bytes, and the short body is found at its end.
    let ascii = format!("ply\nformat ascii 1.0\n{huge}end_header\n1 2 3\n");
    let e = read(ascii.as_bytes()).unwrap_err();
    assert!(
        matches!(
            e.location,
            Location::Record {
                index: 1,
                line: Some(9),
                ..
            }
        ),
        "{e}"
    );
    // A count past u64.
    let text = "ply\nformat ascii 1.0\nelement vertex 99999999999999999999999\nend_header\n";
    assert_eq!(
        read(text.as_bytes()).unwrap_err().location,
        Location::Line(3)
    );
    assert!(start.elapsed() < Duration::from_secs(1));
}

#[test]
fn the_point_limit_is_checked_against_the_header() {
    let options = ReadOptions {
        max_points: Some(1),
    };
    let bytes = binary(false, XYZ_FLOAT, &f32s(&[0.0; 6], false));
    let e = parse(&bytes, &options).unwrap_err();
    assert_eq!(e.location, Location::Line(3));
    assert!(e.message.contains("max_points"), "{e}");
}

#[test]
fn malformed_headers() {
    let cases: &[(&[u8], &str)] = &[
        (b"plx\n", "not a PLY file"),
        (b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n", "no `end_header`"),
        (b"ply\nelement vertex 0\nend_header\n", "no `format`"),
        (b"ply\nformat xdr 1.0\nend_header\n", "unknown PLY format"),
        (b"ply\nformat ascii 1.0\nproperty float x\nend_header\n", "before any `element`"),
        (b"ply\nformat ascii 1.0\nelement vertex 0\nproperty quad x\nend_header\n", "unknown property type"),
        (b"ply\nformat ascii 1.0\nelement vertex 0\nproperty list float int v\nend_header\n", "count type"),
        (b"ply\nformat ascii 1.0\nelement vertex 0\nproperty float\nend_header\n", "no name"),
        (b"ply\nformat ascii 1.0\nelement vertex -1\nend_header\n", "non-negative"),
        (b"ply\nformat ascii 1.0\nbogus\nend_header\n", "unknown PLY header keyword"),
        (b"ply\nformat ascii 1.0\ncomment \xff\nend_header\n", "not text"),
        (b"ply\nformat ascii 1.0\nelement face 0\nend_header\n", "no `vertex` element"),
        (b"ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\nend_header\n", "no property `z`"),
        (b"ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\nproperty list uchar float z\nend_header\n", "is a list"),
    ];
    for (bytes, expected) in cases {
        let e = read(bytes).unwrap_err();
        assert!(
            e.to_string().contains(expected),
            "{:?}: {e}",
            String::from_utf8_lossy(bytes)
        );
    }
}

#[test]
fn zero_vertices_is_an_empty_cloud() {
    let c = read(b"ply\nformat binary_little_endian 1.0\nelement vertex 0\nproperty float x\nproperty float y\nproperty float z\nend_header").unwrap();
    assert!(c.is_empty());
}

#[test]
fn every_prefix_of_a_valid_file_fails_cleanly() {
    // Cutting a file anywhere must give an error or the cloud, never a panic.
    let header = "element face 1\nproperty list uchar int vertex_indices\nelement vertex 2\n\
                  property float x\nproperty float y\nproperty float z\nproperty uchar red\n\
                  property uchar green\nproperty uchar blue\n";
    let mut body = vec![3u8];
    for i in [0i32, 1, 2] {
        body.extend(i.to_be_bytes());
    }
    for _ in 0..2 {
        body.extend(f32s(&[1.0, 2.0, 3.0], true));
        body.extend([1, 2, 3]);
    }
    let full = binary(true, header, &body);
    assert_eq!(read(&full).unwrap().len(), 2);
    for cut in 0..full.len() {
        assert!(read(&full[..cut]).is_err(), "cut at {cut}");
    }
}
