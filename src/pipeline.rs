//! The whole run, stage by stage: validate and centre, merge exact duplicates, build the grid,
//! find neighbours, merge near duplicates (and mesh the rest as a cloud of its own if any
//! merged), grow from seeds, close holes, orient and count.

use crate::cloud::{self, PointSource};
use crate::front::Builder;
use crate::grid::Grid;
use crate::knn::{self, NONE};
use crate::progress::{Reporter, Stage};
use crate::rules::Rules;
use crate::unionfind::UnionFind;
use crate::{Error, Params, PointStatus, Summary, Triangulation};
use crate::{dedup, denoise, flips, holes, seed, tiles, topology};
use glam::{DVec3, Vec3};
use std::ops::ControlFlow;
use std::time::Instant;

pub(crate) fn run(
    source: &dyn PointSource,
    params: &Params,
    progress: &mut dyn FnMut(Stage, f32) -> ControlFlow<()>,
) -> Result<Triangulation, Error> {
    params.validate()?;
    if params.max_points > 0 && source.len() > params.max_points {
        return Err(Error::TooManyPoints {
            points: source.len(),
            limit: params.max_points,
        });
    }
    let workers = Workers::new(params.threads)?;
    run_stages(source, params, &workers, progress)
}

/// The threads the parallel stages run on: the global rayon pool, or a pool of the size the
/// caller asked for. The progress callback is not `Send`, so the stages stay on the caller's
/// thread and hand their parallel loops to the pool one at a time.
pub(crate) struct Workers(Option<rayon::ThreadPool>);

impl Workers {
    pub(crate) fn new(threads: usize) -> Result<Workers, Error> {
        if threads == 0 {
            return Ok(Workers(None));
        }
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map(|p| Workers(Some(p)))
            .map_err(|e| Error::Internal(format!("cannot start {threads} threads: {e}")))
    }

    pub(crate) fn run<R: Send>(&self, f: impl FnOnce() -> R + Send) -> R {
        match &self.0 {
            Some(pool) => pool.install(f),
            None => f(),
        }
    }
}

/// Times each stage into the summary.
struct Clock {
    times: Vec<(Stage, std::time::Duration)>,
    at: Instant,
}

impl Clock {
    fn lap(&mut self, stage: Stage) {
        let now = Instant::now();
        self.times.push((stage, now - self.at));
        self.at = now;
    }
}

/// Turns the patches that face against the patches beside them, and grows the fronts again.
///
/// A seed with no meshed neighbour guesses its orientation (away from its neighbours'
/// centroid, which on an open sheet is a coin toss), and a patch seeded where the fronts around
/// could not reach — the sparse side of a density jump, say — meets them along a seam. Facing
/// the other way, the two fronts there run side by side in the same direction and no triangle
/// can join them: the sheet stays in two pieces, one upside down (a terrain whose density
/// falls 1:300 across it: a patch of 1045 triangles turned against the other 109,332). The
/// tiles' votes (`tiles::orient_consistently`) settle it: each patch is turned to agree with
/// the largest of its group, the mesh is made again from the triangles, and the front edges
/// at and beside the turned patches grown again (growing every front edge again cost the raw
/// bunny scans 1.7 s more growth, for 6 loops more). A simulated terrestrial scan comes out in one
/// piece instead of two; the raw bunny scans 23 → 18 components, 1213 → 1209 loops. Where
/// nothing is turned (most clouds) the cost is one vote over the front.
fn turn_opposed_patches(
    b: &mut Builder,
    separated: &crate::layers::Separated,
    rep: &mut Reporter,
    alive_count: usize,
) -> Result<(), Error> {
    let n = b.pos.len() as u32;
    let front: Vec<u32> = (0..n).filter(|&v| b.mesh.on_front(v)).collect();
    if front.is_empty() {
        return Ok(());
    }
    let mut tris: Vec<[u32; 3]> = b
        .mesh
        .tris
        .iter()
        .copied()
        .filter(|t| t[0] != NONE)
        .collect();
    let turned =
        tiles::orient_consistently(&mut tris, &front, b.pos, b.nbrs, separated, &mut || {
            rep.tick(Stage::Growth, 0.95)
        })?;
    if !turned.contains(&true) {
        return Ok(());
    }
    b.restart_from(&tris, &turned, rep, 0.95)?;
    drop(tris);
    b.follow_the_front(true);
    b.grow_all_passes(rep, alive_count)?;
    b.follow_the_front(false);
    Ok(())
}

