//! `cargo test` exercises the C ABI from C: builds `tests/c/lot_c_test.c` (C99, `-Wall -Wextra
//! -Werror -pedantic`) and the README examples against `include/lot.h` and this crate's static
//! library, with the `cc` crate's compiler detection, and runs them.
//!
//! The static library is the one cargo built for this test run (the crate's `crate-type`
//! includes `staticlib`, so it is built alongside the rlib the tests link).

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// `target/<profile>/`: the test executable lives in its `deps/`.
fn profile_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("test executable path");
    exe.parent()
        .and_then(Path::parent)
        .expect("target/<profile>")
        .to_path_buf()
}

/// The newest `liblot.a` cargo left for this run: uplifted to `target/<profile>/` when the lib
/// was compiled in this run, else still in `deps/`.
fn static_lib() -> PathBuf {
    let dir = profile_dir();
    [dir.join("liblot.a"), dir.join("deps/liblot.a")]
        .into_iter()
        .filter_map(|p| Some((std::fs::metadata(&p).ok()?.modified().ok()?, p)))
        .max()
        .map(|(_, p)| p)
        .unwrap_or_else(|| {
            panic!(
                "no liblot.a in {}: the crate-type list must include staticlib",
                dir.display()
            )
        })
}

/// The host triple, from `rustc -vV` (tests run on the host; no build script needed).
fn host_triple() -> String {
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let out = Command::new(rustc)
        .arg("-vV")
        .output()
        .expect("run rustc -vV");
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .find_map(|l| l.strip_prefix("host: "))
        .expect("rustc -vV prints the host")
        .trim()
        .to_string()
}

fn compiler(cpp: bool) -> cc::Tool {
    let target = host_triple();
    let mut build = cc::Build::new();
    build
        .cpp(cpp)
        .target(&target)
        .host(&target)
        .opt_level(1)
        .debug(true)
        .cargo_metadata(false)
        .warnings(false);
    build.get_compiler()
}

/// Compiles `sources` with `flags` into `exe`, linked with the static library; returns the exe.
fn build(
    cpp: bool,
    sources: &[PathBuf],
    flags: &[&str],
    exe_name: &str,
) -> Result<PathBuf, String> {
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join(exe_name);
    let tool = compiler(cpp);
    let mut cmd = tool.to_command();
    cmd.args(flags).arg("-I").arg(root().join("include"));
    cmd.args(sources)
        .arg(static_lib())
        .args(["-lpthread", "-ldl", "-lm"])
        .arg("-o")
        .arg(&out);
    let output = cmd
        .output()
        .map_err(|e| format!("cannot run {:?}: {e}", tool.path()))?;
    if !output.status.success() {
        return Err(format!(
            "{cmd:?} failed:\n{}{}",
            String::from_utf8_lossy(&output.stdout),
            String::from_utf8_lossy(&output.stderr)
        ));
    }
    Ok(out)
}

fn run(exe: &Path) -> String {
    let output = Command::new(exe)
        .output()
        .expect("run the compiled program");
    let stdout = String::from_utf8_lossy(&output.stdout).into_owned();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        output.status.success(),
        "{} failed:\n{stdout}{stderr}",
        exe.display()
    );
    stdout
}

const C_FLAGS: &[&str] = &["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic"];

#[test]
fn c99_program_passes() {
    let exe = build(
        false,
        &[root().join("tests/c/lot_c_test.c")],
        C_FLAGS,
        "lot_c_test",
    )
    .unwrap();
    let stdout = run(&exe);
    println!("{stdout}");
    assert!(stdout.contains(" 0 failed"), "{stdout}");
}

#[test]
fn readme_c_example_compiles_and_runs() {
    let exe = build(
        false,
        &[root().join("examples/readme_example.c")],
        C_FLAGS,
        "readme_example_c",
    )
    .unwrap();
    let stdout = run(&exe);
    assert!(stdout.contains("162 triangles"), "{stdout}");
}

#[test]
fn readme_cpp_example_compiles_and_runs() {
    let flags = ["-std=c++17", "-Wall", "-Wextra", "-Werror", "-pedantic"];
    let exe = match build(
        true,
        &[root().join("examples/readme_example.cpp")],
        &flags,
        "readme_example_cpp",
    ) {
        Ok(exe) => exe,
        Err(e) if e.contains("cannot run") => {
            // No C++ compiler here: scripts/test-cmake.sh installs g++ and ctest builds this
            // example too. Say so loudly rather than pass silently.
            eprintln!("SKIPPED: no C++ compiler to build examples/readme_example.cpp: {e}");
            return;
        }
        Err(e) => panic!("{e}"),
    };
    let stdout = run(&exe);
    assert!(stdout.contains("162 triangles"), "{stdout}");
}
