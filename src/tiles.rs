//! Growing in parallel: the cloud is cut into tiles, each grown on its own, and the seams
//! between them are grown afterwards by the one front that sees everything.
//!
//! A tile is a leaf cube of the octree over the grid's cells (at most `TILE_POINTS` points).
//! Inside a tile the growth is the ordinary one — seeds, three passes — over the tile's *core*:
//! the points whose k nearest neighbours all lie in the tile, farther from its faces than their
//! k-th neighbour. The cubes are convex and disjoint, so triangles of two tiles cannot cross;
//! and since a core point is a neighbourhood away from the faces, the intersection and
//! covering guards inside a tile see every point and triangle they would see in a serial run.
//! The points near the faces (the seam) are left free; the caller then puts all the tiles'
//! triangles in one mesh, whose boundary is one front, and grows it into the seams with the
//! full guards (fronts meeting across a seam glue as fronts meeting anywhere do).
//!
//! The tiles depend on the cloud only, each tile's growth is sequential, and the tiles'
//! triangles are put together in tile order: the mesh is the same for any thread count.

use crate::Error;
use crate::front::Builder;
use crate::grid::Tile;
use crate::knn::{NONE, Neighbours};
use crate::pipeline::Workers;
use crate::progress::{CancelFlag, Reporter, Stage};
use crate::rules::Rules;
use crate::seed;
use glam::Vec3;
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Duration;

/// Points per tile at most. A tile's seam is about a neighbourhood wide on each face, so the
/// share of points left to the serial seam growth falls like 1/√points: ~10% at this size on a
/// scanned surface, while a million points still make ~60 tiles to share out.
pub(crate) const TILE_POINTS: usize = 1 << 15;

/// A point belongs to its tile's core when it is farther from the tile's faces than this share
/// of the distance to its k-th neighbour. Half a neighbourhood keeps a tile's triangles (and
/// the prisms the covering guard looks under) off the faces, while the cores of two tiles stay
/// within two neighbour hops of each other, near enough to agree on orientation.
const CORE_MARGIN: f32 = 0.5;

/// The points the tiles are cut from: positions, the caller's coordinates (for the
/// intersection guard), neighbours and which points may be meshed.
#[derive(Clone, Copy)]
pub(crate) struct Points<'a> {
    pub pos: &'a [Vec3],
    pub exact: &'a [glam::DVec3],
    pub nbrs: &'a Neighbours,
    pub alive: &'a [bool],
    pub separated: &'a crate::layers::Separated,
}

/// What the tiles grew: triangles (cloud indices) in tile order, and the seeds they used.
pub(crate) struct Grown {
    pub triangles: Vec<[u32; 3]>,
    /// The vertices on the tiles' fronts.
    pub front: Vec<u32>,
    pub seeds: usize,
}

/// Grows every tile, in parallel on `workers`, while the caller's thread reports progress (the
/// callback is not `Send`) and passes a cancel on to the tiles.
pub(crate) fn grow_tiles(
    tiles: &[Tile],
    cloud: &Points,
    params: &crate::Params,
    workers: &Workers,
    rep: &mut Reporter,
) -> Result<Grown, Error> {
    let Points { pos, nbrs, .. } = *cloud;
    let cancel = AtomicBool::new(false);
    let done = AtomicUsize::new(0);
    let total = pos.len().max(1);
    let grown = std::thread::scope(|scope| {
        let work = scope.spawn(|| {
            workers.run(|| {
                tiles
                    .par_iter()
                    .map(|tile| {
                        let grown = grow_tile(tile, cloud, params, &cancel);
                        done.fetch_add((tile.end - tile.start) as usize, Ordering::Relaxed);
                        grown
                    })
                    .collect::<Result<Vec<Grown>, Error>>()
            })
        });
        while !work.is_finished() {
            std::thread::sleep(Duration::from_millis(2));
            if cancel.load(Ordering::Relaxed) {
                continue;
            }
            let fraction = done.load(Ordering::Relaxed) as f32 / total as f32;
            if rep.tick(Stage::Growth, 0.9 * fraction).is_err() {
                cancel.store(true, Ordering::Relaxed);
            }
        }
        match work.join() {
            Ok(grown) => grown,
            Err(panic) => std::panic::resume_unwind(panic),
        }
    })?;
    if cancel.load(Ordering::Relaxed) {
        // The callback said stop after the last tile had finished: it is not called again.
        return Err(Error::Cancelled);
    }
    let mut all = Grown {
        triangles: Vec::with_capacity(grown.iter().map(|g| g.triangles.len()).sum()),
        front: Vec::new(),
        seeds: 0,
    };
    for g in grown {
        all.triangles.extend_from_slice(&g.triangles);
        all.front.extend_from_slice(&g.front);
        all.seeds += g.seeds;
    }
    drop_small_patches(&mut all, pos.len(), nbrs.k);
    rep.tick(Stage::Growth, 0.9)?;
    orient_consistently(
        &mut all.triangles,
        &all.front,
        pos,
        nbrs,
        cloud.separated,
        &mut || rep.tick(Stage::Growth, 0.9),
    )?;
    Ok(all)
}

