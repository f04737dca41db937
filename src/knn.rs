//! The k nearest neighbours of every point, from the hash grid.
//!
//! A query scans shells of cells around the point's cell (Chebyshev rings) until it holds k
//! points and no unscanned cell can hold a nearer one. A query that would visit more than
//! `CELL_BUDGET` cells (a sparse region of a cloud whose density varies a lot) is redone on a
//! grid `COARSEN`× coarser, built once for all such points, so that the cost per point stays
//! bounded whatever the density contrast. Ties are broken by index, so the lists are the same
//! for any thread count.
//!
//! Most queries are answered from the 3×3×3 block of cells around the point's cell, gathered
//! once for all the points of that cell (they are consecutive in grid order): each point then
//! selects its k nearest among the block's points, and the answer is exact when the k-th lies
//! no farther than the block's wall. Only the points where it does not fall back to the shell
//! search.

use crate::Error;
use crate::grid::Grid;
use crate::pipeline::Workers;
use crate::progress::{Reporter, Stage};
use glam::Vec3;
use rayon::prelude::*;

pub(crate) const NONE: u32 = u32::MAX;
const CELL_BUDGET: usize = 343; // a 7×7×7 block
const COARSEN: f32 = 4.0;
const MAX_LEVELS: usize = 12;

/// `k` neighbours per point, nearest first, `NONE`-padded when the cloud has fewer points.
pub(crate) struct Neighbours {
    pub k: usize,
    pub ids: Vec<u32>,
}

impl Neighbours {
    pub(crate) fn of(&self, i: u32) -> &[u32] {
        let s = i as usize * self.k;
        let row = &self.ids[s..s + self.k];
        let len = row.iter().position(|&j| j == NONE).unwrap_or(self.k);
        &row[..len]
    }

    /// The squared distance from point `i` (at `pos[i]`) to the last of its neighbours: its
    /// k-nearest radius², or 0 for an empty row.
    pub(crate) fn radius2_of(&self, i: u32, pos: &[glam::Vec3]) -> f32 {
        self.of(i)
            .last()
            .map_or(0.0, |&j| pos[i as usize].distance_squared(pos[j as usize]))
    }
}

/// The best k (distance², index) pairs of a shell search. Offers below the current k-th go
/// into an unsorted buffer, cut back to the k best by selection whenever it doubles: an
/// insertion into a sorted list costs up to k moves per offer, which at the wide rows'
/// k = 96 was most of their search. `items` holds the answer, sorted, once `finish` is called
/// (or once `query_in_block` fills it directly).
struct Best {
    k: usize,
    items: Vec<(f32, u32)>,
    keys: Vec<u64>,
    /// Every key kept is below it: the k-th best key once k are known.
    bound: u64,
}

impl Best {
    fn new(k: usize) -> Best {
        Best {
            k,
            items: Vec::with_capacity(k),
            keys: Vec::with_capacity(2 * k + 1),
            bound: u64::MAX,
        }
    }
    fn clear(&mut self) {
        self.items.clear();
        self.keys.clear();
        self.bound = u64::MAX;
    }
    /// Keeps the k best keys only, and bounds the next offers by the k-th.
    fn cut(&mut self) {
        if self.keys.len() > self.k {
            self.keys.select_nth_unstable(self.k - 1);
            self.keys.truncate(self.k);
        }
        if self.keys.len() == self.k {
            self.bound = self.keys.iter().copied().max().unwrap_or(u64::MAX);
        }
    }
    fn worst(&mut self) -> f32 {
        self.cut();
        if self.keys.len() < self.k {
            f32::INFINITY
        } else {
            f32::from_bits((self.bound >> 32) as u32)
        }
    }
    fn offer(&mut self, d2: f32, j: u32) {
        let key = distance_key(d2, j);
        if key < self.bound {
            self.keys.push(key);
            if self.keys.len() >= 2 * self.k {
                self.cut();
            }
        }
    }
    /// Sorts the k best into `items`.
    fn finish(&mut self) {
        self.cut();
        self.keys.sort_unstable();
        self.items.clear();
        self.items.extend(
            self.keys
                .iter()
                .map(|&key| (f32::from_bits((key >> 32) as u32), key as u32)),
        );
    }
}

