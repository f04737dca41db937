//! Triangles longer than the neighbourhoods they pass through, indexed in space for the
//! intersection guard.
//!
//! The guard (`Builder::patch_intersects`) finds the triangles near a patch through the mesh
//! vertices in its corners' k-nearest rows. That sees every triangle whose corners lie within
//! those rows' reach, which holds for the growth's own triangles (each new edge joins a point to
//! one of its neighbours) but not for a triangle much longer than the neighbourhoods where it
//! passes: a hole fill on a sparse layer crossing a layer ten times denser, whose points' rows
//! hold none of its corners (two unit spheres 0.01 apart, 19787 and 4450 points, crossing each
//! other: a covered point's fan on the dense sphere went in across a sparse-sphere fill with
//! 8–11 spacing edges, 4 intersecting pairs). So every triangle longer than the k-nearest
//! radius of one of its corners — measured before the layer split, which takes a sparse layer's
//! points out of a dense layer's rows — is also kept in a spatial index, and the guard adds
//! those whose cells its patch's box overlaps. On a clean sampling such triangles are rare
//! (hole fills across a gap, stretched moves), so the index stays small.
//!
//! The index is a stack of hash grids whose cells double in size from level to level, the
//! finest two median radii wide; a triangle goes in the finest level whose cells are at least
//! as wide as its box, so it covers at most two cells along each axis, whatever its size. One
//! grid of fine cells was not enough: on a terrestrial scan, whose density falls with the
//! square of the range, the far triangles are a hundred median radii long; each covered more
//! cells than a grid can hold per triangle, went on a list every query read and sorted, and
//! the growth of 306k points took 24 s (all but 3 in that list).

use crate::mesh::{Mesh, NONE};
use glam::Vec3;
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

/// Levels of the stack: cells from two median radii to 2^63 times that, past any finite
/// triangle of a cloud scaled to fit f32 (a larger one goes in the top level, whose keys clamp).
const LEVELS: usize = 64;

/// A multiply-rotate hash for cell keys: the guard looks cells up on every patch, and the
/// default hasher (SipHash, built against adversarial keys) costs more than the lookup.
#[derive(Default)]
struct CellHasher(u64);

impl Hasher for CellHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(b as u64);
        }
    }
    fn write_u64(&mut self, v: u64) {
        self.0 = (self.0.rotate_left(5) ^ v).wrapping_mul(0x517c_c1b7_2722_0a95);
    }
    fn write_i32(&mut self, v: i32) {
        self.write_u64(v as u32 as u64);
    }
    fn write_usize(&mut self, v: usize) {
        self.write_u64(v as u64);
    }
}

type Cells = HashMap<[i32; 3], Vec<u32>, BuildHasherDefault<CellHasher>>;

/// One grid of the stack.
struct Level {
    cell: f32,
    cells: Cells,
}

impl Level {
    fn key(&self, p: Vec3) -> [i32; 3] {
        // Clamped: a stray point far off the cloud must not overflow the cell index.
        let limit = (1i64 << 30) as f32;
        (p / self.cell)
            .floor()
            .to_array()
            .map(|c| c.clamp(-limit, limit) as i32)
    }

    /// The keys of the cells that the box `lo`..`hi` overlaps, as two corner keys, and how many
    /// there are.
    fn key_range(&self, lo: Vec3, hi: Vec3) -> ([i32; 3], [i32; 3], i64) {
        let (a, b) = (self.key(lo), self.key(hi));
        // Saturating: the keys clamp to 2^30 either way, so a box over a stray point's range
        // spans up to 2^93 cells.
        let count = (0..3)
            .map(|i| b[i] as i64 - a[i] as i64 + 1)
            .fold(1i64, i64::saturating_mul);
        (a, b, count)
    }
}

