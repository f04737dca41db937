//! Neighbourhoods that span two layers — the two sides of a thin part, two sheets closer than
//! the spacing — are split, so that no edge, hence no triangle, joins the layers.
//!
//! Where two sheets are closer than the point spacing, a point's k nearest neighbours come from
//! both, and a triangle with two corners on one sheet and one on the other tilts only by
//! atan(gap / spacing): every rule of the growth lets it through, and the sheets get stitched.
//! But such a neighbourhood has a signature a single surface lacks: over its fitted plane, the
//! heights of its points fall into two groups separated by a clear gap, each group thin. (The
//! plane is the neighbourhood's least-squares one; where the two layers' points are spread
//! unevenly it tilts, and the mean plane of its two halves is tried; where the layers are as
//! far apart as the neighbourhood is wide, the plane of the point's nearest neighbours.) A noisy
//! single surface gives heights spread without a gap; a crease gives heights that vary
//! continuously along the fold. When the gap between the two groups is more than
//! [`GAP_OVER_SPREAD`] times the thicker group's spread, or their mean heights are more than
//! [`MIN_SEPARATION`] standard deviations apart (two noisy layers: the spreads grow with the
//! noise, the means stay the layers' distance apart), and the gap is not rounding (more than
//! [`MIN_GAP`] of the neighbourhood's radius), the point's neighbours in the other group are
//! dropped from its row, and it from theirs. Every edge of the mesh joins a point to one of its
//! neighbours (see `front`), so none crosses the split. The row is then refilled to k from the
//! point's own layer (`own_layer_row`), so that each sheet is grown from full rows. A point that
//! holds a split point in its row from the other side of that point's cut loses it too
//! (`across_split_neighbours`): its own row may hold too few of the other layer to show it.

use crate::Error;
use crate::knn::{NONE, Neighbours};
use crate::pipeline::Workers;
use crate::surface_fit::{plane_and_spreads, tangent_plane};
use glam::Vec3;
use rayon::prelude::*;

/// How much wider the gap between two height groups must be than the thicker group.
pub(crate) const GAP_OVER_SPREAD: f32 = 3.0;
/// Or: how far apart the two groups' mean heights must be, in their pooled standard deviation
/// (see `separation`). A group's range grows with its noise and its size (about 3.5σ for a
/// dozen Gaussian heights), so two noisy layers 10σ apart leave a gap of ~6σ, half the 12σ
/// that three ranges ask: a plate scanned from both sides with a tenth of its thickness in
/// noise was stitched through by half its triangles (two random sheets of 10k points, 0.3–1.5
/// spacings apart, three seeds each: 10–72k joining triangles; with this, 0.9–1.6k). One noisy
/// surface split at its widest gap (at least `MIN_LAYER` heights a side) gives about 3; eight
/// leaves overlapping raw scans, whose layers are less than that apart, mostly together (raw
/// bunny scans: 1310 neighbourhoods more split, 1415 → 1414 loops, 2206 → 2352 points unused;
/// at six, 1604 loops and 2733 unused).
pub(crate) const MIN_SEPARATION: f64 = 8.0;
/// The gap must also exceed this fraction of the neighbourhood's radius: two exactly planar
/// rows of points differ in height only by rounding, whose "gaps" mean nothing.
pub(crate) const MIN_GAP: f32 = 0.02;
/// The two groups' own planes must be this parallel (cos 20°): the two faces of a crease are
/// two groups too, but they meet at an angle.
pub(crate) const PARALLEL_COS: f64 = 0.94;
/// Over the first plane, a gap below this share of the height range dismisses the
/// neighbourhood at once (a split needs the gap to be 3/5 of the range over the layers' plane).
const PREFILTER_GAP: f64 = 0.25;
/// A neighbourhood whose least spread is more than this share of the next one is thick enough
/// for its least-spread axis to miss two layers' normal (see `other_layer`). A surface's
/// neighbourhood is far flatter, unless curved or noisy on its own scale; a plate two spacings
/// thick gives 0.3–0.6.
const THICK_SPREAD: f64 = 0.1;
/// How many of a thick neighbourhood's members, nearest first (the point itself included),
/// give the plane tried last: the nearest lie on the point's own layer when the layers are
/// farther apart than the first few neighbours (on a plate two spacings thick, eight reach 1.6
/// spacings).
const NEAR_MEMBERS: usize = 2 * MIN_LAYER;
/// Each group must hold at least this many points: a lone point off the surface is noise or
/// an outlier, not a layer.
pub(crate) const MIN_LAYER: usize = 4;