/// Takes out the tiles' patches of fewer than `k` points: seeds that could not grow, whose
/// orientation is their seed's guess and too small to be set right by the votes across the
/// seams. Grown on, they spread it: a 60 × 40 plate two spacings thick, whose faces the
/// octree's middle plane runs between (its tiles' cores held ~50 points), came out with 44% of
/// its faces turned inward and cracks of hundreds of edges where the two orientations met. Their
/// points are left to the seam growth, which reaches them from the patches around or re-seeds
/// there beside meshed points (a few hundred points of a million on igea 1M).
fn drop_small_patches(grown: &mut Grown, n: usize, k: usize) {
    let mut sets = crate::unionfind::UnionFind::new(n);
    for t in &grown.triangles {
        sets.union(t[0], t[1]);
        sets.union(t[1], t[2]);
    }
    let mut in_patch = vec![false; n];
    for t in &grown.triangles {
        for &v in t {
            in_patch[v as usize] = true;
        }
    }
    let mut points = vec![0u32; n];
    for v in 0..n as u32 {
        if in_patch[v as usize] {
            points[sets.find(v) as usize] += 1;
        }
    }
    let big = |sets: &mut crate::unionfind::UnionFind, v: u32| {
        points[sets.find(v) as usize] as usize >= k
    };
    grown.triangles.retain(|t| big(&mut sets, t[0]));
    grown.front.retain(|&v| big(&mut sets, v));
}

/// Grows one tile's core with the ordinary builder, over the tile's own points renumbered from
/// zero and their neighbour lists cut to the tile.
fn grow_tile(
    tile: &Tile,
    cloud: &Points,
    params: &crate::Params,
    cancel: &AtomicBool,
) -> Result<Grown, Error> {
    let Points {
        pos,
        exact,
        nbrs,
        alive,
        separated,
    } = *cloud;
    let (start, end) = (tile.start as usize, tile.end as usize);
    let k = nbrs.k;
    let local_pos = &pos[start..end];
    let mut ids = vec![NONE; (end - start) * k];
    let mut core = vec![false; end - start];
    for i in start..end {
        let row = nbrs.of(i as u32);
        let local_row = &mut ids[(i - start) * k..(i - start + 1) * k];
        let mut kept = 0;
        for &j in row {
            if (start..end).contains(&(j as usize)) {
                local_row[kept] = j - tile.start;
                kept += 1;
            }
        }
        let p = pos[i];
        let wall = (p - tile.lo).min(tile.hi - p).min_element();
        core[i - start] = alive[i]
            && row
                .last()
                .is_some_and(|&j| CORE_MARGIN * pos[j as usize].distance(p) < wall);
    }
    let local_nbrs = Neighbours { k, ids };
    let mut b = Builder::new(
        local_pos,
        &exact[start..end],
        &local_nbrs,
        &core,
        Rules::from_params(params),
    );
    b.hole_edges = params.max_hole_edges;
    b.keep_apart(separated, tile.start);
    let mut ticker = CancelFlag(cancel);
    let mut seeds = 0;
    for p1 in seed::seed_order(local_pos) {
        if !core[p1 as usize] || b.mesh.in_mesh(p1) {
            continue;
        }
        if seed::try_seed(&mut b, p1) {
            seeds += 1;
            b.grow_all_passes(&mut ticker, end - start)?;
        }
    }
    let triangles = b
        .mesh
        .live_triangles()
        .into_iter()
        .map(|t| t.map(|v| v + tile.start))
        .collect();
    let front = (0..(end - start) as u32)
        .filter(|&v| b.mesh.on_front(v))
        .map(|v| v + tile.start)
        .collect();
    Ok(Grown {
        triangles,
        front,
        seeds,
    })
}