/// The cell keys from corner `a` to corner `b`, inclusive, x slowest.
fn keys_between(a: [i32; 3], b: [i32; 3]) -> impl Iterator<Item = [i32; 3]> {
    (a[0]..=b[0])
        .flat_map(move |x| (a[1]..=b[1]).flat_map(move |y| (a[2]..=b[2]).map(move |z| [x, y, z])))
}

/// The index. Inactive (indexing nothing) until given the points' radii.
#[derive(Default)]
pub(crate) struct LongTriangles {
    /// Per point: the distance to its k-th nearest neighbour (before the layer split).
    reach: Vec<f32>,
    /// The finest level's cell size: twice the median radius.
    cell: f32,
    /// Level i has cells `cell` × 2^i wide; made when a triangle first needs it.
    levels: Vec<Level>,
    /// Triangle slots looked at so far (the mesh only appends triangles; removed ones stay as
    /// `NONE` slots, which the guard skips).
    indexed: usize,
}

impl LongTriangles {
    /// An index over the points whose k-nearest radii are `reach`.
    pub(crate) fn new(mut reach: Vec<f32>) -> LongTriangles {
        let mut finite: Vec<f32> = reach
            .iter()
            .copied()
            .filter(|r| r.is_finite() && *r > 0.0)
            .collect();
        let cell = if finite.is_empty() {
            0.0
        } else {
            let mid = finite.len() / 2;
            2.0 * *finite.select_nth_unstable_by(mid, f32::total_cmp).1
        };
        if cell <= 0.0 || !cell.is_finite() {
            reach.clear();
        }
        LongTriangles {
            reach,
            cell,
            ..LongTriangles::default()
        }
    }

    /// Forgets every triangle indexed, keeping the points' radii: for a mesh made again from
    /// scratch, whose triangle slots start again at 0.
    pub(crate) fn forget_triangles(&mut self) {
        self.levels.clear();
        self.indexed = 0;
    }

    /// Takes in the triangles the mesh gained since the last call.
    pub(crate) fn catch_up(&mut self, mesh: &Mesh, pos: &[Vec3]) {
        if self.reach.is_empty() {
            return;
        }
        while self.indexed < mesh.tris.len() {
            let t = self.indexed as u32;
            self.indexed += 1;
            let tri = mesh.tris[t as usize];
            if tri[0] == NONE {
                continue;
            }
            let p = tri.map(|v| pos[v as usize]);
            let longest = (0..3)
                .map(|i| p[i].distance(p[(i + 1) % 3]))
                .fold(0.0f32, f32::max);
            let shortest_reach = tri
                .iter()
                .map(|&v| self.reach[v as usize])
                .fold(f32::INFINITY, f32::min);
            if longest > shortest_reach {
                self.insert(t, p[0].min(p[1]).min(p[2]), p[0].max(p[1]).max(p[2]));
            }
        }
    }

    fn insert(&mut self, t: u32, lo: Vec3, hi: Vec3) {
        let size = (hi - lo).max_element();
        let mut level = 0;
        let mut cell = self.cell;
        while cell < size && level + 1 < LEVELS {
            cell *= 2.0;
            level += 1;
        }
        while self.levels.len() <= level {
            let cell = self.cell * 2f32.powi(self.levels.len() as i32);
            self.levels.push(Level {
                cell,
                cells: Cells::default(),
            });
        }
        let grid = &mut self.levels[level];
        let (a, b, _) = grid.key_range(lo, hi);
        for key in keys_between(a, b) {
            grid.cells.entry(key).or_default().push(t);
        }
    }