/// Points looked at between two progress ticks.
const CHUNK: usize = 1 << 14;

/// The pairs of points the layer split put on two layers, kept for the moves that join points
/// through no neighbour row (a glue's ear; a new triangle's edge to the end of its front edge
/// whose row did not offer the candidate): the growth may not join such a pair either (see
/// `PatchLimits::keep_layers_apart`).
#[derive(Default)]
pub(crate) struct Separated {
    /// Per point: whether it is in any pair (empty when no pair is).
    split: Vec<bool>,
    /// Both orders of every pair, sorted.
    pairs: Vec<(u32, u32)>,
}

impl Separated {
    /// How many (point, neighbour) pairs, counted both ways.
    pub(crate) fn len(&self) -> usize {
        self.pairs.len()
    }

    /// Every pair, both ways round, sorted.
    pub(crate) fn pairs(&self) -> &[(u32, u32)] {
        &self.pairs
    }

    /// Whether `a` and `b` were put on two layers.
    pub(crate) fn apart(&self, a: u32, b: u32) -> bool {
        self.split.get(a as usize).copied().unwrap_or(false)
            && self.pairs.binary_search(&(a, b)).is_ok()
    }
}

/// Drops, from every neighbour row, the neighbours that lie on another layer than the point
/// (both ways), and refills the split rows from their own layer. Returns the pairs split. Runs
/// on the caller's thread, handing each chunk of points to the workers and calling `tick`
/// between chunks.
pub(crate) fn split_layers(
    pos: &[Vec3],
    nbrs: &mut Neighbours,
    alive: &[bool],
    workers: &Workers,
    tick: &mut dyn FnMut() -> Result<(), Error>,
) -> Result<Separated, Error> {
    let n = pos.len();
    let mut splits: Vec<(u32, Split)> = Vec::new();
    for start in (0..n).step_by(CHUNK) {
        let rows: &Neighbours = nbrs;
        let end = (start + CHUNK).min(n) as u32;
        let found: Vec<(u32, Split)> = workers.run(|| {
            (start as u32..end)
                .into_par_iter()
                .filter(|&i| alive[i as usize])
                .filter_map(|i| other_layer(pos, rows, alive, i).map(|s| (i, s)))
                .collect()
        });
        splits.extend(found);
        tick()?;
    }
    let mut pairs: Vec<(u32, u32)> = Vec::new();
    for (i, split) in &splits {
        for &j in &split.other {
            pairs.push((*i, j));
            pairs.push((j, *i));
        }
    }
    if splits.is_empty() {
        return Ok(Separated::default());
    }
    let beyond = workers.run(|| across_split_neighbours(pos, nbrs, alive, &splits));
    for (j, i) in beyond {
        pairs.push((i, j));
        pairs.push((j, i));
    }
    if pairs.is_empty() {
        return Ok(Separated::default());
    }
    workers.run(|| drop_pairs(nbrs, &mut pairs));
    let refilled: Vec<(u32, Vec<u32>)> = workers.run(|| {
        splits
            .par_iter()
            .filter(|(_, s)| s.other.len() >= REFILL_MIN_OTHER)
            .map(|(i, s)| (*i, own_layer_row(pos, nbrs, alive, &pairs, *i, s)))
            .collect()
    });
    let k = nbrs.k;
    for (i, row) in refilled {
        let at = i as usize * k;
        nbrs.ids[at..at + k].fill(NONE);
        nbrs.ids[at..at + row.len()].copy_from_slice(&row);
    }
    tick()?;
    let mut split = vec![false; n];
    for &(i, _) in &pairs {
        split[i as usize] = true;
    }
    Ok(Separated { split, pairs })
}

