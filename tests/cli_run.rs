//! The `lot` binary end to end, on small clouds written to a fresh folder per test: the success
//! path and its outputs, the reports, and every failure path (exit code, message naming the file,
//! and no output file left behind).

use lot::io::{PointCloud, ReadOptions, read_points};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A fresh, empty folder for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lot-cli-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn lot(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_lot"))
        .args(args)
        .output()
        .expect("the lot binary runs")
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn files_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// A gently curved 12 × 12 grid patch as XYZ text: an easy surface for any triangulator.
fn grid_xyz(dir: &Path, name: &str) -> PathBuf {
    let mut text = String::from("# a 12 x 12 grid\n");
    for i in 0..12 {
        for j in 0..12 {
            let (x, y) = (i as f64, j as f64);
            text.push_str(&format!("{x} {y} {}\n", 0.01 * (x * x + y * y)));
        }
    }
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// The same grid as ASCII PLY with normals and colours, to check they are carried.
fn grid_ply(dir: &Path) -> PathBuf {
    let mut text = String::from(
        "ply\nformat ascii 1.0\nelement vertex 144\nproperty float x\nproperty float y\n\
         property float z\nproperty float nx\nproperty float ny\nproperty float nz\n\
         property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n",
    );
    for i in 0..12 {
        for j in 0..12 {
            text.push_str(&format!("{i} {j} 0 0 0 1 {} {} 7\n", i * 20, j * 20));
        }
    }
    let path = dir.join("grid.ply");
    std::fs::write(&path, text).unwrap();
    path
}

/// The faces of a binary little-endian PLY written by lot (`list uchar int`, after the vertices).
fn ply_faces(path: &Path) -> Vec<[u32; 3]> {
    let bytes = std::fs::read(path).unwrap();
    let end = bytes
        .windows(11)
        .position(|w| w == b"end_header\n")
        .unwrap()
        + 11;
    let header = String::from_utf8_lossy(&bytes[..end]).into_owned();
    let count = |element: &str| -> usize {
        header
            .lines()
            .find_map(|l| l.strip_prefix(&format!("element {element} ")))
            .unwrap()
            .parse()
            .unwrap()
    };
    let vertex_bytes: usize = header
        .lines()
        .filter_map(|l| l.strip_prefix("property "))
        .take_while(|p| !p.starts_with("list"))
        .map(|p| match p.split(' ').next().unwrap() {
            "double" => 8,
            "float" => 4,
            "uchar" => 1,
            other => panic!("unexpected type {other}"),
        })
        .sum();
    let faces = &bytes[end + count("vertex") * vertex_bytes..];
    assert_eq!(faces.len(), count("face") * 13);
    faces
        .chunks_exact(13)
        .map(|r| {
            assert_eq!(r[0], 3);
            let i = |o: usize| i32::from_le_bytes(r[o..o + 4].try_into().unwrap()) as u32;
            [i(1), i(5), i(9)]
        })
        .collect()
}

fn json(out: &Output) -> serde_json::Value {
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "stdout is not one JSON object ({e}): {}",
            String::from_utf8_lossy(&out.stdout)
        )
    })
}

