//! Duplicate points: exact ones found by sorting coordinates, near ones (closer than a fraction of
//! the local spacing) found from the neighbour lists. Every duplicate is mapped to the first
//! occurrence in the caller's order, which carries the mesh; the others are reported as
//! `PointStatus::Duplicate` and never meshed, so no zero-area triangle can appear between them.

use crate::knn::{NONE, Neighbours};
use glam::Vec3;
use rayon::prelude::*;

/// Exact duplicates: returns, for every input point, the input index of its first occurrence
/// (itself when it is the first).
pub(crate) fn exact(positions: &[Vec3]) -> Vec<u32> {
    // +0.0 folds -0.0 into 0.0, so the bit patterns compare like the values.
    let bits = |p: Vec3| {
        [
            (p.x + 0.0).to_bits(),
            (p.y + 0.0).to_bits(),
            (p.z + 0.0).to_bits(),
        ]
    };
    // The keys are sorted by value, with their index: the comparisons read neighbouring
    // memory, not the positions at random.
    let mut keyed: Vec<([u32; 3], u32)> = positions
        .par_iter()
        .enumerate()
        .map(|(i, &p)| (bits(p), i as u32))
        .collect();
    keyed.par_sort_unstable();
    let mut first = vec![0u32; positions.len()];
    let mut group = 0usize;
    for w in 0..keyed.len() {
        if w == 0 || keyed[w].0 != keyed[w - 1].0 {
            group = w;
        }
        first[keyed[w].1 as usize] = keyed[group].1;
    }
    first
}

/// The local spacing of a point, estimated from its k-NN radius r_k: on a surface sampled with
/// spacing h, k points fill a disk of area k·h², so h ≈ r_k·√(π/k). Using the farthest neighbour
/// keeps the estimate away from zero next to clusters of coincident points (the 21 copies of a
/// pole in a latitude–longitude grid), which a nearest-neighbour distance would not.
pub(crate) fn local_spacing(positions: &[Vec3], nbrs: &Neighbours, i: u32) -> f32 {
    spacing_from(positions, nbrs, i, nbrs.of(i).len()).unwrap_or(0.0)
}

/// The spacing the `m`-th neighbour of `i` gives (h ≈ r_m·√(π/m), see `local_spacing`), if
/// its row holds one.
fn spacing_from(positions: &[Vec3], nbrs: &Neighbours, i: u32, m: usize) -> Option<f32> {
    let &j = nbrs.of(i).get(m.checked_sub(1)?)?;
    let r = positions[j as usize].distance(positions[i as usize]);
    Some(r * (std::f32::consts::PI / m as f32).sqrt())
}

/// How many times the cloud's typical spacing a point's own estimate may reach (see `near`): a
/// sampling whose density varies 1:100 keeps its local estimates.
const TYPICAL_SPACING_CAP: f32 = 100.0;

/// The median over the points of the spacing their median neighbour gives; 0 when no row
/// holds a neighbour.
fn typical_spacing(positions: &[Vec3], nbrs: &Neighbours) -> f32 {
    let mut mid: Vec<f32> = (0..positions.len() as u32)
        .into_par_iter()
        .filter_map(|i| spacing_from(positions, nbrs, i, nbrs.of(i).len().div_ceil(2)))
        .collect();
    if mid.is_empty() {
        return 0.0;
    }
    let at = mid.len() / 2;
    *mid.select_nth_unstable_by(at, f32::total_cmp).1
}

/// Near duplicates among distinct points (internal indices): returns for each point the internal
/// index of the point it merges into, or `NONE`. Groups are joined transitively; the member with
/// the smallest caller index (`caller[i]`) represents the group.
pub(crate) fn near(
    positions: &[Vec3],
    nbrs: &Neighbours,
    caller: &[u32],
    tolerance: f32,
) -> Vec<u32> {
    let n = positions.len();
    let mut merged = vec![NONE; n];
    if tolerance <= 0.0 {
        return merged;
    }
    let mut spacing: Vec<f32> = (0..n as u32)
        .into_par_iter()
        .map(|i| local_spacing(positions, nbrs, i))
        .collect();
    // A group of fewer than k points far from the rest (a tiny cloud with one stray reading, a
    // scanner's sentinel value) has that far point in every row, and a spacing estimate from
    // it: its own points, a spacing apart, would all merge as duplicates of one another. The
    // estimate is capped by the cloud's typical spacing, taken from the median neighbour of
    // each row (the copies of a point that sit in its row do not reach the median).
    let cap = TYPICAL_SPACING_CAP * typical_spacing(positions, nbrs);
    if cap > 0.0 {
        for s in &mut spacing {
            *s = s.min(cap);
        }
    }
    let pairs: Vec<(u32, u32)> = (0..n as u32)
        .into_par_iter()
        .flat_map_iter(|i| {
            let p = positions[i as usize];
            let spacing = &spacing;
            nbrs.of(i).iter().filter_map(move |&j| {
                let tol = tolerance * spacing[i as usize].min(spacing[j as usize]);
                (i < j && p.distance(positions[j as usize]) <= tol).then_some((i, j))
            })
        })
        .collect();
    if pairs.is_empty() {
        return merged;
    }
    // Union-find whose root is always the member first in the caller's order.
    let mut parent: Vec<u32> = (0..n as u32).collect();
    fn root(parent: &mut [u32], mut x: u32) -> u32 {
        while parent[x as usize] != x {
            let up = parent[parent[x as usize] as usize];
            parent[x as usize] = up;
            x = up;
        }
        x
    }
    for &(a, b) in &pairs {
        let (ra, rb) = (root(&mut parent, a), root(&mut parent, b));
        if ra != rb {
            let (keep, drop) = if caller[ra as usize] < caller[rb as usize] {
                (ra, rb)
            } else {
                (rb, ra)
            };
            parent[drop as usize] = keep;
        }
    }
    for i in 0..n as u32 {
        let r = root(&mut parent, i);
        if r != i {
            merged[i as usize] = r;
        }
    }
    merged
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_duplicates_map_to_their_first_occurrence() {
        let p = vec![
            Vec3::new(0., 0., 0.),
            Vec3::new(1., 0., 0.),
            Vec3::new(-0., 0., 0.),
            Vec3::new(1., 0., 0.),
            Vec3::new(2., 0., 0.),
        ];
        assert_eq!(exact(&p), vec![0, 1, 0, 1, 4]);
    }
}