fn run_stages(
    source: &dyn PointSource,
    params: &Params,
    workers: &Workers,
    progress: &mut dyn FnMut(Stage, f32) -> ControlFlow<()>,
) -> Result<Triangulation, Error> {
    let mut rep = Reporter::new(progress);
    let mut clock = Clock {
        times: Vec::new(),
        at: Instant::now(),
    };
    let n = source.len();

    rep.force(Stage::Validate, 0.0)?;
    let cloud = workers.run(|| cloud::load(source))?;
    rep.tick(Stage::Validate, 0.5)?;
    let first = workers.run(|| dedup::exact(&cloud.positions));
    rep.tick(Stage::Validate, 0.9)?;
    let distinct: Vec<u32> = (0..n as u32).filter(|&i| first[i as usize] == i).collect();
    if distinct.len() < 3 {
        return Err(Error::TooFewPoints {
            points: n,
            distinct: distinct.len(),
        });
    }
    clock.lap(Stage::Validate);

    rep.force(Stage::Grid, 0.0)?;
    let spread: Vec<Vec3> = distinct
        .iter()
        .map(|&i| cloud.positions[i as usize])
        .collect();
    let scale = cloud.scale;
    drop(cloud);
    let target = (params.k as f32).max(4.0);
    let mut grid = workers.run(|| Grid::build(&spread, target));
    // Internal numbering follows the grid, so neighbours are near in memory too.
    rep.tick(Stage::Grid, 0.6)?;
    let perm = grid.renumber();
    let pos: Vec<Vec3> = perm.iter().map(|&j| spread[j as usize]).collect();
    let caller: Vec<u32> = perm.iter().map(|&j| distinct[j as usize]).collect();
    drop(spread);
    clock.lap(Stage::Grid);

    rep.force(Stage::Neighbours, 0.0)?;
    let mut nbrs = knn::compute(&pos, &grid, params.k, workers, &mut rep)?;
    crate::scan_lines::widen_line_rows(&pos, &grid, &mut nbrs, workers, &mut rep)?;
    let tiles = grid.tiles(tiles::TILE_POINTS);
    drop(grid);
    clock.lap(Stage::Neighbours);

    rep.force(Stage::Duplicates, 0.0)?;
    let merged = workers.run(|| dedup::near(&pos, &nbrs, &caller, params.duplicate_tolerance));
    let alive: Vec<bool> = merged.iter().map(|&m| m == NONE).collect();
    let alive_count = alive.iter().filter(|&&a| a).count();
    if alive_count < 3 {
        return Err(Error::TooFewPoints {
            points: n,
            distinct: alive_count,
        });
    }
    if collinear(&pos, &alive) {
        return Err(Error::Collinear {
            distinct: alive_count,
        });
    }
    clock.lap(Stage::Duplicates);
    if alive_count < pos.len() {
        // The merged points still hold places in their neighbours' rows: a cloud whose every
        // point has a near twin (two exports of one scan) would be meshed with half of k. The
        // survivors are meshed as a cloud of their own instead, their rows found among them.
        let survivors: Vec<u32> = caller
            .iter()
            .zip(&merged)
            .filter(|&(_, &m)| m == NONE)
            .map(|(&c, _)| c)
            .collect();
        let before = FirstRun {
            first: &first,
            caller: &caller,
            merged: &merged,
            times: clock.times,
        };
        return mesh_survivors(source, params, workers, progress, before, survivors);
    }

    if params.denoise {
        rep.force(Stage::Denoise, 0.0)?;
        let verdicts = workers.run(|| denoise::select(&pos, &nbrs, &alive));
        clock.lap(Stage::Denoise);
        let before = FirstRun {
            first: &first,
            caller: &caller,
            merged: &merged,
            times: clock.times,
        };
        return mesh_denoised(source, params, workers, progress, before, &verdicts);
    }

    rep.force(Stage::Growth, 0.0)?;
    // Two sheets closer than the spacing share neighbourhoods: split them so that no edge
    // joins them (after denoising, which reads the layers of overlapping scans as noise).
    // Each point's k-nearest radius before the split takes other layers out of its row: the
    // scale of the densest layer around it, against which a triangle counts as long (see
    // `long_triangles`).
    let reach: Vec<f32> = (0..pos.len() as u32)
        .map(|i| nbrs.radius2_of(i, &pos).sqrt())
        .collect();
    let separated = crate::layers::split_layers(&pos, &mut nbrs, &alive, workers, &mut || {
        rep.tick(Stage::Growth, 0.0)
    })?;
    let rules = Rules::from_params(params);
    // The intersection guard decides on the caller's own coordinates (see `Builder::exact`).
    let exact: Vec<glam::DVec3> = caller
        .iter()
        .map(|&c| glam::DVec3::from_array(source.point(c as usize).map(|x| scale.apply(x))))
        .collect();
    let mut b = Builder::new(&pos, &exact, &nbrs, &alive, rules);
    b.index_long_triangles(reach);
    b.keep_apart(&separated, 0);
    b.hole_edges = params.max_hole_edges;
    let mut seeds = 0usize;
    // The paper's single front (no re-seeding) is grown as one; otherwise the tiles first, in
    // parallel, then the seams between them from the front their union leaves.
    if params.reseed && tiles.len() > 1 {
        let grown = tiles::grow_tiles(
            &tiles,
            &tiles::Points {
                pos: &pos,
                exact: &exact,
                nbrs: &nbrs,
                alive: &alive,
                separated: &separated,
            },
            params,
            workers,
            &mut rep,
        )?;
        seeds += grown.seeds;
        b.insert_grown(&grown.triangles, &mut rep, 0.9)?;
        drop(grown);
        rep.tick(Stage::Growth, 0.9)?;
        b.follow_the_front(true);
        b.grow_all_passes(&mut rep, alive_count)?;
        b.follow_the_front(false);
    }
    // Seeds in the paper's distance band first, over the whole cloud; then, where no front
    // reached, the stretched seeds of a sampling too anisotropic for the band (see
    // `seed::try_stretched_seed`).
    let order = workers.run(|| seed::seed_order(&pos));
    let seeders: [fn(&mut Builder, u32) -> bool; 2] = [seed::try_seed, seed::try_stretched_seed];
    'sweeps: for seeder in seeders {
        for (visited, &p1) in order.iter().enumerate() {
            if visited % 1024 == 0 {
                rep.tick(
                    Stage::Growth,
                    (b.mesh.tris.len() / 2) as f32 / alive_count as f32,
                )?;
            }
            if !alive[p1 as usize] || b.mesh.in_mesh(p1) {
                continue;
            }
            if seeder(&mut b, p1) {
                seeds += 1;
                b.grow_all_passes(&mut rep, alive_count)?;
                if !params.reseed {
                    break 'sweeps;
                }
            }
        }
    }
    if params.reseed {
        turn_opposed_patches(&mut b, &separated, &mut rep, alive_count)?;
    }
    clock.lap(Stage::Growth);

    rep.force(Stage::Holes, 0.0)?;
    // Islands the front grew wrong side out are regrown before any hole is filled.
    crate::islands::turn_islands_over(&mut b, &mut rep)?;
    let holes_closed = holes::close_all(&mut b, params.max_hole_edges, &mut rep)?;
    // A point put in can leave a neighbour it was in the way of standing over the mesh.
    for _ in 0..COVERED_PASSES {
        if crate::covered::insert_covered_points(&mut b, &mut rep)? == 0 {
            break;
        }
    }
    flips::improve_angles(&mut b, workers, &mut rep)?;
    clock.lap(Stage::Holes);

    rep.force(Stage::Finish, 0.0)?;
    let loops = holes::front_loops(&b);
    let boundary_loops = loops.len();
    let mut tris = b.mesh.live_triangles();
    // The mesh, the neighbour rows and the exact coordinates are done with: over half of the
    // run's memory, freed before the output is built beside what is left (the run's peak was
    // here, 1M points: ~450 bytes per point).
    drop(b);
    drop(nbrs);
    drop(exact);
    drop(separated);
    rep.tick(Stage::Finish, 0.2)?;
    let components = orient_components_outward(&pos, &mut tris, &loops);
    rep.tick(Stage::Finish, 0.5)?;
    debug_assert!(
        topology::analyze(pos.len(), &tris).is_clean(),
        "the front lost its manifold guarantee"
    );
    let mut used = vec![false; pos.len()];
    for t in &tris {
        for &v in t {
            used[v as usize] = true;
        }
    }
    let triangles: Vec<[u32; 3]> = tris.iter().map(|t| t.map(|v| caller[v as usize])).collect();
    rep.tick(Stage::Finish, 0.8)?;
    let status = caller_status(n, &first, &caller, &merged, |i| {
        if used[i] {
            PointStatus::Used
        } else {
            PointStatus::Unused
        }
    });
    clock.lap(Stage::Finish);
    rep.force(Stage::Finish, 1.0)?;
    let mut summary = Summary {
        points: n,
        triangles: triangles.len(),
        boundary_loops,
        components,
        seeds,
        holes_closed,
        stage_times: clock.times,
        ..Summary::default()
    };
    count_statuses(&mut summary, &status);
    Ok(Triangulation {
        triangles,
        point_status: status,
        summary,
    })
}

