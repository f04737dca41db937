//! The spatial hash grid of the paper: space cut into cubes of one size, only the occupied cubes
//! stored, in an open-addressing table from cell coordinates to a run of points.
//!
//! Points are stored sorted by cell, so a cell's points are contiguous and the k-NN search scans
//! memory in order. The cell size is chosen from the data, not from the bounding box alone:
//! the cost of a neighbour query is the number of points in the cells it visits, so we aim at a
//! point-weighted mean occupancy (Σ occupancy² / n) the caller chooses (about k for k-NN). A first guess assumes the points lie on a surface spanning the
//! bounding box; up to `MAX_REFINE` counting passes correct it (a volume, a dense cluster inside
//! a large box).

use glam::Vec3;
use rayon::prelude::*;

/// Cell coordinates are clamped to ±2^20 so that a key packs into 63 bits.
const COORD_LIMIT: i64 = 1 << 20;
/// Accepted band around the target occupancy, as factors of it, before another counting pass.
const OCCUPANCY_BAND: (f32, f32) = (0.4, 2.5);
const MAX_REFINE: usize = 6;

pub(crate) struct Grid {
    origin: Vec3,
    cell: f32,
    inv_cell: f32,
    /// Cell table: `slots[h]` = index into `cells` + 1, or 0 for empty.
    slots: Vec<u32>,
    mask: u64,
    /// Per occupied cell: its key and the range of `order` it covers.
    cells: Vec<(u64, u32, u32)>,
    /// Point indices sorted by cell (then by index: deterministic).
    pub(crate) order: Vec<u32>,
}

/// The key of a cell: its three 21-bit coordinates interleaved bit by bit (Morton order), so
/// that sorting points by key puts the cells of a neighbourhood near each other in memory, which
/// every later stage (k-NN, growth) reads together.
fn pack(c: [i64; 3]) -> u64 {
    let f = |x: i64| spread_bits((x.clamp(-COORD_LIMIT, COORD_LIMIT - 1) + COORD_LIMIT) as u64);
    (f(c[0]) << 2) | (f(c[1]) << 1) | f(c[2])
}

/// The inverse of `spread_bits`: gathers bits 0, 3, 6… into a 21-bit value.
fn gather_bits(x: u64) -> u64 {
    let mut x = x & 0x1249_2492_4924_9249;
    x = (x | (x >> 2)) & 0x10c3_0c30_c30c_30c3;
    x = (x | (x >> 4)) & 0x100f_00f0_0f00_f00f;
    x = (x | (x >> 8)) & 0x001f_0000_ff00_00ff;
    x = (x | (x >> 16)) & 0x001f_0000_0000_ffff;
    x = (x | (x >> 32)) & 0x1f_ffff;
    x
}

/// Cell coordinates of a key.
fn unpack(key: u64) -> [i64; 3] {
    let f = |x: u64| gather_bits(x) as i64 - COORD_LIMIT;
    [f(key >> 2), f(key >> 1), f(key)]
}

/// Bits of cell coordinate per axis in a key.
const KEY_BITS: u32 = 21;

/// A cube of the octree over the grid's cells, with the run of points it holds (points in grid
/// order, see `Grid::renumber`).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Tile {
    pub start: u32,
    pub end: u32,
    pub lo: Vec3,
    pub hi: Vec3,
}

/// Moves bit i of a 21-bit value to bit 3i.
fn spread_bits(x: u64) -> u64 {
    let mut x = x & 0x1f_ffff;
    x = (x | (x << 32)) & 0x001f_0000_0000_ffff;
    x = (x | (x << 16)) & 0x001f_0000_ff00_00ff;
    x = (x | (x << 8)) & 0x100f_00f0_0f00_f00f;
    x = (x | (x << 4)) & 0x10c3_0c30_c30c_30c3;
    x = (x | (x << 2)) & 0x1249_2492_4924_9249;
    x
}

fn hash(key: u64, mask: u64) -> u64 {
    (key.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 20) & mask
}

