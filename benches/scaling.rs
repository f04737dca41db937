//! Whole-pipeline scaling: one cloud per process, so the peak RSS belongs to that cloud alone.
//! Driven by `bench/scaling.sh`, which runs it over the series and writes the table.
//!
//!     scaling run sphere|torus N [--seed S] [--threads T]   # generate (seeded) and triangulate
//!     scaling run FILE.ply [--threads T]                    # read a cloud and triangulate
//!     scaling gen sphere|torus N -o OUT.ply [--seed S]      # write the cloud (for the peers)
//!     cargo test --bench scaling                            # quick mode: small clouds, seconds
//!
//! `run` prints one line `SCALING {json}`: points, thread count, wall time of `lot::triangulate`,
//! the time and points/s of every stage and of their sum, peak RSS and bytes per point. Input
//! generation or file reading is excluded from the times and, when the kernel lets the process
//! reset its peak (`/proc/self/clear_refs`), from the peak RSS too; `beyond_input_bytes_per_point`
//! is (peak − RSS with the input loaded) / points.

mod common;

use common::{Shape, generate, reset_peak_rss, status_bytes, write_ply};
use std::path::PathBuf;
use std::time::Instant;

fn flag<T: std::str::FromStr>(args: &[String], name: &str) -> Option<T> {
    let i = args.iter().position(|a| a == name)?;
    args.get(i + 1)?.parse().ok()
}

fn parse_count(s: &str) -> Option<usize> {
    let s = s.replace('_', "").to_ascii_lowercase();
    let (num, mul) = match s.strip_suffix('m') {
        Some(p) => (p.to_string(), 1_000_000),
        None => match s.strip_suffix('k') {
            Some(p) => (p.to_string(), 1_000),
            None => (s.clone(), 1),
        },
    };
    num.parse::<usize>().ok().map(|v| v * mul)
}

fn load(args: &[String]) -> (String, Vec<[f32; 3]>) {
    let what = args.get(1).expect("run/gen needs sphere|torus N or a file");
    if let Some(shape) = Shape::parse(what) {
        let n = args
            .get(2)
            .and_then(|s| parse_count(s))
            .expect("a point count");
        let seed = flag(args, "--seed").unwrap_or(1u64);
        (format!("{}_{}", shape.name(), n), generate(shape, n, seed))
    } else {
        let path = PathBuf::from(what);
        let cloud = lot::io::read_points(&path, &Default::default()).unwrap_or_else(|e| {
            eprintln!("scaling: {e}");
            std::process::exit(2)
        });
        let pts = cloud
            .positions
            .iter()
            .map(|p| p.map(|c| c as f32))
            .collect();
        let name = path
            .file_stem()
            .unwrap_or_default()
            .to_string_lossy()
            .into_owned();
        (name, pts)
    }
}

fn measure(name: &str, points: &[[f32; 3]], threads: usize) -> serde_json::Value {
    let peak_reset = reset_peak_rss();
    let base = status_bytes("VmRSS");
    let params = lot::Params {
        threads,
        ..lot::Params::default()
    };
    let workers = if threads == 0 {
        rayon::current_num_threads()
    } else {
        threads
    };
    let t0 = Instant::now();
    let mesh = lot::triangulate(points, &params).unwrap_or_else(|e| {
        eprintln!("scaling: {name}: {e}");
        std::process::exit(1)
    });
    let wall = t0.elapsed().as_secs_f64();
    let peak = status_bytes("VmHWM");
    let n = points.len() as f64;
    let s = &mesh.summary;
    let mut stages = serde_json::Map::new();
    let mut sum = 0.0;
    for (stage, d) in &s.stage_times {
        let t = d.as_secs_f64();
        sum += t;
        stages.insert(
            stage.name().into(),
            serde_json::json!({"s": t, "points_per_s": if t > 0.0 { n / t } else { f64::INFINITY }}),
        );
    }
    serde_json::json!({
        "name": name,
        "points": points.len(),
        "threads": workers,
        "wall_s": wall,
        "stages_sum_s": sum,
        "points_per_s": n / sum.max(1e-12),
        "stages": stages,
        "stage_order": s.stage_times.iter().map(|(st, _)| st.name()).collect::<Vec<_>>(),
        "peak_rss_bytes": peak,
        "input_rss_bytes": base,
        "peak_is_run_only": peak_reset,
        "peak_bytes_per_point": peak.map(|p| p as f64 / n),
        "beyond_input_bytes_per_point": peak.zip(base).map(|(p, b)| p.saturating_sub(b) as f64 / n),
        "triangles": s.triangles,
        "boundary_loops": s.boundary_loops,
        "unused_points": s.unused_points,
        "seeds": s.seeds,
    })
}

fn main() {
    // cargo appends `--bench` (cargo bench) or test-harness flags (cargo test); drop them.
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| a != "--bench")
        .collect();
    let threads = flag(&args, "--threads").unwrap_or(0usize);
    match args.first().map(String::as_str) {
        Some("run") => {
            let (name, pts) = load(&args);
            let r = measure(&name, &pts, threads);
            println!("SCALING {r}");
        }
        Some("gen") => {
            let (name, pts) = load(&args);
            let out: PathBuf = flag(&args, "-o").expect("gen needs -o OUT.ply");
            write_ply(&out, &pts).expect("write the cloud");
            eprintln!(
                "scaling: wrote {} ({} points) to {}",
                name,
                pts.len(),
                out.display()
            );
        }
        _ => {
            // Quick mode (cargo test): the whole series' code path at small sizes.
            for shape in [Shape::Sphere, Shape::Torus] {
                for n in [1_000, 5_000] {
                    let pts = generate(shape, n, 1);
                    assert_eq!(pts, generate(shape, n, 1), "the generator is seeded");
                    let r = measure(&format!("{}_{n}", shape.name()), &pts, 2);
                    assert!(r["triangles"].as_u64().unwrap() as usize > n);
                    assert!(r["points_per_s"].as_f64().unwrap() > 0.0);
                    println!("SCALING {r}");
                }
            }
            let dir = std::env::temp_dir().join(format!("lot-scaling-{}", std::process::id()));
            std::fs::create_dir_all(&dir).unwrap();
            let f = dir.join("sphere.ply");
            let pts = generate(Shape::Sphere, 500, 7);
            write_ply(&f, &pts).unwrap();
            let back = lot::io::read_points(&f, &Default::default()).unwrap();
            assert_eq!(back.len(), 500);
            assert_eq!(back.positions[3].map(|c| c as f32), pts[3]);
            std::fs::remove_dir_all(&dir).ok();
        }
    }
}