/// What the first stages left for a second run on some of the points: the duplicate maps
/// (internal indices) and the time spent so far.
struct FirstRun<'a> {
    first: &'a [u32],
    caller: &'a [u32],
    merged: &'a [u32],
    times: Vec<(Stage, std::time::Duration)>,
}

/// A run of all the stages on some of the caller's points, as a cloud of their own, mapped
/// back to caller indices: its triangles, and what it made of each of those points (indexed by
/// caller point; the others are not looked at).
struct SubsetRun {
    triangles: Vec<[u32; 3]>,
    status: Vec<PointStatus>,
    summary: Summary,
}

fn run_on_subset(
    source: &dyn PointSource,
    mut kept: Vec<u32>,
    params: &Params,
    workers: &Workers,
    progress: &mut dyn FnMut(Stage, f32) -> ControlFlow<()>,
) -> Result<SubsetRun, Error> {
    kept.sort_unstable();
    let inner = run_stages(&Subset { source, ids: &kept }, params, workers, progress)?;
    let to_caller = |s: u32| kept[s as usize];
    let mut status = vec![PointStatus::Unused; source.len()];
    for (&c, &st) in kept.iter().zip(&inner.point_status) {
        status[c as usize] = match st {
            PointStatus::Duplicate(s) => PointStatus::Duplicate(to_caller(s)),
            PointStatus::Thinned(s) => PointStatus::Thinned(to_caller(s)),
            other => other,
        };
    }
    let triangles = inner.triangles.iter().map(|t| t.map(to_caller)).collect();
    Ok(SubsetRun {
        triangles,
        status,
        summary: inner.summary,
    })
}

