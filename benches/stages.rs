//! Per-stage criterion benchmarks: grid build, k-NN, near-duplicate merge, growth (seeds, strict
//! and relaxed passes), hole closing, and the whole pipeline, on seeded uniform clouds.
//!
//! Stages are timed from `Summary::stage_times`, which every `Triangulation` carries: no internal
//! entry point is needed, so the benchmarks follow the core whatever it becomes. The stages are
//! whatever the pipeline reports (a new one, e.g. a separate seed stage, appears by itself).
//! Each sample is one full `lot::triangulate` whose named stage is measured (`iter_custom`), with
//! flat sampling and a minimal target time so every sample is exactly one run.
//!
//!     cargo bench --bench stages                     # sphere and torus, 10k and 100k points
//!     LOT_BENCH_SIZES=1000000 cargo bench --bench stages -- sphere
//!     cargo test --bench stages                      # quick mode: 2,000 points, one run each
//!
//! Environment: `LOT_BENCH_SIZES` (comma-separated point counts), `LOT_BENCH_THREADS` (0 = all
//! cores, the default), `LOT_BENCH_SAMPLES` (samples per benchmark, default 10).

mod common;

use common::{Shape, full_run, generate};
use criterion::{BenchmarkId, Criterion, SamplingMode};
use std::hint::black_box;
use std::time::Duration;

fn env_list(name: &str) -> Option<Vec<usize>> {
    let v = std::env::var(name).ok()?;
    Some(
        v.split(',')
            .filter_map(|s| s.trim().replace('_', "").parse().ok())
            .collect(),
    )
}

fn env_num(name: &str, default: usize) -> usize {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

fn main() {
    let full = full_run();
    let sizes = env_list("LOT_BENCH_SIZES").unwrap_or_else(|| {
        if full {
            vec![10_000, 100_000]
        } else {
            vec![2_000]
        }
    });
    let params = lot::Params {
        threads: env_num("LOT_BENCH_THREADS", 0),
        ..lot::Params::default()
    };
    let mut c = Criterion::default()
        .sample_size(env_num("LOT_BENCH_SAMPLES", 10).max(10))
        .warm_up_time(Duration::from_nanos(1))
        .measurement_time(Duration::from_nanos(1))
        .without_plots()
        .configure_from_args();

    for shape in [Shape::Sphere, Shape::Torus] {
        for &n in &sizes {
            let points = generate(shape, n, 1);
            // One run to learn the stage names (and to fail loudly before criterion starts).
            let probe = lot::triangulate(&points, &params).expect("the benchmark cloud meshes");
            let stages: Vec<lot::Stage> = probe.summary.stage_times.iter().map(|s| s.0).collect();
            let mut g = c.benchmark_group(format!("{}_{}", shape.name(), n));
            g.sampling_mode(SamplingMode::Flat);
            g.throughput(criterion::Throughput::Elements(n as u64));
            for stage in stages {
                g.bench_function(BenchmarkId::new("stage", stage.name()), |b| {
                    b.iter_custom(|iters| {
                        let mut t = Duration::ZERO;
                        for _ in 0..iters {
                            let m = lot::triangulate(black_box(&points), &params).unwrap();
                            t += m
                                .summary
                                .stage_times
                                .iter()
                                .filter(|s| s.0 == stage)
                                .map(|s| s.1)
                                .sum();
                        }
                        t
                    })
                });
            }
            g.bench_function(BenchmarkId::new("pipeline", "triangulate"), |b| {
                b.iter(|| lot::triangulate(black_box(&points), &params).unwrap())
            });
            g.finish();
            if !full {
                let s = &probe.summary;
                assert!(
                    s.triangles > n,
                    "{} {n}: only {} triangles",
                    shape.name(),
                    s.triangles
                );
            }
        }
    }
    c.final_summary();
}