/// The points of the 3×3×3 block of cells around one cell, kept while consecutive queries fall
/// in that cell.
struct Block {
    cell: Option<[i64; 3]>,
    ids: Vec<u32>,
    pts: Vec<Vec3>,
    dist: Vec<u64>,
}

/// Per-worker state of the k-NN pass.
struct Scratch {
    best: Best,
    block: Block,
}

impl Scratch {
    fn new(k: usize) -> Scratch {
        Scratch {
            best: Best::new(k),
            block: Block {
                cell: None,
                ids: Vec::new(),
                pts: Vec::new(),
                dist: Vec::new(),
            },
        }
    }
}

/// A (distance², index) pair as one integer that orders by distance, then by index: a squared
/// distance is never negative, and non-negative floats order as their bit patterns do. Integer
/// keys make the selection below several times cheaper than comparing pairs.
fn distance_key(d2: f32, j: u32) -> u64 {
    (u64::from(d2.to_bits()) << 32) | u64::from(j)
}

/// Answers the query of point `i` from the block around its cell; false when the block cannot
/// prove the answer exact (then `best` is left for the shell search to fill).
fn query_in_block(grid: &Grid, positions: &[Vec3], i: u32, scratch: &mut Scratch) -> bool {
    let p = positions[i as usize];
    let c = grid.cell_of(p);
    let block = &mut scratch.block;
    if block.cell != Some(c) {
        block.cell = Some(c);
        block.ids.clear();
        block.pts.clear();
        for dx in -1..=1i64 {
            for dy in -1..=1i64 {
                for dz in -1..=1i64 {
                    let cell = [
                        c[0].saturating_add(dx),
                        c[1].saturating_add(dy),
                        c[2].saturating_add(dz),
                    ];
                    let run = grid.points_in(cell);
                    block.ids.extend_from_slice(run);
                    block.pts.extend(run.iter().map(|&j| positions[j as usize]));
                }
            }
        }
    }
    let k = scratch.best.k;
    if block.ids.len() <= k {
        return false;
    }
    // Every point outside the block is at least one cell plus the distance to the nearest
    // wall of the point's own cell away: the answer is exact when k points lie within that
    // reach, and no point beyond it can be among them.
    let lo = grid.cell_min(c);
    let s = grid.cell_size();
    let wall = (p - lo).min(lo + Vec3::splat(s) - p).min_element().max(0.0);
    let reach = s + wall;
    let reach2 = reach * reach;
    block.dist.clear();
    block.dist.extend(
        block
            .ids
            .iter()
            .zip(&block.pts)
            .filter(|&(&j, _)| j != i)
            .map(|(&j, q)| (q.distance_squared(p), j))
            .filter(|&(d2, _)| d2 <= reach2)
            .map(|(d2, j)| distance_key(d2, j)),
    );
    if block.dist.len() < k {
        return false;
    }
    block.dist.select_nth_unstable(k - 1);
    let nearest = &mut block.dist[..k];
    nearest.sort_unstable();
    scratch.best.items.clear();
    scratch.best.items.extend(
        nearest
            .iter()
            .map(|&key| (f32::from_bits((key >> 32) as u32), key as u32)),
    );
    true
}

/// Scans shells around point `i`; returns whether the answer is exact within the budget.
fn query(grid: &Grid, positions: &[Vec3], i: u32, best: &mut Best) -> bool {
    best.clear();
    let p = positions[i as usize];
    let c = grid.cell_of(p);
    let lo = grid.cell_min(c);
    let s = grid.cell_size();
    let wall = (p - lo).min(lo + Vec3::splat(s) - p).min_element().max(0.0);
    let mut visited = 0usize;
    let scan = |cell: [i64; 3], best: &mut Best| {
        for &j in grid.points_in(cell) {
            if j != i {
                best.offer(positions[j as usize].distance_squared(p), j);
            }
        }
    };
    let mut r: i64 = 0;
    loop {
        if r == 0 {
            scan(c, best);
            visited += 1;
        } else {
            for dx in -r..=r {
                for dy in -r..=r {
                    let edge = dx.abs() == r || dy.abs() == r;
                    let step = if edge { 1 } else { 2 * r as usize };
                    let mut dz = -r;
                    while dz <= r {
                        scan(
                            [
                                c[0].saturating_add(dx),
                                c[1].saturating_add(dy),
                                c[2].saturating_add(dz),
                            ],
                            best,
                        );
                        visited += 1;
                        dz += step as i64;
                    }
                }
            }
        }
        // Every point not yet seen is at least this far away.
        let reach = r as f32 * s + wall;
        if best.worst() <= reach * reach {
            best.finish();
            return true;
        }
        let next_shell = (2 * r as usize + 3).pow(3) - (2 * r as usize + 1).pow(3);
        if visited + next_shell > CELL_BUDGET {
            best.finish();
            return false;
        }
        r += 1;
    }
}