/// The caller's triangulation from a second run: the first run's times added to the second's
/// (one time per stage), the statuses counted anew.
fn finish_second_run(
    n: usize,
    first_times: Vec<(Stage, std::time::Duration)>,
    second: SubsetRun,
    status: Vec<PointStatus>,
) -> Triangulation {
    let mut stage_times = first_times;
    for (stage, t) in second.summary.stage_times {
        match stage_times.iter_mut().find(|(s, _)| *s == stage) {
            Some((_, sum)) => *sum += t,
            None => stage_times.push((stage, t)),
        }
    }
    let mut summary = Summary {
        points: n,
        stage_times,
        ..second.summary
    };
    count_statuses(&mut summary, &status);
    Triangulation {
        triangles: second.triangles,
        point_status: status,
        summary,
    }
}

/// Meshes the points left after merging near duplicates (`survivors`, caller indices), as a
/// cloud of their own. Its near-duplicate tolerance is 0: the survivors are sparser than the
/// cloud, so the same fraction of their spacing would merge points that are not duplicates at
/// the cloud's density (and each run would widen it again).
fn mesh_survivors(
    source: &dyn PointSource,
    params: &Params,
    workers: &Workers,
    progress: &mut dyn FnMut(Stage, f32) -> ControlFlow<()>,
    d: FirstRun,
    survivors: Vec<u32>,
) -> Result<Triangulation, Error> {
    let n = source.len();
    let inner_params = Params {
        duplicate_tolerance: 0.0,
        max_points: 0,
        ..params.clone()
    };
    let second = run_on_subset(source, survivors, &inner_params, workers, progress)?;
    let status = caller_status(n, d.first, d.caller, d.merged, |i| {
        second.status[d.caller[i] as usize]
    });
    Ok(finish_second_run(n, d.times, second, status))
}