/// Neighbours this far off a vertex's tangent plane (as a share of their distance) do not vote
/// on orientation: across a thin part the two sheets face opposite ways and must stay so.
const MAX_VOTE_ELEVATION: f32 = 0.5;

/// Makes the tiles' triangles agree in orientation. Each tile oriented its fronts on its own
/// (its first seed looks away from its neighbours' centroid, which only means outward on the
/// cloud's hull); two surface patches on either side of a seam could face opposite ways, and
/// the seam growth can never join those. Each connected patch gets a vote against every patch
/// near it — the dot products of the vertex normals of neighbouring points, from neighbours that
/// lie in the tangent plane — and the patches are flipped along the strongest votes first (a
/// maximum spanning forest), the largest patch of each group keeping its own orientation.
///
/// The two sides of a thin part share no tangent plane, so hardly a vote joins them; each
/// side's group would keep its own largest patch's guess (or a few stray votes near the rim
/// would decide), and where the two sides' fronts meet at the part's rim, opposite guesses
/// leave a crack all along it (60 × 40 plates three spacings thick: one face turned inward,
/// cracks of up to ~580 edges). The layer split's pairs vote too: the two sides of a part face
/// away from each other. Returns, per point, whether it is a vertex of a patch that was turned.
pub(crate) fn orient_consistently(
    tris: &mut [[u32; 3]],
    front: &[u32],
    pos: &[Vec3],
    nbrs: &Neighbours,
    separated: &crate::layers::Separated,
    tick: &mut dyn FnMut() -> Result<(), Error>,
) -> Result<Vec<bool>, Error> {
    let n = pos.len();
    // The patches: plain sets, whose roots are their smallest members as the groups' are.
    let mut sets = crate::unionfind::UnionFind::new(n);
    for t in tris.iter() {
        sets.union(t[0], t[1]);
        sets.union(t[1], t[2]);
    }
    tick()?;
    let mut normal = vec![Vec3::ZERO; n];
    let mut meshed = vec![false; n];
    for t in tris.iter() {
        let p = t.map(|v| pos[v as usize]);
        let area_normal = (p[1] - p[0]).cross(p[2] - p[0]);
        for &v in t {
            normal[v as usize] += area_normal;
            meshed[v as usize] = true;
        }
    }
    let patch: Vec<u32> = (0..n as u32).map(|v| sets.find(v)).collect();
    let mut size = vec![0u32; n];
    for v in 0..n {
        if meshed[v] {
            size[patch[v] as usize] += 1;
        }
    }
    tick()?;
    let mut votes: std::collections::HashMap<(u32, u32), f64> = Default::default();
    // Two tiles' cores are a seam apart: the votes come from the front vertices and reach two
    // neighbour hops, across the seam's free points.
    let mut seen = vec![u32::MAX; n];
    for &a in front {
        let a = a as usize;
        let na = normal[a].normalize_or_zero();
        let hops = std::iter::once(a as u32)
            .chain(nbrs.of(a as u32).iter().copied())
            .flat_map(|x| nbrs.of(x).iter().copied());
        for b in hops {
            let b = b as usize;
            if seen[b] == a as u32 || !meshed[b] || patch[a] == patch[b] {
                continue;
            }
            seen[b] = a as u32;
            let nb = normal[b].normalize_or_zero();
            let d = pos[b] - pos[a];
            let reach = MAX_VOTE_ELEVATION * d.length();
            if na.dot(d).abs() > reach || nb.dot(d).abs() > reach {
                continue;
            }
            let key = (patch[a].min(patch[b]), patch[a].max(patch[b]));
            *votes.entry(key).or_default() += na.dot(nb) as f64;
        }
    }
    tick()?;
    // The layer pairs add their votes to the tangent ones of the same pair of patches: near
    // the rim of a plate three spacings thick, a few tangent votes from one face to the other
    // (-0.23 in all) alone tied the faces, and turned one against the other; the faces'
    // hundred layer pairs outweigh them.
    for &(a, b) in separated.pairs() {
        let (a, b) = (a as usize, b as usize);
        if a > b || !meshed[a] || !meshed[b] || patch[a] == patch[b] {
            continue;
        }
        let facing = normal[a]
            .normalize_or_zero()
            .dot(normal[b].normalize_or_zero());
        let key = (patch[a].min(patch[b]), patch[a].max(patch[b]));
        // Facing away from each other is agreement.
        *votes.entry(key).or_default() -= facing as f64;
    }
    let mut edges: Vec<((u32, u32), f64)> = votes.into_iter().collect();
    edges.sort_unstable_by(|x, y| y.1.abs().total_cmp(&x.1.abs()).then(x.0.cmp(&y.0)));
    let mut groups = Parity::new(n);
    for ((a, b), vote) in edges {
        groups.union(a, b, vote < 0.0);
    }
    // The reference of each group: its largest patch (lowest index on ties).
    let mut reference: std::collections::HashMap<u32, (u32, u32)> = Default::default();
    for v in 0..n as u32 {
        if !meshed[v as usize] || patch[v as usize] != v {
            continue;
        }
        let (root, _) = groups.find(v);
        let e = reference.entry(root).or_insert((v, size[v as usize]));
        if size[v as usize] > e.1 {
            *e = (v, size[v as usize]);
        }
    }
    // Each patch is turned or not as a whole: decided once, at its root, not per triangle.
    let mut turned = vec![false; n];
    for v in 0..n as u32 {
        if meshed[v as usize] && patch[v as usize] == v {
            let (root, parity) = groups.find(v);
            let (_, reference_parity) = groups.find(reference[&root].0);
            turned[v as usize] = parity != reference_parity;
        }
    }
    for t in tris.iter_mut() {
        if turned[patch[t[0] as usize] as usize] {
            t.swap(1, 2);
        }
    }
    tick()?;
    Ok((0..n)
        .map(|v| meshed[v] && turned[patch[v] as usize])
        .collect())
}