/// Computes the neighbour lists of all points, reporting progress as it goes. The points are
/// expected in grid order (see `Grid::renumber`), so that consecutive queries touch the same cells.
pub(crate) fn compute(
    positions: &[Vec3],
    grid: &Grid,
    k: usize,
    workers: &Workers,
    reporter: &mut Reporter,
) -> Result<Neighbours, Error> {
    let n = positions.len();
    let k = k.min(n.saturating_sub(1)).max(1);
    let mut ids = vec![NONE; n * k];
    let rows_per_block = (n / 100).clamp(1024, 1 << 16);
    let mut pending: Vec<u32> = Vec::new();
    let mut done = 0usize;

    for (b, block) in ids.chunks_mut(rows_per_block * k).enumerate() {
        let first = b * rows_per_block;
        let incomplete: Vec<u32> = workers.run(|| {
            block
                .par_chunks_mut(k)
                .enumerate()
                .map_init(
                    || Scratch::new(k),
                    |scratch, (r, row)| {
                        let i = (first + r) as u32;
                        let exact = query_in_block(grid, positions, i, scratch)
                            || query(grid, positions, i, &mut scratch.best);
                        fill(&scratch.best, row);
                        if exact { NONE } else { i }
                    },
                )
                .filter(|&i| i != NONE)
                .collect()
        });
        pending.extend(incomplete);
        done += block.len() / k;
        reporter.tick(Stage::Neighbours, done as f32 / n as f32)?;
    }
    // Points whose neighbourhood was too sparse for the budget: coarser grids until exact.
    refine_on_coarser_grids(
        positions,
        grid,
        k,
        pending,
        workers,
        reporter,
        |batch, rows| {
            for (&i, row) in batch.iter().zip(rows.chunks(k)) {
                ids[i as usize * k..(i as usize + 1) * k].copy_from_slice(row);
            }
        },
    )?;
    Ok(Neighbours { k, ids })
}

/// Points queried per batch by `query_batch`: its rows (`m` each) stay a few megabytes,
/// whatever the cloud's size.
const BATCH: usize = 1 << 15;

/// The rows of `m` neighbours of `points` on `grid`, in parallel, into `rows`; returns the
/// points whose search ran out of its cell budget.
fn query_batch(
    positions: &[Vec3],
    grid: &Grid,
    points: &[u32],
    m: usize,
    rows: &mut Vec<u32>,
    workers: &Workers,
) -> Vec<u32> {
    rows.clear();
    rows.resize(points.len() * m, NONE);
    workers.run(|| {
        rows.par_chunks_mut(m)
            .zip(points.par_iter())
            .map_init(
                || Best::new(m),
                |best, (row, &i)| {
                    let exact = query(grid, positions, i, best);
                    fill(best, row);
                    if exact { NONE } else { i }
                },
            )
            .filter(|&i| i != NONE)
            .collect()
    })
}

/// Redoes the queries of `pending` (whose shell search ran out of budget) with `k` neighbours
/// on grids `COARSEN`× coarser each time, until each is exact; hands each batch of points and
/// their rows to `store`.
fn refine_on_coarser_grids(
    positions: &[Vec3],
    grid: &Grid,
    k: usize,
    mut pending: Vec<u32>,
    workers: &Workers,
    reporter: &mut Reporter,
    mut store: impl FnMut(&[u32], &[u32]),
) -> Result<(), Error> {
    let mut cell = grid.cell_size();
    let mut rows = Vec::new();
    for level in 0..MAX_LEVELS {
        if pending.is_empty() {
            break;
        }
        cell *= COARSEN;
        let coarse = workers.run(|| Grid::with_cell_size(positions, grid.origin(), cell));
        let last = level + 1 == MAX_LEVELS || coarse.occupied_cells() <= 1;
        let mut still = Vec::new();
        for batch in pending.chunks(BATCH) {
            let inexact = query_batch(positions, &coarse, batch, k, &mut rows, workers);
            store(batch, &rows);
            if !last {
                still.extend(inexact);
            }
            reporter.tick(Stage::Neighbours, 1.0)?;
        }
        pending = still;
    }
    Ok(())
}