/// Meshes the points the denoising step kept, as a cloud of their own (so their neighbourhoods
/// are found among kept points only), and maps the result back to the caller's points. No
/// point was merged as a near duplicate by then (see `mesh_survivors`).
fn mesh_denoised(
    source: &dyn PointSource,
    params: &Params,
    workers: &Workers,
    progress: &mut dyn FnMut(Stage, f32) -> ControlFlow<()>,
    d: FirstRun,
    verdicts: &[denoise::Verdict],
) -> Result<Triangulation, Error> {
    let n = source.len();
    let kept: Vec<u32> = verdicts
        .iter()
        .zip(d.caller)
        .filter(|(v, _)| **v == denoise::Verdict::Keep)
        .map(|(_, &c)| c)
        .collect();
    let plain = Params {
        denoise: false,
        max_points: 0,
        ..params.clone()
    };
    let second = run_on_subset(source, kept, &plain, workers, progress)?;
    // What the second run made of a kept point (internal index). It does not denoise, so it
    // reports only Used, Unused and Duplicate.
    let kept_status = |i: u32| second.status[d.caller[i as usize] as usize];
    let status = caller_status(n, d.first, d.caller, d.merged, |i| match verdicts[i] {
        denoise::Verdict::Outlier => PointStatus::Outlier,
        // The kept point stands for it — or, if the second run merged that one as a near
        // duplicate (the kept points are sparser, so their tolerance is wider), its
        // representative.
        denoise::Verdict::Covered(j) => match kept_status(j) {
            PointStatus::Duplicate(r) => PointStatus::Thinned(r),
            _ => PointStatus::Thinned(d.caller[j as usize]),
        },
        denoise::Verdict::Keep => kept_status(i as u32),
    });
    Ok(finish_second_run(n, d.times, second, status))
}

/// The points of `source` listed in `ids`, as a cloud of their own.
struct Subset<'a> {
    source: &'a dyn PointSource,
    ids: &'a [u32],
}

impl PointSource for Subset<'_> {
    fn len(&self) -> usize {
        self.ids.len()
    }
    fn point(&self, i: usize) -> [f64; 3] {
        self.source.point(self.ids[i] as usize)
    }
}

/// The status of every caller point: exact duplicates (`first`) and near duplicates (`merged`,
/// internal indices) point at their representative, the rest get `meshed(internal index)`.
fn caller_status(
    n: usize,
    first: &[u32],
    caller: &[u32],
    merged: &[u32],
    meshed: impl Fn(usize) -> PointStatus,
) -> Vec<PointStatus> {
    let mut status = vec![PointStatus::Unused; n];
    for (i, &c) in caller.iter().enumerate() {
        status[c as usize] = if merged[i] != NONE {
            PointStatus::Duplicate(caller[merged[i] as usize])
        } else {
            meshed(i)
        };
    }
    for i in 0..n {
        let f = first[i] as usize;
        if f != i {
            status[i] = match status[f] {
                PointStatus::Duplicate(r) => PointStatus::Duplicate(r),
                _ => PointStatus::Duplicate(f as u32),
            };
        }
    }
    status
}