#[test]
fn a_run_writes_a_valid_ply_mesh_of_the_input_points() {
    let dir = scratch("success");
    let input = grid_xyz(&dir, "grid.xyz");
    let output = dir.join("mesh.ply");
    let out = lot(&[
        input.to_str().unwrap(),
        "-o",
        output.to_str().unwrap(),
        "--json",
        "-q",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let report = json(&out);
    assert_eq!(report["points"], 144);
    let mesh = read_points(&output, &ReadOptions::default()).unwrap();
    let original = read_points(&input, &ReadOptions::default()).unwrap();
    assert_eq!(mesh.positions, original.positions); // all points, in input order
    let faces = ply_faces(&output);
    assert!(!faces.is_empty());
    assert_eq!(report["triangles"], faces.len());
    assert!(faces.iter().flatten().all(|&v| v < 144));
    for key in ["read", "write", "total"] {
        assert!(report["seconds"][key].is_f64(), "{report}");
    }
    assert_eq!(files_in(&dir), vec!["grid.xyz", "mesh.ply"]);
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn the_default_output_is_named_after_the_input() {
    let dir = scratch("default-name");
    let input = grid_xyz(&dir, "scan.xyz");
    let out = lot(&[input.to_str().unwrap(), "-q"]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(files_in(&dir), vec!["scan.xyz", "scan_lot.ply"]);
    let out = lot(&[input.to_str().unwrap(), "-q", "--format", "obj"]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(dir.join("scan_lot.obj").exists());
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn normals_and_colours_are_carried_to_the_output() {
    let dir = scratch("attributes");
    let input = grid_ply(&dir);
    let output = dir.join("out.ply");
    let out = lot(&[
        input.to_str().unwrap(),
        "-o",
        output.to_str().unwrap(),
        "-q",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let original: PointCloud = read_points(&input, &ReadOptions::default()).unwrap();
    let mesh = read_points(&output, &ReadOptions::default()).unwrap();
    assert_eq!(mesh, original);
    assert!(mesh.normals.is_some() && mesh.colors.is_some());
    // ASCII output reads back the same.
    let ascii = dir.join("ascii.ply");
    let out = lot(&[
        input.to_str().unwrap(),
        "-o",
        ascii.to_str().unwrap(),
        "-q",
        "--ascii",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(
        std::fs::read(&ascii)
            .unwrap()
            .starts_with(b"ply\nformat ascii 1.0\n")
    );
    assert_eq!(
        read_points(&ascii, &ReadOptions::default()).unwrap(),
        original
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn other_output_formats_and_the_status_file() {
    let dir = scratch("formats");
    let input = grid_xyz(&dir, "grid.xyz");
    let status = dir.join("status.txt");
    for name in ["m.obj", "m.off", "m.stl"] {
        let out = lot(&[
            input.to_str().unwrap(),
            "-o",
            dir.join(name).to_str().unwrap(),
            "-q",
            "--status",
            status.to_str().unwrap(),
        ]);
        assert!(out.status.success(), "{name}: {}", stderr(&out));
    }
    assert!(
        std::fs::read_to_string(dir.join("m.off"))
            .unwrap()
            .starts_with("OFF\n144 ")
    );
    assert!(
        !std::fs::read(dir.join("m.stl"))
            .unwrap()
            .starts_with(b"solid")
    );
    let status = std::fs::read_to_string(&status).unwrap();
    assert_eq!(status.lines().count(), 144);
    assert!(status.lines().all(|l| {
        l == "used"
            || l == "unused"
            || l.strip_prefix("duplicate ")
                .is_some_and(|n| n.parse::<u32>().is_ok())
    }));
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn stats_are_human_readable_and_json_is_one_object() {
    let dir = scratch("reports");
    let input = grid_xyz(&dir, "grid.xyz");
    let out = lot(&[input.to_str().unwrap(), "--stats", "-q"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = String::from_utf8(out.stdout).unwrap();
    for label in [
        "points",
        "merged duplicates",
        "triangles",
        "boundary loops",
        "components",
        "seeds",
        "holes closed",
        "unused points",
        "min angle mean",
        "min angle < 10°",
        "max angle > 120°",
        "time read",
        "time write",
        "time total",
    ] {
        assert!(
            text.lines().any(|l| l.starts_with(label)),
            "{label}: {text}"
        );
    }
    // With both, stdout stays pure JSON and the table goes to stderr.
    let out = lot(&[input.to_str().unwrap(), "--stats", "--json"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let report = json(&out);
    for key in [
        "points",
        "distinct_points",
        "merged_duplicates",
        "triangles",
        "boundary_loops",
        "components",
        "seeds",
        "holes_closed",
        "unused_points",
    ] {
        assert!(report[key].is_u64(), "{key}: {report}");
    }
    // A gently curved square grid meshes as its squares' halves: 45° smallest angles, no
    // slivers, and the histogram accounts for every triangle.
    let angles = &report["min_angle_deg"];
    let histogram: Vec<u64> = angles["histogram"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap())
        .collect();
    assert_eq!(
        histogram.iter().sum::<u64>(),
        report["triangles"].as_u64().unwrap()
    );
    assert_eq!(angles["share_below"]["10"].as_f64(), Some(0.0), "{report}");
    let mean = angles["mean"].as_f64().unwrap();
    assert!((40.0..=46.0).contains(&mean), "{report}");
    assert!(stderr(&out).contains("time total"));
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn malformed_input_fails_naming_the_file_and_line_and_writes_nothing() {
    let dir = scratch("malformed");
    let input = dir.join("bad.xyz");
    std::fs::write(&input, "0 0 0\n1 0 0\n0 1 zero\n").unwrap();
    let existing = dir.join("keep.ply");
    std::fs::write(&existing, b"precious").unwrap();
    for output in [dir.join("out.ply"), existing.clone()] {
        let out = lot(&[input.to_str().unwrap(), "-o", output.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(3), "{}", stderr(&out));
        let message = stderr(&out);
        assert!(message.starts_with("lot: error: "), "{message}");
        assert!(message.contains("bad.xyz: line 3"), "{message}");
    }
    assert_eq!(std::fs::read(&existing).unwrap(), b"precious");
    assert_eq!(files_in(&dir), vec!["bad.xyz", "keep.ply"]);

    let truncated = dir.join("cut.ply");
    let mut ply = b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n\
                    property float y\nproperty float z\nend_header\n"
        .to_vec();
    ply.extend_from_slice(&[0u8; 30]);
    std::fs::write(&truncated, ply).unwrap();
    let out = lot(&[truncated.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(3));
    assert!(
        stderr(&out).contains("cut.ply: vertex 2"),
        "{}",
        stderr(&out)
    );
    assert!(!dir.join("cut_lot.ply").exists());
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn a_cloud_that_cannot_be_triangulated_fails_without_output() {
    let dir = scratch("untriangulable");
    let input = dir.join("line.xyz");
    std::fs::write(&input, "0 0 0\n1 0 0\n").unwrap();
    let out = lot(&[input.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(4), "{}", stderr(&out));
    assert!(stderr(&out).contains("line.xyz"), "{}", stderr(&out));
    assert_eq!(files_in(&dir), vec!["line.xyz"]);
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn the_output_may_not_be_the_input() {
    let dir = scratch("overwrite");
    let input = grid_xyz(&dir, "cloud.ply.xyz");
    let before = std::fs::read(&input).unwrap();
    let spelled_differently = dir.join(".").join("cloud.ply.xyz");
    for output in [&input, &spelled_differently] {
        let out = lot(&[
            input.to_str().unwrap(),
            "-o",
            output.to_str().unwrap(),
            "--format",
            "ply",
        ]);
        assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
        assert!(stderr(&out).contains("refusing"), "{}", stderr(&out));
    }
    // The status file may not be the input either.
    let out = lot(&[input.to_str().unwrap(), "--status", input.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    #[cfg(unix)]
    {
        let link = dir.join("hardlink.ply");
        std::fs::hard_link(&input, &link).unwrap();
        let out = lot(&[input.to_str().unwrap(), "-o", link.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
        std::fs::remove_file(link).unwrap();
    }
    assert_eq!(std::fs::read(&input).unwrap(), before);
    assert_eq!(files_in(&dir), vec!["cloud.ply.xyz"]);
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn invalid_parameters_are_usage_errors_naming_the_flag() {
    let dir = scratch("params");
    let input = grid_xyz(&dir, "grid.xyz");
    for (args, flag) in [
        (&["--k", "1000"][..], "--k"),
        (&["--max-normal-angle", "200"][..], "--max-normal-angle"),
        (&["--max-edge-distance", "0.1"][..], "--max-edge-distance"),
        (&["--max-hole-edges", "2"][..], "--max-hole-edges"),
    ] {
        let mut all = vec![input.to_str().unwrap()];
        all.extend_from_slice(args);
        let out = lot(&all);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        assert!(stderr(&out).contains(flag), "{args:?}: {}", stderr(&out));
    }
    // Not a number at all: clap's own usage error, also exit code 2.
    let out = lot(&[input.to_str().unwrap(), "--k", "many"]);
    assert_eq!(out.status.code(), Some(2));
    // An output extension lot cannot write.
    let out = lot(&[input.to_str().unwrap(), "-o", "mesh.xyz"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("--format"), "{}", stderr(&out));
    assert_eq!(files_in(&dir), vec!["grid.xyz"]);
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn the_point_limit_refuses_large_inputs() {
    let dir = scratch("limit");
    let input = grid_xyz(&dir, "grid.xyz");
    let out = lot(&[input.to_str().unwrap(), "--max-points", "100"]);
    assert_eq!(out.status.code(), Some(3), "{}", stderr(&out));
    assert!(stderr(&out).contains("max_points"), "{}", stderr(&out));
    std::fs::remove_dir_all(dir).unwrap();
}