    /// The long triangles whose cells meet the box `lo`..`hi`, into `out` (cleared first),
    /// sorted by index (removed ones included).
    pub(crate) fn near(&self, lo: Vec3, hi: Vec3, out: &mut Vec<u32>) {
        out.clear();
        for grid in &self.levels {
            if grid.cells.is_empty() {
                continue;
            }
            let (a, b, count) = grid.key_range(lo, hi);
            if count <= grid.cells.len() as i64 {
                for key in keys_between(a, b) {
                    if let Some(list) = grid.cells.get(&key) {
                        out.extend_from_slice(list);
                    }
                }
            } else {
                // A box wider than this level's occupied cells: they are read instead.
                let inside = |k: &[i32; 3]| (0..3).all(|i| (a[i]..=b[i]).contains(&k[i]));
                for (_, list) in grid.cells.iter().filter(|(k, _)| inside(k)) {
                    out.extend_from_slice(list);
                }
            }
        }
        // Sorted, so that the guard meets them in the same order on every run.
        out.sort_unstable();
        out.dedup();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_triangle_longer_than_its_corners_reach_is_found_far_from_its_corners() {
        // A 10-wide triangle (reach 1 at every point) and a small one (edges 0.5) apart from it.
        let pos = [
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(10.0, 0.0, 0.0),
            Vec3::new(0.0, 10.0, 0.0),
            Vec3::new(20.0, 0.0, 0.0),
            Vec3::new(20.5, 0.0, 0.0),
            Vec3::new(20.0, 0.5, 0.0),
        ];
        let mut mesh = Mesh::new(pos.len());
        mesh.apply_patch(&[[0, 1, 2]], &pos);
        mesh.apply_patch(&[[3, 4, 5]], &pos);
        let mut index = LongTriangles::new(vec![1.0; pos.len()]);
        index.catch_up(&mesh, &pos);
        let mut found = Vec::new();
        // A box over the big triangle's middle, four radii from any of its corners.
        index.near(
            Vec3::new(4.0, 4.0, -0.1),
            Vec3::new(4.2, 4.2, 0.1),
            &mut found,
        );
        assert_eq!(found, vec![0]);
        // The small one is left to the rows.
        index.near(
            Vec3::new(20.1, 0.1, -0.1),
            Vec3::new(20.2, 0.2, 0.1),
            &mut found,
        );
        assert!(found.is_empty());
        // Nothing is indexed without radii.
        let mut off = LongTriangles::new(Vec::new());
        off.catch_up(&mesh, &pos);
        off.near(
            Vec3::new(4.0, 4.0, -0.1),
            Vec3::new(4.2, 4.2, 0.1),
            &mut found,
        );
        assert!(found.is_empty());
    }

    #[test]
    fn a_query_meets_only_the_long_triangles_near_it_whatever_their_size() {
        // Rows of triangles on a plane, a thousand radii long at the far end and one at the near
        // end (a terrestrial scan's), with every radius one: all long.
        let mut pos = Vec::new();
        let mut x = 0.0f32;
        let mut size = 2.0f32;
        while x < 1e6 {
            for y in 0..4 {
                let y = y as f32 * 2.0 * size;
                pos.extend([
                    Vec3::new(x, y, 0.0),
                    Vec3::new(x + size, y, 0.0),
                    Vec3::new(x, y + size, 0.0),
                ]);
            }
            x += 1.5 * size;
            size *= 1.05;
        }
        let mut mesh = Mesh::new(pos.len());
        for t in 0..pos.len() as u32 / 3 {
            mesh.apply_patch(&[[3 * t, 3 * t + 1, 3 * t + 2]], &pos);
        }
        let mut index = LongTriangles::new(vec![1.0; pos.len()]);
        index.catch_up(&mesh, &pos);
        let total = mesh.tris.len();
        let mut found = Vec::new();
        for t in [0, total / 2, total - 1] {
            // A box at the middle of triangle t's longest edge.
            let mid = 0.5 * (pos[3 * t] + pos[3 * t + 1]);
            let half = Vec3::splat(0.25);
            index.near(mid - half, mid + half, &mut found);
            assert!(found.contains(&(t as u32)), "{t}: {found:?}");
            // Its neighbours in the row and the next rows, not every triangle: cells two radii
            // wide took the ones past 512 cells in every answer (here ~3/4 of them).
            assert!(found.len() <= 40, "{t}: {} of {total}", found.len());
        }
        assert!(total > 300, "{total}");
    }
}
