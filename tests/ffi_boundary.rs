//! Source checks over `src/ffi/`: every exported function runs inside the one panic boundary,
//! every `unsafe` block carries a `// SAFETY:` comment, and no `unsafe` block lives outside the
//! ffi module.

use std::path::{Path, PathBuf};

fn rust_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).expect("read dir") {
        let path = entry.expect("dir entry").path();
        if path.is_dir() {
            out.extend(rust_files(&path));
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
    out.sort();
    out
}

fn ffi_files() -> Vec<(PathBuf, String)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/ffi");
    rust_files(&dir)
        .into_iter()
        .map(|p| {
            let text = std::fs::read_to_string(&p).expect("read source");
            (p, text)
        })
        .collect()
}

/// The first statement of every `extern "C" fn` body enters the boundary: `status_call`,
/// `boundary_or`, or the shared `run` (which is one `status_call`).
#[test]
fn every_export_is_inside_the_panic_boundary() {
    let mut exports = 0;
    let mut bad = Vec::new();
    for (path, text) in ffi_files() {
        let lines: Vec<&str> = text.lines().collect();
        for (i, line) in lines.iter().enumerate() {
            if !(line.starts_with("pub extern \"C\" fn")
                || line.starts_with("pub unsafe extern \"C\" fn"))
            {
                continue;
            }
            exports += 1;
            assert!(
                lines[..i]
                    .iter()
                    .rev()
                    .take(3)
                    .any(|l| l.contains("#[unsafe(no_mangle)]")),
                "{}:{}: export without #[unsafe(no_mangle)]",
                path.display(),
                i + 1
            );
            // the body starts after the line ending the signature with `{`
            let open = (i..lines.len())
                .find(|&j| lines[j].trim_end().ends_with('{'))
                .expect("body");
            let first = lines[open + 1..]
                .iter()
                .map(|l| l.trim())
                .find(|l| !l.is_empty() && !l.starts_with("//"))
                .unwrap_or("");
            let guarded = [
                "status_call(",
                "boundary_or(",
                "super::panic::boundary_or(",
                "crate::ffi::panic::boundary_or(",
                "unsafe { run(",
            ]
            .iter()
            .any(|p| first.starts_with(p));
            if !guarded {
                bad.push(format!(
                    "{}:{}: {}  ->  {first}",
                    path.display(),
                    i + 1,
                    line.trim()
                ));
            }
        }
    }
    assert!(
        exports >= 15,
        "found only {exports} exports: the scan is broken"
    );
    assert!(
        bad.is_empty(),
        "exports not starting inside the panic boundary:\n{}",
        bad.join("\n")
    );
    // `run` itself must be a status_call
    let (_, tri) = ffi_files()
        .into_iter()
        .find(|(p, _)| p.ends_with("triangulate.rs"))
        .expect("triangulate.rs");
    let run = tri.split("unsafe fn run<").nth(1).expect("fn run");
    let body = &run[run.find("{\n").expect("run body")..];
    assert!(
        body.trim_start_matches(['{', '\n', ' '])
            .starts_with("status_call("),
        "run must be one status_call"
    );
}

/// Every `unsafe {` block and `unsafe impl` has a `// SAFETY:` comment just above it (or on the
/// lines of the statement it begins).
#[test]
fn every_unsafe_block_says_why() {
    let mut bad = Vec::new();
    for (path, text) in ffi_files() {
        let lines: Vec<&str> = text.lines().collect();
        for (i, line) in lines.iter().enumerate() {
            let code = line.split("//").next().unwrap_or("");
            if !(code.contains("unsafe {") || code.trim_start().starts_with("unsafe impl")) {
                continue;
            }
            // walk up over the comment block (and the statement's earlier lines) to a SAFETY
            let mut ok = false;
            for l in lines[..i].iter().rev().take(12) {
                let t = l.trim();
                if t.starts_with("// SAFETY:") {
                    ok = true;
                    break;
                }
                if t.starts_with("//") {
                    continue;
                }
                if t.is_empty() || t.ends_with(';') || t.ends_with('}') || t.ends_with('{') {
                    break;
                }
            }
            if !ok {
                bad.push(format!("{}:{}: {}", path.display(), i + 1, line.trim()));
            }
        }
    }
    assert!(
        bad.is_empty(),
        "unsafe without a `// SAFETY:` comment:\n{}",
        bad.join("\n")
    );
}

/// `unsafe` code lives in the ffi module only.
#[test]
fn no_unsafe_outside_ffi() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let ffi = src.join("ffi");
    let mut bad = Vec::new();
    for path in rust_files(&src) {
        if path.starts_with(&ffi) {
            continue;
        }
        let text = std::fs::read_to_string(&path).expect("read source");
        for (i, line) in text.lines().enumerate() {
            let code = line.split("//").next().unwrap_or("");
            if code.contains("unsafe {")
                || code.contains("unsafe fn")
                || code.contains("unsafe impl")
            {
                bad.push(format!("{}:{}: {}", path.display(), i + 1, line.trim()));
            }
        }
    }
    assert!(
        bad.is_empty(),
        "unsafe outside src/ffi/:\n{}",
        bad.join("\n")
    );
}