/// The (point, split neighbour) pairs in which the point lies on the other side of its
/// neighbour's cut without being among that neighbour's own k nearest: k-NN rows are not
/// symmetric, and a point whose row holds only one to three points of the other layer (too few
/// to count as one) kept them, so the growth joined the two faces of a plate 0.63 spacing thick
/// with ~250 triangles. Its split neighbour's cut classifies it, within the refill's reach.
fn across_split_neighbours(
    pos: &[Vec3],
    nbrs: &Neighbours,
    alive: &[bool],
    splits: &[(u32, Split)],
) -> Vec<(u32, u32)> {
    let mut split_at = vec![NONE; pos.len()];
    for (s, (i, _)) in splits.iter().enumerate() {
        split_at[*i as usize] = s as u32;
    }
    // Plain loops over chunks of points: a nested flat-map here once made valgrind see a
    // conditional jump on uninitialised values (see `split_layers`'s pairs).
    let chunks: Vec<Vec<(u32, u32)>> = (0..pos.len().div_ceil(CHUNK))
        .into_par_iter()
        .map(|c| {
            let mut found = Vec::new();
            for j in (c * CHUNK) as u32..((c + 1) * CHUNK).min(pos.len()) as u32 {
                if !alive[j as usize] {
                    continue;
                }
                for &i in nbrs.of(j) {
                    let s = split_at[i as usize];
                    if s == NONE {
                        continue;
                    }
                    let d = (pos[j as usize] - pos[i as usize]).as_dvec3();
                    if splits[s as usize].1.side_within_reach(d) == Some(false) {
                        found.push((j, i));
                    }
                }
            }
            found
        })
        .collect();
    chunks.concat()
}

/// How many neighbours a split must have taken for the row to be refilled. Two real layers
/// share a neighbourhood about evenly (a thin plate: ~12 of 24 on the other side); near a
/// cube's corner, the first rows of the two side faces, one spacing above the bottom face, can
/// pass for a layer of 4 or 5 points, and refilled rows there kept a crease open.
const REFILL_MIN_OTHER: usize = 2 * MIN_LAYER;
/// How much farther than its neighbourhood's radius a split point's row may be refilled from.
const REFILL_REACH: f64 = 2.0;

/// The row of split point `i` refilled to k from its own layer: the split leaves it about half
/// its neighbours, and a front grown from half-rows leaves holes (a random sheet meshed with
/// k = 12: 81 loops, with 24: none). The candidates are its remaining neighbours' neighbours
/// on its side of the cut between the layers, within `REFILL_REACH` of its radius and not split
/// from it (`pairs` sorted, as `drop_pairs` leaves them); nearest first, ties by index, as the
/// k-NN rows are.
fn own_layer_row(
    pos: &[Vec3],
    nbrs: &Neighbours,
    alive: &[bool],
    pairs: &[(u32, u32)],
    i: u32,
    split: &Split,
) -> Vec<u32> {
    let p = pos[i as usize];
    let row = nbrs.of(i);
    let mut found: Vec<(f32, u32)> = row
        .iter()
        .map(|&j| (pos[j as usize].distance_squared(p), j))
        .collect();
    for &j in row {
        for &q in nbrs.of(j) {
            if q == i || !alive[q as usize] {
                continue;
            }
            let d = (pos[q as usize] - p).as_dvec3();
            if split.side_within_reach(d) == Some(true) && pairs.binary_search(&(i, q)).is_err() {
                found.push((pos[q as usize].distance_squared(p), q));
            }
        }
    }
    found.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    found.dedup_by_key(|x| x.1);
    found.truncate(nbrs.k);
    found.into_iter().map(|(_, q)| q).collect()
}

/// Removes every (i, j) of `pairs` from row i, keeping the rows' order.
fn drop_pairs(nbrs: &mut Neighbours, pairs: &mut Vec<(u32, u32)>) {
    pairs.par_sort_unstable();
    pairs.dedup();
    let k = nbrs.k;
    nbrs.ids.par_chunks_mut(k).enumerate().for_each(|(i, row)| {
        let i = i as u32;
        let from = pairs.partition_point(|&(a, _)| a < i);
        let to = pairs.partition_point(|&(a, _)| a <= i);
        let split = &pairs[from..to];
        if split.is_empty() {
            return;
        }
        let mut kept = 0;
        for s in 0..row.len() {
            let j = row[s];
            if j == NONE {
                break;
            }
            if split.binary_search(&(i, j)).is_err() {
                row[kept] = j;
                kept += 1;
            }
        }
        row[kept..].fill(NONE);
    });
}

/// Members of a neighbourhood: the point and its k ≤ 128 neighbours.
const MAX_MEMBERS: usize = 129;