/// Fills the summary's per-status counts from the statuses.
fn count_statuses(summary: &mut Summary, status: &[PointStatus]) {
    let count = |f: fn(&PointStatus) -> bool| status.iter().filter(|s| f(s)).count();
    summary.merged_duplicates = count(|s| matches!(s, PointStatus::Duplicate(_)));
    summary.distinct_points = status.len() - summary.merged_duplicates;
    summary.unused_points = count(|s| matches!(s, PointStatus::Unused));
    summary.outliers = count(|s| matches!(s, PointStatus::Outlier));
    summary.thinned_points = count(|s| matches!(s, PointStatus::Thinned(_)));
}

/// Whether all live points lie on one line, up to the rounding of their own f32 coordinates
/// (not a fraction of the extent: one far outlier must not make a sphere "collinear", nor a
/// far second object the first).
fn collinear(pos: &[Vec3], alive: &[bool]) -> bool {
    // In f64: a far outlier's squared distance overflows f32, and an infinite rounding bound
    // would call any cloud collinear.
    let live = || {
        pos.iter()
            .zip(alive)
            .filter(|(_, a)| **a)
            .map(|(p, _)| p.as_dvec3())
    };
    let Some(p0) = live().next() else { return true };
    let p1 = live()
        .max_by(|a, b| a.distance_squared(p0).total_cmp(&b.distance_squared(p0)))
        .unwrap_or(p0);
    let axis = p1 - p0;
    let len = axis.length();
    if len == 0.0 {
        return true;
    }
    let dir = axis / len;
    // How far off the line the rounding of point q's coordinates can move it: coordinate i
    // is off by up to eps·|q_i|, of which only the part across the line counts (a far point
    // along the line, at x = 1e7, is off by a whole unit in x and by nothing across). By the
    // triangle inequality over the axes, at most Σ eps·|q_i|·√(1 − dir_i²).
    let across = DVec3::ONE - dir * dir;
    let across = DVec3::new(
        across.x.max(0.0).sqrt(),
        across.y.max(0.0).sqrt(),
        across.z.max(0.0).sqrt(),
    );
    let off = |q: DVec3| f32::EPSILON as f64 * q.abs().dot(across);
    // The line is as uncertain as its two points, weighed by where along it a point falls (a
    // far outlier as p1 tilts it by no more than its rounding over its distance).
    live().all(|p| {
        let d = p - p0;
        let t = d.dot(dir) / len;
        let line = (1.0 - t).abs() * off(p0) + t.abs() * off(p1);
        (d - dir * d.dot(dir)).length() <= 16.0 * (off(p) + line)
    })
}

/// Most sweeps over the free points the mesh passes over: one put in can leave a neighbour
/// it stood in the way of over the mesh (raw bunny scans: a second sweep puts 58 more in, of
/// those the fold repairs leave out; a third, next to none).
const COVERED_PASSES: usize = 3;

/// A component with holes faces outward when the holes' caps (fans from each loop's centroid)
/// are at most this share of its area: a closed surface with a few gaps (a thin plate whose
/// corners stayed open, a scan with holes in it) has an inside all the same.
const NEARLY_CLOSED_CAPS: f64 = 0.1;
/// ... and when the volume the caps enclose with it is this many times what the caps
/// themselves add or take (measured from the component's centroid): an open sheet encloses
/// next to nothing, whatever way it faces.
const NEARLY_CLOSED_VOLUME: f64 = 4.0;