/// Union-find whose members carry a parity relative to their root ("flipped or not").
struct Parity {
    parent: Vec<u32>,
    flip: Vec<bool>,
}

impl Parity {
    fn new(n: usize) -> Parity {
        Parity {
            parent: (0..n as u32).collect(),
            flip: vec![false; n],
        }
    }

    /// The root of `x` and the parity of `x` relative to it; the path is pointed at the root
    /// in a second walk, with no list of it kept.
    fn find(&mut self, x: u32) -> (u32, bool) {
        let (mut root, mut parity) = (x, false);
        while self.parent[root as usize] != root {
            parity ^= self.flip[root as usize];
            root = self.parent[root as usize];
        }
        // Each node on the path takes the parity left between it and the root.
        let (mut y, mut left) = (x, parity);
        while self.parent[y as usize] != y {
            let (up, own) = (self.parent[y as usize], self.flip[y as usize]);
            self.parent[y as usize] = root;
            self.flip[y as usize] = left;
            left ^= own;
            y = up;
        }
        (root, parity)
    }

    /// Joins the sets of `a` and `b` so that their parities differ by `odd`; a pair already in
    /// one set is left as it is (the stronger votes came first).
    fn union(&mut self, a: u32, b: u32, odd: bool) {
        let (ra, pa) = self.find(a);
        let (rb, pb) = self.find(b);
        if ra == rb {
            return;
        }
        let (child, root) = if ra < rb { (rb, ra) } else { (ra, rb) };
        self.parent[child as usize] = root;
        self.flip[child as usize] = pa ^ pb ^ odd;
    }
}