/// How a point's neighbourhood splits: its neighbours on the other layer, and the plane between
/// the layers (its normal, and the height over the point where the gap is cut), by which the
/// row is refilled from its own layer.
struct Split {
    other: Vec<u32>,
    normal: glam::DVec3,
    cut: f64,
    own_low: bool,
    radius: f64,
}

impl Split {
    /// For a point at offset `d` from the split point: whether it lies on the split point's own
    /// side of the cut, or `None` beyond `REFILL_REACH` of its radius, where the cut says
    /// nothing.
    fn side_within_reach(&self, d: glam::DVec3) -> Option<bool> {
        if d.length_squared() > (REFILL_REACH * self.radius).powi(2) {
            return None;
        }
        let h = d.dot(self.normal);
        Some(if self.own_low {
            h < self.cut
        } else {
            h > self.cut
        })
    }
}

/// How the neighbourhood of `i` splits into two layers (`None` for one layer).
fn other_layer(pos: &[Vec3], nbrs: &Neighbours, alive: &[bool], i: u32) -> Option<Split> {
    // On the stack: this runs for every point and nearly always ends at the first look.
    let mut members = [0u32; MAX_MEMBERS];
    let mut offsets = [glam::DVec3::ZERO; MAX_MEMBERS];
    let p = pos[i as usize];
    let mut m = 0;
    for j in std::iter::once(i).chain(nbrs.of(i).iter().copied()) {
        if alive[j as usize] && m < MAX_MEMBERS {
            members[m] = j;
            offsets[m] = (pos[j as usize] - p).as_dvec3();
            m += 1;
        }
    }
    if m < 2 * MIN_LAYER {
        return None;
    }
    let (members, offsets) = (&members[..m], &offsets[..m]);
    let (first, spreads) = plane_and_spreads(offsets)?;
    let radius = offsets.iter().map(|d| d.length()).fold(0.0, f64::max);
    let first = if gap_stands_out(offsets, first) {
        first
    } else if let Some(normal) =
        layers_plane(offsets, first, radius).filter(|&n| gap_stands_out(offsets, n))
    {
        normal
    } else if spreads[0] > THICK_SPREAD * spreads[1] {
        // Layers about as far apart as the neighbourhood is wide (a plate two spacings thick):
        // the spread across them is no longer clearly the least, and the least-spread axis
        // tilts across them wherever one side's points sit off-centre, so that over it the
        // heights show no gap (a 60 × 40 plate: 413 triangles joined its faces through it). The
        // plane of the nearest members is the point's own layer's.
        let (_, near) = tangent_plane(&offsets[..NEAR_MEMBERS.min(m)])?;
        if !gap_stands_out(offsets, near) {
            return None;
        }
        near
    } else {
        return None;
    };
    // Heights over the plane, split at their widest gap. The plane of the whole neighbourhood
    // tilts when the two layers' points are unevenly spread (at a sheet's corner), which smears
    // the heights; so the split is redone over the mean plane of the two groups, which is the
    // layers' own when they are parallel.
    let mut normal = first;
    let mut split = None;
    for _ in 0..3 {
        let (heights, at) = widest_gap(offsets, members, normal);
        let group = |r: std::ops::Range<usize>| -> Vec<glam::DVec3> {
            heights[r].iter().map(|&(_, s)| offsets[s]).collect()
        };
        let m = heights.len();
        let (Some((_, low)), Some((_, high))) = (
            tangent_plane(&group(0..at + 1)),
            tangent_plane(&group(at + 1..m)),
        ) else {
            return None;
        };
        // Layers are parallel; the two faces of a crease are not.
        if low.dot(high).abs() < PARALLEL_COS {
            return None;
        }
        let high = if low.dot(high) < 0.0 { -high } else { high };
        split = Some((heights, at, normal));
        normal = (low + high).normalize_or(normal);
    }
    let (heights, at, normal) = split?;
    let m = heights.len();
    let gap = heights[at + 1].0 - heights[at].0;
    let spread = (heights[at].0 - heights[0].0).max(heights[m - 1].0 - heights[at + 1].0);
    let apart = gap > GAP_OVER_SPREAD as f64 * spread || separation(&heights, at) > MIN_SEPARATION;
    if !apart || gap <= MIN_GAP as f64 * radius {
        return None;
    }
    // Member 0 is the point itself.
    let own_low = heights[..=at].iter().any(|&(_, s)| s == 0);
    let other = if own_low {
        &heights[at + 1..]
    } else {
        &heights[..=at]
    };
    Some(Split {
        other: other.iter().map(|&(_, s)| members[s]).collect(),
        normal,
        cut: 0.5 * (heights[at].0 + heights[at + 1].0),
        own_low,
        radius,
    })
}