/// Flips every component whose enclosed volume is negative, so that closed surfaces and
/// surfaces closed but for a few holes (see `NEARLY_CLOSED_CAPS`) face out; returns the number
/// of components. `loops` are the front loops in front order (the reverse of their triangles'
/// edges). An open surface keeps the orientation the growth gave it.
fn orient_components_outward(pos: &[Vec3], tris: &mut [[u32; 3]], loops: &[Vec<u32>]) -> usize {
    let n = pos.len();
    let mut sets = UnionFind::new(n);
    for t in tris.iter() {
        sets.union(t[0], t[1]);
        sets.union(t[1], t[2]);
    }
    // Components numbered in order of their first triangle; the sums below are kept per
    // component, not per point (a cloud of ten million points has a few hundred at most).
    let mut number = vec![NONE; n];
    let mut components = 0usize;
    let mut of: Vec<u32> = Vec::with_capacity(tris.len());
    for t in tris.iter() {
        let r = sets.find(t[0]) as usize;
        if number[r] == NONE {
            number[r] = components as u32;
            components += 1;
        }
        of.push(number[r]);
    }
    #[derive(Clone, Default)]
    struct Sums {
        corners: glam::DVec3,
        count: usize,
        volume: f64,
        area: f64,
        cap_volume: f64,
        cap_area: f64,
        open: bool,
    }
    let mut sums = vec![Sums::default(); components];
    for (t, &c) in tris.iter().zip(&of) {
        let s = &mut sums[c as usize];
        s.corners += t
            .iter()
            .map(|&v| pos[v as usize].as_dvec3())
            .sum::<glam::DVec3>();
        s.count += 3;
    }
    let origins: Vec<glam::DVec3> = sums
        .iter()
        .map(|s| s.corners / s.count.max(1) as f64)
        .collect();
    for (t, &c) in tris.iter().zip(&of) {
        let o = origins[c as usize];
        let [a, b, d] = t.map(|v| pos[v as usize].as_dvec3() - o);
        let s = &mut sums[c as usize];
        s.volume += a.dot(b.cross(d));
        s.area += (b - a).cross(d - a).length();
    }
    // The caps: a loop's front edge u → next(u) is its triangle's edge next(u) → u reversed,
    // so the fan (centre, u, next(u)) continues the component's orientation.
    for lp in loops.iter().filter(|lp| !lp.is_empty()) {
        let c = number[sets.find(lp[0]) as usize];
        if c == NONE {
            continue;
        }
        let o = origins[c as usize];
        let s = &mut sums[c as usize];
        s.open = true;
        let at = |v: u32| pos[v as usize].as_dvec3() - o;
        let centre = lp.iter().map(|&v| at(v)).sum::<glam::DVec3>() / lp.len() as f64;
        let mut cap = 0.0;
        for (i, &v) in lp.iter().enumerate() {
            let (u, w) = (at(v), at(lp[(i + 1) % lp.len()]));
            cap += centre.dot(u.cross(w));
            s.cap_area += (u - centre).cross(w - centre).length();
        }
        s.volume += cap;
        s.cap_volume += cap.abs();
    }
    let flip: Vec<bool> = sums
        .iter()
        .map(|s| {
            let nearly_closed = s.cap_area <= NEARLY_CLOSED_CAPS * s.area
                && s.volume.abs() >= NEARLY_CLOSED_VOLUME * s.cap_volume;
            (!s.open || nearly_closed) && s.volume < 0.0
        })
        .collect();
    for (t, &c) in tris.iter_mut().zip(&of) {
        if flip[c as usize] {
            t.swap(1, 2);
        }
    }
    components
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A UV sphere of unit radius facing outward: `rings` rings of `segments` points between
    /// two poles (point 0 the north pole, the last the south one); only the rings down to polar
    /// angle `down_to` (radians) and the faces between them when it stops short of the south.
    fn uv_sphere(rings: usize, segments: usize, down_to: f32) -> (Vec<Vec3>, Vec<[u32; 3]>) {
        let mut pos = vec![Vec3::Z];
        for j in 1..=rings {
            let theta = std::f32::consts::PI * j as f32 / (rings + 1) as f32;
            for i in 0..segments {
                let phi = std::f32::consts::TAU * i as f32 / segments as f32;
                pos.push(Vec3::new(
                    theta.sin() * phi.cos(),
                    theta.sin() * phi.sin(),
                    theta.cos(),
                ));
            }
        }
        pos.push(-Vec3::Z);
        let ring = |j: usize, i: usize| (1 + (j - 1) * segments + i % segments) as u32;
        let mut tris = Vec::new();
        for i in 0..segments {
            tris.push([0, ring(1, i), ring(1, i + 1)]);
        }
        let last = (1..=rings)
            .take_while(|&j| std::f32::consts::PI * j as f32 / (rings + 1) as f32 <= down_to)
            .last()
            .unwrap_or(1);
        for j in 1..last {
            for i in 0..segments {
                tris.push([ring(j, i), ring(j + 1, i), ring(j + 1, i + 1)]);
                tris.push([ring(j, i), ring(j + 1, i + 1), ring(j, i + 1)]);
            }
        }
        if last == rings {
            let south = (pos.len() - 1) as u32;
            for i in 0..segments {
                tris.push([south, ring(rings, i + 1), ring(rings, i)]);
            }
        }
        (pos, tris)
    }

    /// The front loops of a mesh, in front order (each boundary edge of a triangle reversed).
    fn loops_of(n: usize, tris: &[[u32; 3]]) -> Vec<Vec<u32>> {
        let edges: std::collections::HashSet<(u32, u32)> = tris
            .iter()
            .flat_map(|t| (0..3).map(move |i| (t[i], t[(i + 1) % 3])))
            .collect();
        let mut next = vec![NONE; n];
        for &(a, b) in &edges {
            if !edges.contains(&(b, a)) {
                next[b as usize] = a;
            }
        }
        let mut seen = vec![false; n];
        let mut loops = Vec::new();
        for s in 0..n {
            if next[s] == NONE || seen[s] {
                continue;
            }
            let (mut lp, mut v) = (Vec::new(), s as u32);
            while !seen[v as usize] {
                seen[v as usize] = true;
                lp.push(v);
                v = next[v as usize];
            }
            loops.push(lp);
        }
        loops
    }

    fn outward(pos: &[Vec3], tris: &[[u32; 3]]) -> bool {
        tris.iter().all(|t| {
            let [a, b, c] = t.map(|v| pos[v as usize]);
            (b - a).cross(c - a).dot(a + b + c) > 0.0
        })
    }

    fn turned(tris: &[[u32; 3]]) -> Vec<[u32; 3]> {
        tris.iter().map(|t| [t[0], t[2], t[1]]).collect()
    }

    #[test]
    fn a_closed_surface_turned_inward_is_turned_out() {
        let (pos, tris) = uv_sphere(12, 16, std::f32::consts::PI);
        let mut inward = turned(&tris);
        let loops = loops_of(pos.len(), &inward);
        assert!(loops.is_empty());
        assert_eq!(orient_components_outward(&pos, &mut inward, &loops), 1);
        assert!(outward(&pos, &inward));
    }

    #[test]
    fn a_surface_closed_but_for_a_small_hole_is_turned_out() {
        let (pos, tris) = uv_sphere(12, 16, std::f32::consts::PI);
        assert!(outward(&pos, &tris));
        // Without the north pole's fan: a hole of about 1.5% of the sphere's area.
        let mut inward = turned(&tris[16..]);
        let loops = loops_of(pos.len(), &inward);
        assert_eq!(loops.len(), 1);
        orient_components_outward(&pos, &mut inward, &loops);
        assert!(outward(&pos, &inward));
    }

    #[test]
    fn an_open_surface_keeps_its_orientation() {
        // A hemisphere encloses as much as the cap over its rim: it faces either way.
        let (pos, tris) = uv_sphere(11, 16, std::f32::consts::FRAC_PI_2);
        assert!(outward(&pos, &tris));
        let mut inward = turned(&tris);
        let loops = loops_of(pos.len(), &inward);
        assert_eq!(loops.len(), 1);
        orient_components_outward(&pos, &mut inward, &loops);
        assert_eq!(inward, turned(&tris));
    }
}