impl Grid {
    /// Builds the grid over `positions` with a cell size chosen from the data so that a cell
    /// holds about `target` points (see module docs). For k-NN, `target ≈ k` puts the k
    /// nearest of ~98% of the points of a scanned surface inside the 3×3×3 block of cells
    /// around their own (measured on igea, 134k and 1M points), which the search gathers once
    /// per cell.
    pub(crate) fn build(positions: &[Vec3], target: f32) -> Grid {
        // The cell size and the origin come from the bulk of the cloud, not from its bounding
        // box: a few far outliers would otherwise make the cells so large (keys hold 2^21 cells
        // per axis) that the cloud fell into a handful of them, and every query scanned them
        // all. Outliers beyond the key range share the cells at its edge; their neighbours
        // come from the coarser levels of the k-NN search.
        let (mut lo, mid, mut hi) = bulk_bounds(positions);
        if (hi - lo).max_element() <= 0.0 {
            // The bulk is one point (identical points and a few others): the whole box sets
            // the scale then.
            (lo, hi) = bounds(positions);
        }
        let cell = choose_cell_size(positions, lo, hi, mid, target);
        Grid::with_cell_size(positions, mid, cell)
    }

    /// Builds the grid with a given cell size (coarser levels of the k-NN fallback use this).
    pub(crate) fn with_cell_size(positions: &[Vec3], origin: Vec3, cell: f32) -> Grid {
        let inv_cell = 1.0 / cell;
        let mut keyed: Vec<(u64, u32)> = positions
            .par_iter()
            .enumerate()
            .map(|(i, &p)| (pack(cell_of(p, origin, inv_cell)), i as u32))
            .collect();
        keyed.par_sort_unstable();
        let mut cells: Vec<(u64, u32, u32)> = Vec::new();
        let mut order = Vec::with_capacity(keyed.len());
        for (pos, &(key, i)) in keyed.iter().enumerate() {
            match cells.last_mut() {
                Some(last) if last.0 == key => last.2 += 1,
                _ => cells.push((key, pos as u32, 1)),
            }
            order.push(i);
        }
        let capacity = (cells.len() * 2).next_power_of_two().max(16);
        let mask = capacity as u64 - 1;
        let mut slots = vec![0u32; capacity];
        for (ci, &(key, _, _)) in cells.iter().enumerate() {
            let mut h = hash(key, mask);
            while slots[h as usize] != 0 {
                h = (h + 1) & mask;
            }
            slots[h as usize] = ci as u32 + 1;
        }
        Grid {
            origin,
            cell,
            inv_cell,
            slots,
            mask,
            cells,
            order,
        }
    }

    pub(crate) fn cell_size(&self) -> f32 {
        self.cell
    }

    pub(crate) fn origin(&self) -> Vec3 {
        self.origin
    }

    /// Integer cell coordinates of a position.
    pub(crate) fn cell_of(&self, p: Vec3) -> [i64; 3] {
        cell_of(p, self.origin, self.inv_cell)
    }

    /// Lower corner of a cell.
    pub(crate) fn cell_min(&self, c: [i64; 3]) -> Vec3 {
        self.origin + Vec3::new(c[0] as f32, c[1] as f32, c[2] as f32) * self.cell
    }

    /// The points in cell `c` (empty when the cell is not occupied).
    pub(crate) fn points_in(&self, c: [i64; 3]) -> &[u32] {
        if c.iter().any(|&x| !(-COORD_LIMIT..COORD_LIMIT).contains(&x)) {
            return &[];
        }
        let key = pack(c);
        let mut h = hash(key, self.mask);
        loop {
            let s = self.slots[h as usize];
            if s == 0 {
                return &[];
            }
            let (k, start, len) = self.cells[s as usize - 1];
            if k == key {
                return &self.order[start as usize..(start + len) as usize];
            }
            h = (h + 1) & self.mask;
        }
    }

    /// Renumbers the points so that index = position in cell order (the caller permutes its
    /// positions the same way); returns the old index of each new one.
    pub(crate) fn renumber(&mut self) -> Vec<u32> {
        let old = std::mem::take(&mut self.order);
        self.order = (0..old.len() as u32).collect();
        old
    }

    pub(crate) fn occupied_cells(&self) -> usize {
        self.cells.len()
    }

    /// The leaves of the octree over the cells whose cubes hold at most `max_points` points
    /// (a single cell may hold more), in key order. A cube's cells are one run of keys, so its
    /// points are one run of indices once renumbered. Cubes are convex and disjoint: what is
    /// built inside one cannot cross what is built inside another.
    pub(crate) fn tiles(&self, max_points: usize) -> Vec<Tile> {
        let mut out = Vec::new();
        self.split_cube(&self.cells, KEY_BITS, max_points, &mut out);
        out
    }