/// How far apart the mean heights of the groups below and above the gap after `at` are, in
/// their pooled standard deviation (infinite for two exact planes).
fn separation(heights: &[(f64, usize)], at: usize) -> f64 {
    let mean_and_squares = |group: &[(f64, usize)]| {
        let mean = group.iter().map(|h| h.0).sum::<f64>() / group.len() as f64;
        let squares: f64 = group.iter().map(|h| (h.0 - mean).powi(2)).sum();
        (mean, squares)
    };
    let (low, low_squares) = mean_and_squares(&heights[..=at]);
    let (high, high_squares) = mean_and_squares(&heights[at + 1..]);
    // Two means spend two of the heights' degrees of freedom.
    let deviation = ((low_squares + high_squares) / (heights.len() - 2) as f64).sqrt();
    (high - low) / deviation
}

/// The plane of two layers whose points the neighbourhood's own plane (`first`) mixes: in a
/// random sampling the two sides' points are spread unevenly, and the plane through all of
/// them tilts towards the layers by up to ~15°, enough to smear their heights together (a
/// 0.6-spacing plate: a third of its points kept the other side's neighbours, 12043 triangles
/// bridged it). The points above `first` and those below are mostly the two layers; when their
/// own planes are parallel, their mean normal is the layers'. `None` when the neighbourhood is
/// too flat over `first` to hold two layers `MIN_GAP` apart, or the two halves are no layers.
fn layers_plane(offsets: &[glam::DVec3], first: glam::DVec3, radius: f64) -> Option<glam::DVec3> {
    let (lo, hi) = offsets
        .iter()
        .map(|d| d.dot(first))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), h| {
            (lo.min(h), hi.max(h))
        });
    if hi - lo <= 2.0 * MIN_GAP as f64 * radius {
        return None;
    }
    let centre = offsets.iter().sum::<glam::DVec3>() / offsets.len() as f64;
    let mut above = [glam::DVec3::ZERO; MAX_MEMBERS];
    let mut below = [glam::DVec3::ZERO; MAX_MEMBERS];
    let (mut na, mut nb) = (0, 0);
    for &d in offsets {
        if (d - centre).dot(first) > 0.0 {
            above[na] = d;
            na += 1;
        } else {
            below[nb] = d;
            nb += 1;
        }
    }
    if na < MIN_LAYER || nb < MIN_LAYER {
        return None;
    }
    let (_, up) = tangent_plane(&above[..na])?;
    let (_, down) = tangent_plane(&below[..nb])?;
    if up.dot(down).abs() < PARALLEL_COS {
        return None;
    }
    let down = if up.dot(down) < 0.0 { -down } else { down };
    Some((up + down).normalize_or(first))
}

/// The first look: whether, over the neighbourhood's own plane, the widest gap between
/// consecutive heights (with `MIN_LAYER` members on each side) is more than `PREFILTER_GAP` of
/// the height range. One surface, noisy or curved, spreads its heights without such a gap;
/// two layers keep one even over a plane tilted towards them.
fn gap_stands_out(offsets: &[glam::DVec3], normal: glam::DVec3) -> bool {
    let mut h = [0f64; MAX_MEMBERS];
    let m = offsets.len();
    for (x, d) in h.iter_mut().zip(offsets) {
        *x = d.dot(normal);
    }
    let h = &mut h[..m];
    if !may_hold_a_wide_gap(h) {
        return false;
    }
    h.sort_unstable_by(f64::total_cmp);
    let widest = (MIN_LAYER - 1..m - MIN_LAYER)
        .map(|g| h[g + 1] - h[g])
        .fold(0.0, f64::max);
    widest > PREFILTER_GAP * (h[m - 1] - h[0])
}

/// Buckets over the height range for `may_hold_a_wide_gap`.
const GAP_BUCKETS: u32 = 32;

