//! `lot`: the command line over the library. A thin shell: read the cloud with `lot::io`,
//! triangulate with `lot::triangulate_f64` (double precision, so clouds far from the origin keep
//! their resolution), write the mesh with `lot::io`. Everything it does to files is safe to
//! interrupt: outputs are written to temporary files and renamed at the very end, and nothing is
//! ever written over the input.

use clap::{Parser, ValueEnum};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use lot::io::{MeshFormat, PointCloud, ReadOptions, WriteOptions, atomic::AtomicFile};
use lot::{Params, PointStatus, Stage, Triangulation};
use std::ffi::OsString;
use std::io::{IsTerminal, Write};
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::{Duration, Instant};

/// Exit codes, distinct per kind of failure so scripts can tell them apart.
mod exit {
    /// Bad command line or parameter value (also what clap uses).
    pub const USAGE: u8 = 2;
    /// The input file could not be read or is malformed.
    pub const INPUT: u8 = 3;
    /// The triangulator refused the cloud (too few points, collinear, non-finite, ...).
    pub const TRIANGULATION: u8 = 4;
    /// An output file could not be written (no partial file is left).
    pub const OUTPUT: u8 = 5;
    /// Interrupted by SIGINT or SIGTERM (128 + SIGINT, as a shell reports it); nothing written.
    pub const INTERRUPTED: u8 = 130;
}

/// Set by the SIGINT/SIGTERM handler. The triangulation polls it through its progress callback
/// (and cancels within ~50 ms); the writer checks it before renaming its temporary files into
/// place, so an interrupted run leaves neither a partial output nor a stray temporary file.
static INTERRUPTED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

fn interrupted() -> bool {
    INTERRUPTED.load(std::sync::atomic::Ordering::Relaxed)
}

fn interrupted_failure() -> Failure {
    fail(
        exit::INTERRUPTED,
        "interrupted; nothing written".to_string(),
    )
}

/// Progress appears only for runs longer than this, so quick runs stay quiet.
const PROGRESS_DELAY: Duration = Duration::from_secs(1);

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum FormatArg {
    Ply,
    Obj,
    Off,
    Stl,
}

impl From<FormatArg> for MeshFormat {
    fn from(f: FormatArg) -> MeshFormat {
        match f {
            FormatArg::Ply => MeshFormat::Ply,
            FormatArg::Obj => MeshFormat::Obj,
            FormatArg::Off => MeshFormat::Off,
            FormatArg::Stl => MeshFormat::Stl,
        }
    }
}

const ABOUT: &str = "Triangulate an unorganized 3D point cloud into a manifold triangle mesh \
                     (local optimum triangulation).";

const AFTER_HELP: &str = "\
Input formats: PLY (ASCII, binary little/big endian; x y z of any type, normals and colours \
carried to a PLY output), XYZ/PTS/ASC/TXT/CSV text (x y z first, extra columns ignored), OBJ \
(v lines). A file starting with `ply` is read as PLY whatever its name.

The output's vertices are all the input points, in input order; the triangles index them. \
Outputs are written to a temporary file and renamed when complete: a failed run leaves no \
partial file, and lot refuses to write over its input.

Exit codes: 0 success, 2 usage or invalid parameter, 3 input file unreadable or malformed, \
4 triangulation failed, 5 output not written, 130 interrupted (SIGINT or SIGTERM: the run \
cancels and writes nothing).";

/// The command line. Defaults of the triangulation flags come from `lot::Params::default()`.
#[derive(Debug, Parser)]
#[command(name = "lot", version, about = ABOUT, after_help = AFTER_HELP)]
struct Cli {
    /// The point cloud to triangulate.
    input: PathBuf,

    /// Where to write the mesh. Default: next to INPUT, named after it with `_lot` and the
    /// format's extension (scan.xyz -> scan_lot.ply).
    #[arg(short, long, value_name = "OUTPUT")]
    output: Option<PathBuf>,

    /// Output format. Default: from OUTPUT's extension, else PLY.
    #[arg(long, value_enum)]
    format: Option<FormatArg>,

    /// Write ASCII PLY instead of binary little endian.
    #[arg(long)]
    ascii: bool,