    fn split_cube(
        &self,
        cells: &[(u64, u32, u32)],
        level: u32,
        max_points: usize,
        out: &mut Vec<Tile>,
    ) {
        let (Some(first), Some(last)) = (cells.first(), cells.last()) else {
            return;
        };
        let points = (last.1 + last.2 - first.1) as usize;
        if points <= max_points || level == 0 || cells.len() == 1 {
            // The cube's corner cell: the key with its low 3·level bits cleared.
            let corner = if level >= KEY_BITS {
                [-COORD_LIMIT; 3]
            } else {
                unpack(first.0 & !((1u64 << (3 * level)) - 1))
            };
            let side = (1i64 << level) as f32 * self.cell;
            let lo = self.cell_min(corner);
            out.push(Tile {
                start: first.1,
                end: last.1 + last.2,
                lo,
                hi: lo + Vec3::splat(side),
            });
            return;
        }
        let child = |key: u64| key >> (3 * (level - 1));
        let mut at = 0;
        while at < cells.len() {
            let c = child(cells[at].0);
            let len = cells[at..].partition_point(|e| child(e.0) == c);
            self.split_cube(&cells[at..at + len], level - 1, max_points, out);
            at += len;
        }
    }
}

fn cell_of(p: Vec3, origin: Vec3, inv_cell: f32) -> [i64; 3] {
    let q = (p - origin) * inv_cell;
    [q.x.floor() as i64, q.y.floor() as i64, q.z.floor() as i64]
}