/// A necessary condition for a gap wider than `PREFILTER_GAP` of the range between two
/// consecutive heights, found without sorting them: such a gap spans more than 8 of 32 equal
/// buckets, so 7 whole buckets in a row hold no height. A height that rounding could put in
/// either of two buckets fills neither, so a bucket is only ever counted full when a height
/// surely lies in it. Most neighbourhoods of one surface fill every such run, and are
/// dismissed here instead of by a sort.
fn may_hold_a_wide_gap(h: &[f64]) -> bool {
    const _: () = assert!(PREFILTER_GAP * GAP_BUCKETS as f64 >= 8.0);
    const EMPTY_RUN: u32 = 7;
    // Far above the rounding of the scaled height (a few units in 1e-16), far below a bucket.
    const AMBIGUOUS: f64 = 1e-9;
    let (lo, hi) = h
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| {
            (lo.min(x), hi.max(x))
        });
    let range = hi - lo;
    if range == 0.0 {
        // All heights equal: no gap.
        return false;
    }
    if !range.is_finite() {
        // Not finite: the exact test decides.
        return true;
    }
    let scale = GAP_BUCKETS as f64 / range;
    let mut filled = 0u32;
    for &x in h {
        let t = (x - lo) * scale;
        let within = t - t.floor();
        if (AMBIGUOUS..1.0 - AMBIGUOUS).contains(&within) && t < GAP_BUCKETS as f64 {
            filled |= 1 << (t as u32);
        }
    }
    let mut run = !filled;
    for shift in 1..EMPTY_RUN {
        run &= !filled >> shift;
    }
    run != 0
}

