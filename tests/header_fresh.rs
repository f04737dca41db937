//! `include/lot.h` is generated from `src/ffi/` by cbindgen with `cbindgen.toml`, plus the
//! `LOT_VERSION_*` macros from the crate version. This test regenerates it and fails when the
//! committed header differs (writing the fresh one to the test's target tmp dir for diffing).
//! Regenerate the committed header with `LOT_BLESS=1 cargo test --test header_fresh`.

use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The version block, from `Cargo.toml` through cargo's environment: never typed by hand.
fn version_macros() -> String {
    let v = env!("CARGO_PKG_VERSION");
    let num = |s: &str| -> u32 { s.parse().expect("numeric version component") };
    let (major, minor, patch) = (
        num(env!("CARGO_PKG_VERSION_MAJOR")),
        num(env!("CARGO_PKG_VERSION_MINOR")),
        num(env!("CARGO_PKG_VERSION_PATCH")),
    );
    format!(
        "\n/** Major version of this header (from the crate version). */\n\
         #define LOT_VERSION_MAJOR {major}\n\
         /** Minor version of this header. */\n\
         #define LOT_VERSION_MINOR {minor}\n\
         /** Patch version of this header. */\n\
         #define LOT_VERSION_PATCH {patch}\n\
         /** The version of this header as a string; compare with lot_version_string(). */\n\
         #define LOT_VERSION_STRING \"{v}\"\n\
         /** The version as one comparable number: MAJOR * 10000 + MINOR * 100 + PATCH. */\n\
         #define LOT_VERSION_NUMBER {}\n",
        major * 10000 + minor * 100 + patch
    )
}

fn generate() -> String {
    let mut config =
        cbindgen::Config::from_file(root().join("cbindgen.toml")).expect("read cbindgen.toml");
    config.after_includes = Some(version_macros());
    let bindings = cbindgen::Builder::new()
        .with_config(config)
        .with_src(root().join("src/ffi/mod.rs"))
        .generate()
        .expect("cbindgen generates the header");
    let mut out = Vec::new();
    bindings.write(&mut out);
    String::from_utf8(out).expect("UTF-8 header")
}

#[test]
fn committed_header_is_fresh() {
    let fresh = generate();
    let committed_path = root().join("include/lot.h");
    if std::env::var_os("LOT_BLESS").is_some() {
        std::fs::write(&committed_path, &fresh).expect("write include/lot.h");
        eprintln!("LOT_BLESS: wrote {}", committed_path.display());
        return;
    }
    let committed = std::fs::read_to_string(&committed_path).unwrap_or_default();
    if committed != fresh {
        let fresh_path = Path::new(env!("CARGO_TARGET_TMPDIR")).join("lot.h.fresh");
        std::fs::write(&fresh_path, &fresh).expect("write the fresh header");
        panic!(
            "include/lot.h is stale: it differs from what cbindgen generates from src/ffi/.\n\
             Fresh header: {}\n  diff -u include/lot.h {}\n\
             Regenerate with: LOT_BLESS=1 cargo test --test header_fresh",
            fresh_path.display(),
            fresh_path.display()
        );
    }
}

/// Every item of the header carries a doc comment (the issue asks for one on every item).
#[test]
fn every_item_is_documented() {
    let header = generate();
    let lines: Vec<&str> = header.lines().collect();
    let mut undocumented = Vec::new();
    for (i, line) in lines.iter().enumerate() {
        let starts_item = line.starts_with("typedef ")
            || line.starts_with("enum ")
            || line.starts_with("struct ")
            || line.starts_with("static inline ")
            || line.starts_with("#define LOT_")
            || (line.starts_with("lot_status ")
                || line.starts_with("const ")
                || line.starts_with("size_t ")
                || line.starts_with("void ")
                || line.starts_with("lot_mesh "))
                && line.contains('(');
        // enum variants and struct fields are indented
        let member = line.starts_with("    ")
            && (line.trim_start().starts_with("LOT_") || line.trim_end().ends_with(';'))
            && !line.trim_start().starts_with("return")
            && !line.trim_start().starts_with('*');
        if starts_item || member {
            // the typedef after an enum is covered by the enum's doc; the guard needs none
            if line.starts_with("typedef uint32_t ")
                || line.starts_with("typedef enum ")
                || *line == "#define LOT_H"
            {
                continue;
            }
            let prev = lines[..i]
                .iter()
                .rev()
                .find(|l| !l.trim().is_empty())
                .copied()
                .unwrap_or("");
            if !prev.trim_end().ends_with("*/") {
                undocumented.push(format!("{}: {line}", i + 1));
            }
        }
    }
    assert!(
        undocumented.is_empty(),
        "undocumented header items:\n{}",
        undocumented.join("\n")
    );
}