    /// Neighbours per point (the paper's K).
    #[arg(long, help_heading = "Triangulation", default_value_t = Params::default().k)]
    k: usize,

    /// Largest angle between a new triangle's normal and its neighbour's, in degrees.
    #[arg(long, help_heading = "Triangulation", value_name = "DEGREES",
          default_value_t = Params::default().max_normal_angle_deg)]
    max_normal_angle: f32,

    /// Smallest distance of a new point to the edge, as a multiple of the edge's length.
    #[arg(long, help_heading = "Triangulation", value_name = "RATIO",
          default_value_t = Params::default().min_edge_distance_ratio)]
    min_edge_distance: f32,

    /// Largest distance of a new point to the edge, as a multiple of the edge's length.
    #[arg(long, help_heading = "Triangulation", value_name = "RATIO",
          default_value_t = Params::default().max_edge_distance_ratio)]
    max_edge_distance: f32,

    /// Points closer than this fraction of their local spacing are merged as duplicates.
    #[arg(long, help_heading = "Triangulation", value_name = "FRACTION",
          default_value_t = Params::default().duplicate_tolerance)]
    duplicate_tolerance: f32,

    /// Close holes bounded by at most this many edges.
    #[arg(long, help_heading = "Triangulation", value_name = "EDGES",
          default_value_t = Params::default().max_hole_edges)]
    max_hole_edges: usize,

    /// Grow a single front, as in the paper (by default lot seeds again from unused points).
    #[arg(long, help_heading = "Triangulation")]
    no_reseed: bool,

    /// Worker threads; 0 means all cores. The mesh does not depend on it.
    #[arg(long, help_heading = "Triangulation", default_value_t = Params::default().threads)]
    threads: usize,

    /// Refuse clouds with more points than this; 0 means no limit.
    #[arg(long, help_heading = "Triangulation", value_name = "N",
          default_value_t = Params::default().max_points)]
    max_points: usize,

    /// Denoise a raw multi-scan cloud first: leave off-surface outliers out and thin overlapping
    /// scans to one layer (points are chosen, never moved; off by default).
    #[arg(long, help_heading = "Triangulation")]
    denoise: bool,

    /// No progress bar and no summary line (errors are still reported).
    #[arg(short, long, help_heading = "Reporting")]
    quiet: bool,

    /// Print counts and the time of every stage (on stdout; on stderr with --json).
    #[arg(long, help_heading = "Reporting")]
    stats: bool,

    /// Print the counts and times as one JSON object on stdout.
    #[arg(long, help_heading = "Reporting")]
    json: bool,

    /// Also write what became of each point: line i+1 is point i, `used`, `duplicate J` (merged
    /// into point J), `unused`, or with --denoise `outlier` or `thinned J` (point J was kept).
    #[arg(long, help_heading = "Reporting", value_name = "FILE")]
    status: Option<PathBuf>,
}

/// The triangulation flag of each `Params` field, for messages (and checked by a test to cover
/// every field).
const FLAGS: &[(&str, &str)] = &[
    ("k", "--k"),
    ("max_normal_angle_deg", "--max-normal-angle"),
    ("min_edge_distance_ratio", "--min-edge-distance"),
    ("max_edge_distance_ratio", "--max-edge-distance"),
    ("duplicate_tolerance", "--duplicate-tolerance"),
    ("max_hole_edges", "--max-hole-edges"),
    ("reseed", "--no-reseed"),
    ("threads", "--threads"),
    ("max_points", "--max-points"),
    ("denoise", "--denoise"),
];

fn flag_of(field: &str) -> &str {
    FLAGS
        .iter()
        .find(|(f, _)| *f == field)
        .map_or(field, |(_, flag)| flag)
}

impl Cli {
    #[allow(clippy::needless_update)] // the update is for fields Params does not have yet
    fn params(&self) -> Params {
        Params {
            k: self.k,
            max_normal_angle_deg: self.max_normal_angle,
            min_edge_distance_ratio: self.min_edge_distance,
            max_edge_distance_ratio: self.max_edge_distance,
            duplicate_tolerance: self.duplicate_tolerance,
            max_hole_edges: self.max_hole_edges,
            reseed: !self.no_reseed,
            threads: self.threads,
            max_points: self.max_points,
            denoise: self.denoise,
            // Fields added to Params later keep their defaults until they get a flag (the test
            // `every_params_field_has_a_flag` fails meanwhile).
            ..Params::default()
        }
    }
}