/// The members' heights along `normal`, sorted (with each member's index in `offsets`), and
/// the index after which the widest gap between consecutive heights opens, leaving at least
/// `MIN_LAYER` members on each side.
fn widest_gap(
    offsets: &[glam::DVec3],
    members: &[u32],
    normal: glam::DVec3,
) -> (Vec<(f64, usize)>, usize) {
    let mut heights: Vec<(f64, usize)> = offsets
        .iter()
        .enumerate()
        .map(|(s, d)| (d.dot(normal), s))
        .collect();
    heights.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(members[a.1].cmp(&members[b.1])));
    let m = heights.len();
    let (mut best, mut at) = (f64::NEG_INFINITY, MIN_LAYER - 1);
    for g in MIN_LAYER - 1..m - MIN_LAYER {
        let jump = heights[g + 1].0 - heights[g].0;
        if jump > best {
            (best, at) = (jump, g);
        }
    }
    (heights, at)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn split(pos: &[Vec3], nbrs: &mut Neighbours, alive: &[bool]) -> usize {
        let workers = Workers::new(1).unwrap();
        split_layers(pos, nbrs, alive, &workers, &mut || Ok(()))
            .unwrap()
            .len()
    }

    fn rows(pos: &[Vec3], k: usize) -> Neighbours {
        // Brute force: the k nearest others of every point.
        let mut ids = Vec::new();
        for (i, p) in pos.iter().enumerate() {
            let mut d: Vec<(f32, u32)> = pos
                .iter()
                .enumerate()
                .filter(|&(j, _)| j != i)
                .map(|(j, q)| (p.distance_squared(*q), j as u32))
                .collect();
            d.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            ids.extend(d.iter().take(k).map(|x| x.1));
        }
        Neighbours { k, ids }
    }

    fn grid(z: f32, shift: f32) -> Vec<Vec3> {
        (0..100)
            .map(|i| Vec3::new((i % 10) as f32 + shift, (i / 10) as f32 + shift, z))
            .collect()
    }

    /// Every point of two 10 × 10 sheets (`grid`, the first 100 points one sheet) away from
    /// the sheets' border has only neighbours on its own sheet.
    fn assert_inner_rows_keep_their_sheet(nbrs: &Neighbours, n: usize) {
        let inner = |i: u32| (2..8).contains(&(i % 100 % 10)) && (2..8).contains(&(i % 100 / 10));
        for i in (0..n as u32).filter(|&i| inner(i)) {
            let low = i < 100;
            assert!(
                nbrs.of(i).iter().all(|&j| (j < 100) == low),
                "point {i} keeps a neighbour on the other sheet: {:?}",
                nbrs.of(i)
            );
        }
    }

    #[test]
    fn two_close_sheets_are_split_and_one_sheet_is_not() {
        let mut pos = grid(0.0, 0.0);
        pos.extend(grid(0.3, 0.5));
        let mut nbrs = rows(&pos, 12);
        let alive = vec![true; pos.len()];
        assert!(split(&pos, &mut nbrs, &alive) > 0);
        // Away from the sheets' border (at a corner the neighbourhood is so lopsided that the
        // first look may miss the layers; the catalogue's 30 × 30 sheets check that no
        // triangle joins them even there).
        assert_inner_rows_keep_their_sheet(&nbrs, pos.len());
        let single = grid(0.0, 0.0);
        let mut nbrs = rows(&single, 12);
        assert_eq!(split(&single, &mut nbrs, &[true; 100]), 0);
    }

    /// Gaussian heights (Box–Muller over a fixed LCG), `sigma` wide.
    fn noise(state: &mut u64, sigma: f32) -> f32 {
        let mut unit = || {
            *state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((*state >> 11) as f64 / (1u64 << 53) as f64).max(1e-12)
        };
        let (a, b) = (unit(), unit());
        sigma * ((-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()) as f32
    }

    #[test]
    fn two_noisy_sheets_ten_noise_widths_apart_are_split_and_one_noisy_sheet_is_not() {
        // Sheets 0.3 spacings apart with noise a tenth of that: each sheet's heights range over
        // ~3.5σ, so the gap between them (~6σ) is under three ranges, but their mean heights
        // are 10σ apart.
        let sigma = 0.03;
        let mut state = 3;
        let mut noisy = |z: f32, shift: f32| -> Vec<Vec3> {
            grid(z, shift)
                .into_iter()
                .map(|p| p + Vec3::Z * noise(&mut state, sigma))
                .collect()
        };
        let mut pos = noisy(0.0, 0.0);
        pos.extend(noisy(10.0 * sigma, 0.5));
        let mut nbrs = rows(&pos, 24);
        let alive = vec![true; pos.len()];
        split(&pos, &mut nbrs, &alive);
        assert_inner_rows_keep_their_sheet(&nbrs, pos.len());
        for seed in 1..=20 {
            let mut state = seed;
            let single: Vec<Vec3> = grid(0.0, 0.0)
                .into_iter()
                .map(|p| p + Vec3::Z * noise(&mut state, 3.0 * sigma))
                .collect();
            let mut nbrs = rows(&single, 24);
            assert_eq!(split(&single, &mut nbrs, &[true; 100]), 0, "seed {seed}");
        }
    }

    #[test]
    fn the_bucket_prefilter_never_dismisses_a_wide_gap() {
        // Heights with a gap just over the prefilter's share of their range, at every offset
        // and scale: the buckets must pass each to the sort. Evenly spread heights must not.
        let mut state = 7u64;
        let mut unit = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for trial in 0..2000 {
            let (offset, scale) = (unit() * 10.0 - 5.0, 10f64.powi(trial % 7 - 3));
            let at = 0.1 + 0.5 * unit();
            let gap = PREFILTER_GAP * (1.0 + 1e-6);
            let mut h: Vec<f64> = (0..24)
                .map(|_| {
                    let x = unit() * (1.0 - gap);
                    if x < at { x } else { x + gap }
                })
                .collect();
            h.push(0.0);
            h.push(1.0);
            let h: Vec<f64> = h.iter().map(|x| offset + scale * x).collect();
            assert!(may_hold_a_wide_gap(&h), "trial {trial}: {h:?}");
        }
        let even: Vec<f64> = (0..=64).map(|i| i as f64 / 64.0).collect();
        assert!(!may_hold_a_wide_gap(&even));
        assert!(!may_hold_a_wide_gap(&[2.0; 9]));
    }

    #[test]
    fn a_right_angle_crease_is_not_split() {
        // Two half-planes meeting at 90° along the y axis.
        let mut pos = Vec::new();
        for i in 0..8 {
            for j in 0..10 {
                pos.push(Vec3::new(i as f32, j as f32, 0.0));
                if i > 0 {
                    pos.push(Vec3::new(0.0, j as f32, i as f32));
                }
            }
        }
        let mut nbrs = rows(&pos, 16);
        let alive = vec![true; pos.len()];
        assert_eq!(split(&pos, &mut nbrs, &alive), 0);
    }
}