pub(crate) fn bounds(positions: &[Vec3]) -> (Vec3, Vec3) {
    positions
        .par_iter()
        .fold(
            || (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
            |(lo, hi), &p| (lo.min(p), hi.max(p)),
        )
        .reduce(
            || (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
            |a, b| (a.0.min(b.0), a.1.max(b.1)),
        )
}

/// Share of the points, at each end of every axis, left out of the bulk of the cloud.
const BULK_TAIL: f64 = 0.01;

/// The bulk of the cloud: per axis, the 1st and the 99th percentile of the coordinates and
/// the median between them.
fn bulk_bounds(positions: &[Vec3]) -> (Vec3, Vec3, Vec3) {
    let n = positions.len();
    if n == 0 {
        return (Vec3::ZERO, Vec3::ZERO, Vec3::ZERO);
    }
    let tail = ((n as f64 * BULK_TAIL) as usize).min((n - 1) / 2);
    let (mut lo, mut mid, mut hi) = (Vec3::ZERO, Vec3::ZERO, Vec3::ZERO);
    let mut axis: Vec<f32> = Vec::with_capacity(n);
    for a in 0..3 {
        axis.clear();
        axis.extend(positions.iter().map(|p| p[a]));
        let mut rank = |r: usize| *axis.select_nth_unstable_by(r, f32::total_cmp).1;
        lo[a] = rank(tail);
        mid[a] = rank(n / 2);
        hi[a] = rank(n - 1 - tail);
    }
    (lo, mid, hi)
}

/// Point-weighted mean occupancy Σ occ² / n of a grid of the given cell size.
fn weighted_occupancy(positions: &[Vec3], origin: Vec3, cell: f32) -> f32 {
    let inv = 1.0 / cell;
    let mut keys: Vec<u64> = positions
        .par_iter()
        .map(|&p| pack(cell_of(p, origin, inv)))
        .collect();
    keys.par_sort_unstable();
    let mut sum = 0f64;
    let mut run = 0f64;
    for (i, &k) in keys.iter().enumerate() {
        run += 1.0;
        if i + 1 == keys.len() || keys[i + 1] != k {
            sum += run * run;
            run = 0.0;
        }
    }
    (sum / positions.len().max(1) as f64) as f32
}

fn choose_cell_size(positions: &[Vec3], lo: Vec3, hi: Vec3, origin: Vec3, target: f32) -> f32 {
    let n = positions.len().max(1) as f32;
    let e = (hi - lo).max(Vec3::splat(0.0));
    let extent = e.max_element();
    if extent <= 0.0 {
        return 1.0;
    }
    // The smallest cell the packed keys allow over this extent, and one that is not absurdly
    // small against float resolution.
    let min_cell = (extent / (COORD_LIMIT as f32)).max(extent * 1e-7);
    // Surface guess: the largest face of the box, sampled by n points.
    let area = (e.x * e.y)
        .max(e.y * e.z)
        .max(e.z * e.x)
        .max(extent * extent * 1e-6);
    let mut cell = ((area / n).sqrt() * target.sqrt()).clamp(min_cell, extent * 2.0);
    for _ in 0..MAX_REFINE {
        let w = weighted_occupancy(positions, origin, cell);
        if (OCCUPANCY_BAND.0 * target..=OCCUPANCY_BAND.1 * target).contains(&w) {
            break;
        }
        // Occupancy grows like cell² on a surface; the square root is the right correction
        // there and a cautious one in a volume (cell³).
        let factor = (target / w.max(1e-3)).sqrt().clamp(0.125, 8.0);
        let next = (cell * factor).clamp(min_cell, extent * 2.0);
        if next == cell {
            break;
        }
        cell = next;
    }
    cell
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_point_is_in_the_cell_of_its_position() {
        let pts: Vec<Vec3> = (0..1000)
            .map(|i| {
                let t = i as f32 * 0.37;
                Vec3::new(t.sin(), t.cos(), (t * 0.1).sin())
            })
            .collect();
        let g = Grid::build(&pts, 4.0);
        let mut seen = 0;
        for (i, &p) in pts.iter().enumerate() {
            let c = g.cell_of(p);
            assert!(g.points_in(c).contains(&(i as u32)));
            seen += 1;
        }
        assert_eq!(seen, 1000);
        assert_eq!(g.order.len(), 1000);
    }

    #[test]
    fn tiles_are_disjoint_cubes_that_hold_their_points() {
        let pts: Vec<Vec3> = (0..20_000)
            .map(|i| {
                let t = i as f32 * 0.013;
                Vec3::new(t.sin() * 3.0, t.cos() * 2.0, (t * 0.37).sin())
            })
            .collect();
        let mut g = Grid::build(&pts, 16.0);
        let pts: Vec<Vec3> = g.order.iter().map(|&i| pts[i as usize]).collect();
        g.renumber();
        let tiles = g.tiles(1000);
        assert!(tiles.len() > 20, "{} tiles", tiles.len());
        let mut next = 0;
        for t in &tiles {
            assert_eq!(t.start, next, "tiles cover the points in order");
            next = t.end;
            assert!(
                t.end - t.start <= 1000
                    || g.points_in(g.cell_of(pts[t.start as usize])).len() > 1000
            );
            for p in &pts[t.start as usize..t.end as usize] {
                assert!(
                    p.cmpge(t.lo - 1e-4).all() && p.cmple(t.hi + 1e-4).all(),
                    "{p} outside {t:?}"
                );
            }
        }
        assert_eq!(next as usize, pts.len());
    }

    #[test]
    fn keys_interleave_the_coordinates_and_stay_distinct() {
        let offset = |x: i64| (x + COORD_LIMIT) as u64;
        assert_eq!(spread_bits(0b1011), 0b001_000_001_001);
        let corners = [-COORD_LIMIT, -1, 0, 1, COORD_LIMIT - 1];
        let mut keys = Vec::new();
        for &x in &corners {
            for &y in &corners {
                for &z in &corners {
                    let k = pack([x, y, z]);
                    assert_eq!(unpack(k), [x, y, z]);
                    assert_eq!(k & 1, offset(z) & 1);
                    assert_eq!((k >> 62) & 1, (offset(x) >> 20) & 1);
                    keys.push(k);
                }
            }
        }
        keys.sort_unstable();
        keys.dedup();
        assert_eq!(keys.len(), corners.len().pow(3));
    }

    #[test]
    fn occupancy_lands_near_the_target_on_a_plane() {
        let pts: Vec<Vec3> = (0..10_000)
            .map(|i| Vec3::new((i % 100) as f32, (i / 100) as f32, 0.0))
            .collect();
        let g = Grid::build(&pts, 8.0);
        let w = weighted_occupancy(&pts, g.origin(), g.cell_size());
        assert!(
            (OCCUPANCY_BAND.0 * 8.0..=OCCUPANCY_BAND.1 * 8.0).contains(&w),
            "occupancy {w}"
        );
    }
}