/// A failure: the message for stderr and the exit code.
struct Failure {
    code: u8,
    message: String,
}

fn fail(code: u8, message: impl Into<String>) -> Failure {
    Failure {
        code,
        message: message.into(),
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    // Without the handler the default action kills the process mid-write, leaving the
    // temporary file. A second signal changes nothing: the cancel or the write ends soon.
    if let Err(e) = ctrlc::set_handler(|| {
        INTERRUPTED.store(true, std::sync::atomic::Ordering::Relaxed);
    }) {
        eprintln!(
            "lot: warning: no interrupt handler ({e}); an interrupted write may leave a temporary file"
        );
    }
    match run(&cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            eprintln!("lot: error: {}", f.message);
            ExitCode::from(f.code)
        }
    }
}

fn parameter_failure(error: &lot::Error) -> Option<Failure> {
    match error {
        lot::Error::InvalidParameter { name, reason } => Some(fail(
            exit::USAGE,
            format!("invalid value for {}: {reason}", flag_of(name)),
        )),
        _ => None,
    }
}

fn run(cli: &Cli) -> Result<(), Failure> {
    let start = Instant::now();
    let params = cli.params();
    if let Err(e) = params.validate() {
        return Err(parameter_failure(&e).unwrap_or_else(|| fail(exit::USAGE, e.to_string())));
    }
    let (output, format) = output_path_and_format(cli)?;
    refuse_overwriting_input(&cli.input, &output, cli.status.as_deref())?;

    let read_options = ReadOptions {
        max_points: (cli.max_points > 0).then_some(cli.max_points),
    };
    let cloud = lot::io::read_points(&cli.input, &read_options)
        .map_err(|e| fail(exit::INPUT, e.to_string()))?;
    let read_time = start.elapsed();

    let mut progress = Progress::new(!cli.quiet, start);
    let result = lot::triangulate_f64(&cloud.positions, &params, &mut |stage, fraction| {
        progress.update(stage, fraction);
        if interrupted() {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    });
    let mesh = result.map_err(|e| {
        progress.clear();
        if interrupted() {
            return interrupted_failure();
        }
        parameter_failure(&e).unwrap_or_else(|| {
            fail(
                exit::TRIANGULATION,
                format!("cannot triangulate {}: {e}", cli.input.display()),
            )
        })
    })?;

    let write_start = Instant::now();
    progress.message("write");
    let written = write_outputs(cli, &output, format, &cloud, &mesh);
    progress.clear();
    written?;
    let write_time = write_start.elapsed();

    let report = Report {
        input: &cli.input,
        output: &output,
        format,
        cloud: &cloud,
        mesh: &mesh,
        denoise: cli.denoise,
        read: read_time,
        write: write_time,
        total: start.elapsed(),
    };
    if cli.json {
        println!("{}", report.json());
    }
    if cli.stats {
        let text = report.human();
        if cli.json {
            eprint!("{text}");
        } else {
            print!("{text}");
        }
    } else if !cli.quiet && !cli.json {
        let s = &mesh.summary;
        eprintln!(
            "lot: wrote {}: {} triangles on {} points, {} boundary loops, {:.2} s",
            output.display(),
            s.triangles,
            s.points,
            s.boundary_loops,
            report.total.as_secs_f64()
        );
    }
    Ok(())
}

/// The output path (given, or derived from the input) and its format.
fn output_path_and_format(cli: &Cli) -> Result<(PathBuf, MeshFormat), Failure> {
    let forced = cli.format.map(MeshFormat::from);
    match &cli.output {
        Some(path) => {
            let format = match (forced, path.extension()) {
                (Some(f), _) => f,
                (None, None) => MeshFormat::Ply,
                (None, Some(ext)) => MeshFormat::from_path(path).ok_or_else(|| {
                    fail(
                        exit::USAGE,
                        format!(
                            "cannot tell the mesh format of {} from its extension `.{}`: \
                             use --format ply|obj|off|stl",
                            path.display(),
                            ext.to_string_lossy()
                        ),
                    )
                })?,
            };
            Ok((path.clone(), format))
        }
        None => {
            let format = forced.unwrap_or(MeshFormat::Ply);
            let stem = cli.input.file_stem().ok_or_else(|| {
                fail(
                    exit::USAGE,
                    format!("{} names no file", cli.input.display()),
                )
            })?;
            let mut name = OsString::from(stem);
            name.push("_lot.");
            name.push(format.extension());
            Ok((cli.input.with_file_name(name), format))
        }
    }
}

/// A path with its folder resolved (symbolic links, `..`), for comparing files that may not exist
/// yet; an existing file is resolved whole.
fn resolved(path: &Path) -> PathBuf {
    if let Ok(p) = std::fs::canonicalize(path) {
        return p;
    }
    let folder = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    match (std::fs::canonicalize(folder), path.file_name()) {
        (Ok(folder), Some(name)) => folder.join(name),
        _ => path.to_path_buf(),
    }
}

/// Whether two paths name the same existing file (also through hard links on Unix).
#[cfg(unix)]
fn same_inode(a: &Path, b: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (std::fs::metadata(a), std::fs::metadata(b)) {
        (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
        _ => false,
    }
}

#[cfg(not(unix))]
fn same_inode(_: &Path, _: &Path) -> bool {
    false
}

fn same_file(a: &Path, b: &Path) -> bool {
    resolved(a) == resolved(b) || same_inode(a, b)
}

fn refuse_overwriting_input(
    input: &Path,
    output: &Path,
    status: Option<&Path>,
) -> Result<(), Failure> {
    let refuse = |what: &str, path: &Path| {
        fail(
            exit::USAGE,
            format!(
                "refusing to write the {what} {} over the input {}",
                path.display(),
                input.display()
            ),
        )
    };
    if same_file(input, output) {
        return Err(refuse("mesh", output));
    }
    if let Some(status) = status {
        if same_file(input, status) {
            return Err(refuse("status", status));
        }
        if same_file(output, status) {
            return Err(fail(
                exit::USAGE,
                format!(
                    "the status file and the mesh are the same file {}",
                    output.display()
                ),
            ));
        }
    }
    Ok(())
}

/// Writes the mesh (and the status file) to temporary files, then renames them: either every
/// output appears, complete, or none does.
fn write_outputs(
    cli: &Cli,
    output: &Path,
    format: MeshFormat,
    cloud: &PointCloud,
    mesh: &Triangulation,
) -> Result<(), Failure> {
    let failed = |path: &Path, e: std::io::Error| {
        fail(
            exit::OUTPUT,
            format!("cannot write {}: {e}", path.display()),
        )
    };
    let options = WriteOptions { ascii: cli.ascii };
    let mut mesh_file = AtomicFile::create(output).map_err(|e| failed(output, e))?;
    lot::io::encode_mesh(&mut mesh_file, format, cloud, &mesh.triangles, &options)
        .map_err(|e| failed(output, e))?;
    let status_file = match &cli.status {
        None => None,
        Some(path) => {
            let mut file = AtomicFile::create(path).map_err(|e| failed(path, e))?;
            write_status(&mut file, &mesh.point_status).map_err(|e| failed(path, e))?;
            Some((file, path))
        }
    };
    if interrupted() {
        return Err(interrupted_failure()); // the uncommitted files remove themselves
    }
    mesh_file.commit().map_err(|e| failed(output, e))?;
    if let Some((file, path)) = status_file {
        file.commit().map_err(|e| failed(path, e))?;
    }
    Ok(())
}

fn write_status(out: &mut impl Write, status: &[PointStatus]) -> std::io::Result<()> {
    for s in status {
        match s {
            PointStatus::Used => out.write_all(b"used\n")?,
            PointStatus::Duplicate(of) => writeln!(out, "duplicate {of}")?,
            PointStatus::Unused => out.write_all(b"unused\n")?,
            PointStatus::Outlier => out.write_all(b"outlier\n")?,
            PointStatus::Thinned(by) => writeln!(out, "thinned {by}")?,
        }
    }
    out.flush()
}

/// The progress bar on stderr: created hidden, shown once the run has lasted
/// [`PROGRESS_DELAY`], and only when stderr is a terminal (indicatif's stderr target also hides
/// itself otherwise).
struct Progress {
    bar: Option<ProgressBar>,
    start: Instant,
    shown: bool,
    stage: Option<Stage>,
}

/// The stages in order, for the `[3/7]` counter.
const STAGES: [Stage; 8] = [
    Stage::Validate,
    Stage::Grid,
    Stage::Neighbours,
    Stage::Duplicates,
    Stage::Denoise,
    Stage::Growth,
    Stage::Holes,
    Stage::Finish,
];

impl Progress {
    fn new(enabled: bool, start: Instant) -> Self {
        let bar = (enabled && std::io::stderr().is_terminal()).then(|| {
            let bar = ProgressBar::with_draw_target(Some(1000), ProgressDrawTarget::hidden());
            let style =
                ProgressStyle::with_template("{msg:<16} [{bar:40}] {percent:>3}%  {elapsed}")
                    .unwrap_or_else(|_| ProgressStyle::default_bar())
                    .progress_chars("=> ");
            bar.set_style(style);
            bar
        });
        Progress {
            bar,
            start,
            shown: false,
            stage: None,
        }
    }

    fn update(&mut self, stage: Stage, fraction: f32) {
        let Some(bar) = &self.bar else { return };
        if !self.shown && self.start.elapsed() >= PROGRESS_DELAY {
            bar.set_draw_target(ProgressDrawTarget::stderr());
            self.shown = true;
        }
        if self.stage != Some(stage) {
            self.stage = Some(stage);
            let n = STAGES.iter().position(|&s| s == stage).map_or(0, |i| i + 1);
            bar.set_message(format!("[{n}/{}] {}", STAGES.len(), stage.name()));
        }
        bar.set_position((fraction.clamp(0.0, 1.0) * 1000.0) as u64);
    }

    fn message(&self, message: &'static str) {
        if let Some(bar) = &self.bar {
            bar.set_position(0);
            bar.set_message(message);
        }
    }

    fn clear(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

/// What `--stats` and `--json` print.
struct Report<'a> {
    input: &'a Path,
    output: &'a Path,
    format: MeshFormat,
    cloud: &'a PointCloud,
    mesh: &'a Triangulation,
    denoise: bool,
    read: Duration,
    write: Duration,
    total: Duration,
}

impl Report<'_> {
    fn angles(&self) -> lot::angles::AngleStats {
        lot::angles::angle_stats(&self.cloud.positions, &self.mesh.triangles)
    }

    fn json(&self) -> String {
        let s = &self.mesh.summary;
        let mut times = serde_json::Map::new();
        times.insert("read".into(), self.read.as_secs_f64().into());
        for (stage, time) in &s.stage_times {
            times.insert(stage.name().into(), time.as_secs_f64().into());
        }
        times.insert("write".into(), self.write.as_secs_f64().into());
        times.insert("total".into(), self.total.as_secs_f64().into());
        let a = self.angles();
        let mut below = serde_json::Map::new();
        for (bin, edge) in lot::angles::MIN_ANGLE_BINS_DEG.iter().enumerate() {
            below.insert(edge.to_string(), a.share_below(bin).into());
        }
        serde_json::json!({
            "input": self.input.to_string_lossy(),
            "output": self.output.to_string_lossy(),
            "format": self.format.extension(),
            "normals": self.cloud.normals.is_some(),
            "colors": self.cloud.colors.is_some(),
            "points": s.points,
            "distinct_points": s.distinct_points,
            "merged_duplicates": s.merged_duplicates,
            "triangles": s.triangles,
            "boundary_loops": s.boundary_loops,
            "components": s.components,
            "seeds": s.seeds,
            "holes_closed": s.holes_closed,
            "unused_points": s.unused_points,
            "outliers": s.outliers,
            "thinned_points": s.thinned_points,
            "min_angle_deg": {
                "mean": a.mean_min_angle_deg,
                "share_below": below,
                "histogram": a.min_angle_histogram,
            },
            "share_max_angle_over_120": a.max_angle_over_120 as f64 / a.triangles.max(1) as f64,
            "seconds": times,
        })
        .to_string()
    }

    fn human(&self) -> String {
        let s = &self.mesh.summary;
        let ms = |d: Duration| format!("{:.1} ms", d.as_secs_f64() * 1e3);
        let mut out = String::new();
        let mut line = |name: &str, value: String| out.push_str(&format!("{name:<18}{value}\n"));
        line("input", self.input.display().to_string());
        line("output", self.output.display().to_string());
        line("points", s.points.to_string());
        line("distinct points", s.distinct_points.to_string());
        line("merged duplicates", s.merged_duplicates.to_string());
        line("triangles", s.triangles.to_string());
        line("boundary loops", s.boundary_loops.to_string());
        line("components", s.components.to_string());
        line("seeds", s.seeds.to_string());
        line("holes closed", s.holes_closed.to_string());
        line("unused points", s.unused_points.to_string());
        if self.denoise {
            line("outliers", s.outliers.to_string());
            line("thinned points", s.thinned_points.to_string());
        }
        let a = self.angles();
        let pct = |x: f64| format!("{:.2}%", 100.0 * x);
        line("min angle mean", format!("{:.1}°", a.mean_min_angle_deg));
        for bin in 0..3 {
            let edge = lot::angles::MIN_ANGLE_BINS_DEG[bin];
            line(&format!("min angle < {edge}°"), pct(a.share_below(bin)));
        }
        let obtuse = a.max_angle_over_120 as f64 / a.triangles.max(1) as f64;
        line("max angle > 120°", pct(obtuse));
        line("time read", ms(self.read));
        for (stage, time) in &s.stage_times {
            line(&format!("time {}", stage.name()), ms(*time));
        }
        line("time write", ms(self.write));
        line("time total", ms(self.total));
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_params_field_has_a_flag() {
        // Params' Debug output names every field: a field added to the library without a flag
        // here fails this test (it keeps its default in the meantime).
        let debug = format!("{:?}", Params::default());
        let inner = debug
            .trim_start_matches("Params {")
            .trim_end_matches('}')
            .to_string();
        for field in inner.split(", ").filter_map(|kv| kv.split(':').next()) {
            let field = field.trim();
            assert!(
                FLAGS.iter().any(|(f, _)| *f == field),
                "Params::{field} has no flag in src/bin/lot.rs"
            );
        }
    }

    #[test]
    fn defaults_come_from_params() {
        let cli = Cli::parse_from(["lot", "in.xyz"]);
        assert_eq!(cli.params(), Params::default());
        let cli = Cli::parse_from(["lot", "in.xyz", "--k", "12", "--no-reseed"]);
        assert_eq!(cli.params().k, 12);
        assert!(!cli.params().reseed);
    }

    #[test]
    fn default_output_is_named_after_the_input() {
        let cli = Cli::parse_from(["lot", "dir/scan.xyz"]);
        let (path, format) = output_path_and_format(&cli).ok().unwrap();
        assert_eq!(path, Path::new("dir/scan_lot.ply"));
        assert_eq!(format, MeshFormat::Ply);
        let cli = Cli::parse_from(["lot", "scan.ply", "--format", "stl"]);
        let (path, _) = output_path_and_format(&cli).ok().unwrap();
        assert_eq!(path, Path::new("scan_lot.stl"));
        let cli = Cli::parse_from(["lot", "scan.ply", "-o", "m.OBJ"]);
        assert_eq!(
            output_path_and_format(&cli).ok().unwrap().1,
            MeshFormat::Obj
        );
        let cli = Cli::parse_from(["lot", "scan.ply", "-o", "m.xyz"]);
        assert!(output_path_and_format(&cli).is_err());
    }

    #[test]
    fn the_command_line_is_well_formed() {
        use clap::CommandFactory;
        Cli::command().debug_assert();
    }
}