/// The `m` nearest neighbours of each of `points` (nearest first, `NONE`-padded): the wider
/// rows `scan_lines` looks through. They are handed to `store` a batch at a time (the points,
/// then their rows, `m` each); a point whose first answer was not exact is handed again,
/// exact, later: the last row given for a point is its answer.
pub(crate) fn nearest_of(
    positions: &[Vec3],
    grid: &Grid,
    points: &[u32],
    m: usize,
    workers: &Workers,
    reporter: &mut Reporter,
    mut store: impl FnMut(&[u32], &[u32]),
) -> Result<(), Error> {
    let m = m.min(positions.len().saturating_sub(1)).max(1);
    let mut rows = Vec::new();
    let mut pending = Vec::new();
    for batch in points.chunks(BATCH) {
        pending.extend(query_batch(positions, grid, batch, m, &mut rows, workers));
        store(batch, &rows);
        reporter.tick(Stage::Neighbours, 1.0)?;
    }
    refine_on_coarser_grids(positions, grid, m, pending, workers, reporter, store)
}

fn fill(best: &Best, row: &mut [u32]) {
    row.fill(NONE);
    for (slot, &(_, j)) in row.iter_mut().zip(best.items.iter()) {
        *slot = j;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::ops::ControlFlow;

    fn brute(positions: &[Vec3], i: usize, k: usize) -> Vec<u32> {
        let mut all: Vec<(f32, u32)> = (0..positions.len())
            .filter(|&j| j != i)
            .map(|j| (positions[j].distance_squared(positions[i]), j as u32))
            .collect();
        all.sort_by(|a, b| a.partial_cmp(b).unwrap());
        all.truncate(k);
        all.into_iter().map(|e| e.1).collect()
    }

    fn check(positions: &[Vec3], k: usize) {
        let mut grid = Grid::build(positions, (k as f32).max(4.0));
        let positions: Vec<Vec3> = grid.order.iter().map(|&i| positions[i as usize]).collect();
        let perm = grid.renumber();
        let positions = &positions[..];
        let mut cb = |_: Stage, _: f32| ControlFlow::Continue(());
        let mut rep = Reporter::new(&mut cb);
        let nb = compute(positions, &grid, k, &Workers::new(0).unwrap(), &mut rep).unwrap();
        for (i, input) in perm.iter().enumerate() {
            let want = brute(positions, i, nb.k);
            assert_eq!(nb.of(i as u32), &want[..], "point {i} (input {input})");
        }
    }

    fn lcg(seed: &mut u64) -> f32 {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((*seed >> 40) as f32) / (1u64 << 24) as f32
    }

    #[test]
    fn equals_brute_force_on_random_clouds() {
        let mut s = 7u64;
        let pts: Vec<Vec3> = (0..2000)
            .map(|_| Vec3::new(lcg(&mut s), lcg(&mut s), lcg(&mut s)))
            .collect();
        check(&pts, 16);
    }

    #[test]
    fn equals_brute_force_with_duplicates_and_k_above_n() {
        let mut s = 11u64;
        let mut pts: Vec<Vec3> = (0..30)
            .map(|_| Vec3::new(lcg(&mut s), lcg(&mut s), 0.0))
            .collect();
        pts.extend_from_slice(&pts.clone()[..10]);
        check(&pts, 64);
    }

    #[test]
    fn equals_brute_force_when_all_points_share_a_cell_or_density_varies() {
        let mut s = 3u64;
        // A tight cluster plus a few far points: the cluster fills one cell of a naive grid.
        let mut pts: Vec<Vec3> = (0..500)
            .map(|_| Vec3::new(lcg(&mut s), lcg(&mut s), lcg(&mut s)) * 1e-3)
            .collect();
        pts.extend((0..40).map(|_| Vec3::new(lcg(&mut s), lcg(&mut s), lcg(&mut s)) * 100.0));
        check(&pts, 12);
    }
}
