//! Issue 4, item 7: files are never damaged. What `cli_run.rs` does not already cover: outputs
//! that cannot be written (missing folder, a folder in the way, a status file that cannot be
//! created) leave neither a mesh nor a temporary file; an output that is a symbolic link to the
//! input is refused; an existing output survives a failed triangulation; an interrupted run
//! (SIGINT or SIGTERM while it triangulates) leaves nothing behind.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lot-files-safe-{}-{name}", std::process::id()));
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

/// Every entry of `dir`, hidden temporary files included, sorted.
fn files_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

fn grid_xyz(dir: &Path, name: &str, n: usize) -> PathBuf {
    let mut text = String::new();
    for i in 0..n {
        for j in 0..n {
            let (x, y) = (i as f64, j as f64);
            text.push_str(&format!("{x} {y} {}\n", 0.001 * (x * x + y * y)));
        }
    }
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn unwritable_outputs_leave_nothing() {
    let dir = scratch("unwritable");
    let input = grid_xyz(&dir, "grid.xyz", 12);
    let s = |p: &Path| p.to_str().unwrap().to_string();
    // The mesh into a folder that does not exist.
    let out = lot(&[&s(&input), "-o", &s(&dir.join("missing/mesh.ply"))]);
    assert_eq!(out.status.code(), Some(5), "{}", stderr(&out));
    assert!(stderr(&out).contains("mesh.ply"), "{}", stderr(&out));
    // The mesh over an existing folder: the rename fails, the folder and its content stay.
    let folder = dir.join("taken.ply");
    std::fs::create_dir(&folder).unwrap();
    std::fs::write(folder.join("inside"), b"kept").unwrap();
    let out = lot(&[&s(&input), "-o", &s(&folder)]);
    assert_ne!(out.status.code(), Some(0), "{}", stderr(&out));
    assert_eq!(std::fs::read(folder.join("inside")).unwrap(), b"kept");
    assert_eq!(files_in(&folder), vec!["inside"]);
    // A status file that cannot be created: neither output appears (the mesh is committed only
    // once both are written).
    let mesh = dir.join("mesh.ply");
    let out = lot(&[
        &s(&input),
        "-o",
        &s(&mesh),
        "--status",
        &s(&dir.join("missing/status.txt")),
    ]);
    assert_eq!(out.status.code(), Some(5), "{}", stderr(&out));
    assert!(!mesh.exists(), "the mesh appeared without its status file");
    assert_eq!(files_in(&dir), vec!["grid.xyz", "taken.ply"]);
    std::fs::remove_dir_all(dir).unwrap();
}

#[cfg(unix)]
#[test]
fn an_output_that_links_to_the_input_is_refused() {
    let dir = scratch("symlink");
    let input = grid_xyz(&dir, "grid.xyz", 12);
    let before = std::fs::read(&input).unwrap();
    let link = dir.join("mesh.ply");
    std::os::unix::fs::symlink(&input, &link).unwrap();
    let out = lot(&[input.to_str().unwrap(), "-o", link.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("refusing"), "{}", stderr(&out));
    // The input given through a link, the output its real path.
    let out = lot(&[
        link.to_str().unwrap(),
        "-o",
        input.to_str().unwrap(),
        "--format",
        "ply",
    ]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    // A link in the folder part of the path.
    let alias = dir.join("alias");
    std::os::unix::fs::symlink(&dir, &alias).unwrap();
    let out = lot(&[
        input.to_str().unwrap(),
        "-o",
        alias.join("grid.xyz").to_str().unwrap(),
        "--format",
        "ply",
    ]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert_eq!(std::fs::read(&input).unwrap(), before);
    assert!(std::fs::symlink_metadata(&link).unwrap().is_symlink());
    assert_eq!(files_in(&dir), vec!["alias", "grid.xyz", "mesh.ply"]);
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn an_existing_output_survives_a_failed_triangulation() {
    let dir = scratch("survives");
    let input = dir.join("line.xyz");
    std::fs::write(&input, "0 0 0\n1 1 1\n2 2 2\n3 3 3\n").unwrap();
    let existing = dir.join("mesh.ply");
    std::fs::write(&existing, b"precious").unwrap();
    let status = dir.join("status.txt");
    std::fs::write(&status, b"also precious").unwrap();
    let out = lot(&[
        input.to_str().unwrap(),
        "-o",
        existing.to_str().unwrap(),
        "--status",
        status.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(4), "{}", stderr(&out));
    assert_eq!(std::fs::read(&existing).unwrap(), b"precious");
    assert_eq!(std::fs::read(&status).unwrap(), b"also precious");
    assert_eq!(files_in(&dir), vec!["line.xyz", "mesh.ply", "status.txt"]);
    std::fs::remove_dir_all(dir).unwrap();
}

/// Whether this process ignores SIGINT (bit 1 of the `SigIgn` mask in /proc/self/status).
#[cfg(unix)]
fn sigint_ignored() -> bool {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find_map(|l| l.strip_prefix("SigIgn:"))
                .and_then(|m| u64::from_str_radix(m.trim(), 16).ok())
        })
        .is_some_and(|mask| mask & (1 << 1) != 0)
}

#[cfg(unix)]
#[test]
fn an_interrupted_run_leaves_nothing() {
    // 640k points: the run lasts seconds, well past the 300 ms after which the signal comes.
    let dir = scratch("interrupted");
    let input = grid_xyz(&dir, "grid.xyz", 800);
    let existing = dir.join("mesh.ply");
    std::fs::write(&existing, b"precious").unwrap();
    for signal in ["INT", "TERM", "KILL"] {
        if signal == "INT" && sigint_ignored() {
            // A shell without job control starts background jobs with SIGINT ignored, and the
            // child inherits that: lot would not even see the signal.
            eprintln!("SKIPPED SIGINT: ignored by whoever started this test run");
            continue;
        }
        let child = Command::new(env!("CARGO_BIN_EXE_lot"))
            .args([
                input.to_str().unwrap(),
                "-o",
                existing.to_str().unwrap(),
                "-q",
            ])
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        std::thread::sleep(std::time::Duration::from_millis(300));
        let killed = Command::new("kill")
            .args([format!("-{signal}"), child.id().to_string()])
            .status()
            .unwrap();
        assert!(killed.success());
        let out = child.wait_with_output().unwrap();
        let status = out.status;
        assert!(!status.success(), "SIGNAL {signal}: the run finished first");
        if signal != "KILL" {
            // Caught: the run cancels itself, says so, and exits as a shell reports SIGINT.
            assert_eq!(status.code(), Some(130), "SIG{signal}");
            let message = String::from_utf8_lossy(&out.stderr);
            assert!(message.contains("interrupted"), "SIG{signal}: {message}");
        }
        assert_eq!(
            std::fs::read(&existing).unwrap(),
            b"precious",
            "SIG{signal}"
        );
        assert_eq!(files_in(&dir), vec!["grid.xyz", "mesh.ply"], "SIG{signal}");
    }
    std::fs::remove_dir_all(dir).unwrap();
}
