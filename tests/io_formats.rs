//! `lot::io` on files: the fixtures in tests/data/io (one square in every input format, and broken
//! files), write-then-read round trips through real files, and the real clouds of
//! `../shared/data` when they are there.

use lot::io::{
    IoErrorKind, Location, MeshFormat, PointCloud, PointFormat, ReadOptions, WriteOptions,
    read_points, read_points_as, write_mesh,
};
use std::path::{Path, PathBuf};
use std::time::Instant;

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/io")
        .join(name)
}

fn read(name: &str) -> PointCloud {
    read_points(&fixture(name), &ReadOptions::default())
        .unwrap_or_else(|e| panic!("reading {name}: {e}"))
}

const SQUARE: [[f64; 3]; 4] = [
    [0.0, 0.0, 0.0],
    [1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
    [1.0, 1.0, 0.25],
];

/// A fresh, empty folder for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lot-io-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn every_input_format_reads_the_same_square() {
    for name in [
        "square_ascii.ply",
        "square_be_double.ply",
        "square.xyz",
        "square.pts",
        "square.obj",
    ] {
        assert_eq!(read(name).positions, SQUARE, "{name}");
    }
}

#[test]
fn ply_normals_and_colours_are_carried() {
    let c = read("square_ascii.ply");
    assert_eq!(c.normals, Some(vec![[0.0, 0.0, 1.0]; 4]));
    assert_eq!(
        c.colors,
        Some(vec![
            [255, 0, 0, 255],
            [0, 255, 0, 255],
            [0, 0, 255, 255],
            [255, 255, 255, 255]
        ])
    );
    let c = read("square_be_double.ply");
    assert!(c.normals.is_none() && c.colors.is_none());
}

#[test]
fn content_beats_a_wrong_extension_for_ply() {
    let dir = scratch("sniff");
    let path = dir.join("actually_ply.xyz");
    std::fs::copy(fixture("square_be_double.ply"), &path).unwrap();
    let c = read_points(&path, &ReadOptions::default()).unwrap();
    assert_eq!(c.positions, SQUARE);
    // Forcing a format overrides both.
    assert!(read_points_as(&path, PointFormat::Text, &ReadOptions::default()).is_err());
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn errors_name_the_file_and_the_place() {
    let opts = ReadOptions::default();
    let e = read_points(&fixture("truncated_le.ply"), &opts).unwrap_err();
    let message = e.to_string();
    assert!(
        message.contains("truncated_le.ply: vertex 2 (byte "),
        "{message}"
    );
    assert!(matches!(
        e.kind,
        IoErrorKind::Parse(ref p) if matches!(p.location, Location::Record { index: 2, .. })
    ));

    let start = Instant::now();
    let e = read_points(&fixture("hostile_count.ply"), &opts).unwrap_err();
    assert!(start.elapsed().as_secs_f64() < 0.5);
    assert!(e.to_string().contains("1000000000000"), "{e}");

    let e = read_points(&fixture("bad_token.xyz"), &opts).unwrap_err();
    let message = e.to_string();
    assert!(
        message.contains("bad_token.xyz: line 3: column 2"),
        "{message}"
    );

    let e = read_points(&fixture("no_such_file.ply"), &opts).unwrap_err();
    assert!(matches!(e.kind, IoErrorKind::Os(_)));
    assert!(e.to_string().contains("no_such_file.ply"), "{e}");
}

#[test]
fn an_empty_file_is_an_error() {
    let dir = scratch("empty");
    for name in ["e.ply", "e.xyz", "e.obj"] {
        let path = dir.join(name);
        std::fs::write(&path, b"").unwrap();
        let e = read_points(&path, &ReadOptions::default()).unwrap_err();
        assert!(e.to_string().contains("empty"), "{e}");
    }
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn meshes_round_trip_through_files_in_every_format() {
    let dir = scratch("roundtrip");
    let cloud = read("square_ascii.ply");
    let triangles = [[0, 1, 2], [1, 3, 2]];
    for (name, format, ascii) in [
        ("m.ply", MeshFormat::Ply, false),
        ("m_ascii.ply", MeshFormat::Ply, true),
        ("m.obj", MeshFormat::Obj, false),
        ("m.off", MeshFormat::Off, false),
        ("m.stl", MeshFormat::Stl, false),
    ] {
        let path = dir.join(name);
        write_mesh(&path, format, &cloud, &triangles, &WriteOptions { ascii }).unwrap();
        match format {
            MeshFormat::Ply => {
                let back = read_points(&path, &ReadOptions::default()).unwrap();
                assert_eq!(back, cloud, "{name}");
            }
            MeshFormat::Obj => {
                let back = read_points(&path, &ReadOptions::default()).unwrap();
                assert_eq!(back.positions, cloud.positions, "{name}");
            }
            MeshFormat::Off => {
                let text = std::fs::read_to_string(&path).unwrap();
                assert!(text.starts_with("OFF\n4 2 0\n"), "{text}");
            }
            MeshFormat::Stl => {
                assert_eq!(std::fs::metadata(&path).unwrap().len(), 84 + 2 * 50);
            }
        }
    }
    // Only the five outputs: no temporary file was left behind.
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 5);
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn corrupted_fixtures_give_errors_or_clouds_never_panics() {
    // A poor man's fuzzer, deterministic and fast: every byte of every fixture replaced by a few
    // telling values (NUL, 0xFF, a digit, a newline), read in the format its name says.
    let options = ReadOptions::default();
    for name in [
        "square_ascii.ply",
        "square_be_double.ply",
        "truncated_le.ply",
        "square.xyz",
        "square.pts",
        "square.obj",
    ] {
        let original = std::fs::read(fixture(name)).unwrap();
        let format = PointFormat::detect(Path::new(name), &original);
        for i in 0..original.len() {
            for value in [0u8, 0xFF, b'9', b'\n'] {
                let mut bytes = original.clone();
                bytes[i] = value;
                let _ = lot::io::parse_points(&bytes, format, &options);
                let _ = lot::io::parse_points(&bytes[..i], format, &options);
            }
        }
    }
}

/// The clouds of `../shared/data` (see its MANIFEST.md), when present: each reads, with the
/// header's vertex count, and the 1M-point one fast.
#[test]
fn shared_clouds_read_completely_and_fast() {
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data");
    let Ok(entries) = std::fs::read_dir(&data) else {
        eprintln!("skipped: {} is not there", data.display());
        return;
    };
    let mut checked = 0;
    for entry in entries {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("ply") {
            continue;
        }
        let bytes = std::fs::read(&path).unwrap();
        let header = String::from_utf8_lossy(&bytes[..bytes.len().min(2000)]).into_owned();
        let declared: usize = header
            .lines()
            .find_map(|l| l.strip_prefix("element vertex "))
            .and_then(|n| n.trim().parse().ok())
            .unwrap();
        let start = Instant::now();
        let cloud = read_points(&path, &ReadOptions::default()).unwrap();
        let elapsed = start.elapsed();
        assert_eq!(cloud.len(), declared, "{}", path.display());
        assert_eq!(
            cloud.normals.is_some(),
            header.contains("property float nx"),
            "{}",
            path.display()
        );
        if declared >= 1_000_000 {
            eprintln!("{}: {declared} points in {elapsed:?}", path.display());
            // The goal is well under 0.5 s; the bound leaves room for a loaded CI machine.
            assert!(elapsed.as_secs_f64() < 2.0, "{elapsed:?}");
        }
        checked += 1;
    }
    assert!(checked > 0);
}
