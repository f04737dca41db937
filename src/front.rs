//! Growing the mesh: the builder that checks and adds patches, and the front expansion loop.
//!
//! Edges are expanded in first-in first-out order, so the front moves out from its seed as a
//! ring and meets itself late. A front edge is named by its start vertex (a vertex has one
//! outgoing front edge, see `mesh`), so the queue holds vertices and never goes stale in a
//! harmful way: popping u expands whatever u→next[u] is then. An edge with no valid candidate
//! stays on the front; it is queued again only when a new triangle touches one of its ends, so
//! every queue entry is paid for by a triangle and the loop is O(k·n).

use crate::Error;
use crate::geometry::{clearly_apart, min_max_angle, triangles_intersect_f64};
use crate::knn::Neighbours;
use crate::mesh::{Mesh, NONE, PatchEffect, PatchScratch, ball_meets_box};
use crate::progress::{Stage, Ticker};
use crate::rules::Rules;
use crate::unionfind::UnionFind;
use glam::Vec3;
use std::collections::VecDeque;

/// A short front loop rings a tube when the triangles along it face, on average, no more
/// across the loop's plane than this (cos 70°): around a hole they face across it (0.8–1 on
/// the raw bunny scans' holes), around a tube along it (torus rings: 0.2–0.26).
const RING_MAX_ACROSS: f32 = 0.35;
/// ... and when they face away from the loop's centre (or all towards it), on average, by at
/// least this (cos 37°): a ring's triangles are the tube's, which face away from its axis
/// (torus rings 2–3 spacings in radius: 0.88–0.95; crumpled loops of the raw bunny scans:
/// up to 0.73).
const RING_MIN_OUTWARD: f32 = 0.8;
/// ... and when it has at least this many edges: a tube is meshed only if it is some spacings
/// round.
const RING_MIN_EDGES: usize = 6;

/// Largest angle allowed in the second triangle of a gluing patch (the ear that keeps the
/// glued vertex manifold): it is not chosen by the rules, so it gets this shape bound instead.
const MAX_EAR_ANGLE_DEG: f32 = 150.0;
/// Free angle (degrees) under which a front vertex is closed by its ear first, before the
/// candidates of its edges compete: the angle of an equilateral triangle, below which any
/// other triangle on either edge would leave a still narrower notch. A wider threshold makes
/// slivers: an ear is not chosen by the score, and a wide ear between edges of unequal length
/// has a small angle opposite the short one.
pub(crate) const EAR_ANGLE_DEG: f32 = 60.0;
/// The same in the crease pass, which closes the notches the other passes left.
pub(crate) const CREASE_EAR_ANGLE_DEG: f32 = 130.0;
/// Fold allowed between an ear and its two neighbours.
const MAX_EAR_FOLD_DEG: f32 = 90.0;
/// How many of the best-scored candidates of an edge are tried against topology and the
/// intersection guard before the edge is given up.
const MAX_TRIES_PER_EDGE: usize = 8;

/// A growth triangle that folds against the triangle across its edge by between these two
/// cosines (26° to the paper's 60°) is checked for facing the other side of the surface than
/// the mesh around it (`surface_side`): a front turning over at a crease does so in such
/// steps. Smaller folds are a smooth surface's, whose triangles cannot face away; larger ones
/// are the crease pass's, which crosses knife edges, where the plane of a neighbourhood is one
/// face's and the other face's triangles face away from it rightly.
const SIDE_CHECK_MIN_COS: f32 = 0.5;
const SIDE_CHECK_MAX_COS: f32 = 0.9;

/// Limits a patch must meet beyond topology.
#[derive(Clone, Copy)]
pub(crate) struct PatchLimits {
    /// Minimum cosine between a new triangle's normal and each neighbour across a shared edge.
    pub cos_fold: f32,
    /// Largest angle allowed in the triangles after the first (radians).
    pub max_secondary_angle: f32,
    /// Whether a front vertex under the patch refuses it, as a free point always does. The
    /// growth needs it (a triangle over another part of the front is a second layer); a hole's
    /// closing triangles may lie over the front vertices of a neighbouring hole.
    pub guard_front_points: bool,
    /// Whether points under the patch refuse it at all (only a 3-edge hole's closing triangle
    /// goes without).
    pub guard_points: bool,
    /// Whether the intersection guard also looks one ring of triangles further: hole
    /// triangles span a loop, wider than the neighbourhoods of their own vertices.
    pub wide_guard: bool,
    /// Whether a triangle stacked on a nearby one refuses the patch (see `stacking`): always,
    /// but in the hole fillers' sweeps under the covering guard, whose loops on a crumpled spot
    /// (overlapping scans) often close only over it (guarded too: a multi-scan sphere 33 → 37
    /// loops, igea 1M 6 → 7); the later sweeps use it in place of the free sectors.
    pub guard_stacking: bool,
    /// Whether no edge may join two points the layer split put on two layers: always but in
    /// the hole fillers' sweeps under the covering guard. The growth's candidates come from
    /// the split rows, but a glue's ear and a triangle's edge to the far end of its front edge
    /// join points through no row (a plate 0.63 spacing thick: 185 → 22 triangles joining its
    /// faces, 31 → 6 loops); a hole's loop at the bunny's base, where the surface folds back,
    /// closes only across such a pair in those sweeps (guarded there too: the bunny 5 → 9
    /// loops).
    pub keep_layers_apart: bool,
    /// How far a new edge may reach, as a multiple of the k-nearest radius of the farther-
    /// reaching of its two ends (see `within_reach`): 1 for the growth's patches, ears and glues
    /// alike, more for the hole fillers, infinite for no bound.
    pub edge_reach: f32,
    /// Whether each corner at a front vertex must lie in that vertex's free sector (see
    /// `corners_fit_sectors`).
    pub corners_in_sectors: bool,
}

impl PatchLimits {
    /// These limits, folding as far as the crease pass lets the growth when the patch's
    /// triangles are as well shaped as that pass asks (smallest angle, in radians, at least its
    /// 25°): a patch at a sharp edge goes in with good triangles, a sliver there does not.
    pub(crate) fn crease_folds_if_shaped(self, smallest_angle: f32) -> PatchLimits {
        self.crease_folds_if_at_least(smallest_angle, crate::rules::CREASE_MIN_ANGLE_DEG)
    }

    /// `crease_folds_if_shaped` with another smallest angle (degrees) asked of the triangles.
    pub(crate) fn crease_folds_if_at_least(
        self,
        smallest_angle: f32,
        min_angle_deg: f32,
    ) -> PatchLimits {
        if smallest_angle >= min_angle_deg.to_radians() {
            self.crease_folds()
        } else {
            self
        }
    }

    /// These limits, folding up to `degrees` (or as far as they already do, if farther).
    pub(crate) fn folding_up_to(self, degrees: f32) -> PatchLimits {
        PatchLimits {
            cos_fold: self.cos_fold.min(degrees.to_radians().cos()),
            ..self
        }
    }

    /// These limits, folding as far as the crease pass lets the growth (or as far as they
    /// already do, if farther).
    pub(crate) fn crease_folds(self) -> PatchLimits {
        self.folding_up_to(crate::rules::CREASE_FOLD_DEG)
    }
}

#[derive(Clone, Copy, PartialEq)]
enum Pass {
    Relaxed,
    Crease,
}

/// Counters of what the growth did and why edges were refused (for tuning and `--stats`).
#[derive(Debug, Default, Clone, Copy)]
pub(crate) struct GrowthStats {
    pub expansions: usize,
    pub dead_edges: usize,
    pub no_candidate: usize,
    pub refused_topology: usize,
    pub refused_fold: usize,
    pub refused_intersection: usize,
    pub refused_covering: usize,
}

pub(crate) struct Builder<'a> {
    pub stats: GrowthStats,
    /// The mesh triangle the intersection guard last found in the way (for hole repair).
    pub last_blocker: u32,
    /// The point the covering guard last found under a patch.
    last_covered: u32,
    /// The point under the last patch refused for covering one, or NONE when the last
    /// refusal had another cause.
    covered_refusal: u32,
    /// The rules a covered point must pass to be used in the move that refused it (see
    /// `expand`): the strict rules with the relaxed band's lower distance bound.
    split_rules: Rules,
    /// Front vertices whose edge found no valid move since the last pass started.
    dead: Vec<u32>,
    /// Free angle under which a front vertex is closed by its ear before anything else.
    pub ear_angle: f32,
    pub pos: &'a [Vec3],
    /// The caller's coordinates of the same points, for the intersection guard.
    pub exact: &'a [glam::DVec3],
    pub nbrs: &'a Neighbours,
    /// False for points merged into another: never meshed.
    pub alive: &'a [bool],
    pub rules: Rules,
    /// Per point: the squared distance to its k-th nearest neighbour (see `within_reach`).
    reach2: Vec<f32>,
    /// While set, a front edge whose best candidate under `rules` breaks these stricter rules
    /// waits for a later pass instead of taking the best candidate that keeps them.
    gate: Option<Rules>,
    pub mesh: Mesh,
    vstamp: Vec<u32>,
    tstamp: Vec<u32>,
    /// Triangles longer than their corners' neighbourhoods, which the guard's walk over rows
    /// can miss (see `long_triangles`); inactive unless `index_long_triangles` was called.
    long: crate::long_triangles::LongTriangles,
    /// The long triangles near the patch being checked.
    long_near: Vec<u32>,
    stamp: u32,
    queue: VecDeque<u32>,
    queued: Vec<bool>,
    /// Whether the relaxed and crease passes take the newest queued edge first (see
    /// `follow_the_front`).
    later_passes_newest_first: bool,
    scratch: Vec<(f32, u32)>,
    patch_scratch: PatchScratch,
    /// The neighbourhood the surface-side test fits its plane to, kept between calls.
    side_scratch: std::cell::Cell<Vec<glam::DVec3>>,
    /// The hole fillers' loop-triangulation tables (see `FillScratch`).
    pub(crate) fill_scratch: crate::loop_triangulation::FillScratch,
    near: Vec<u32>,
    corners: Vec<u32>,
    /// The footprints of the patch triangles the intersection guard tests (kept between calls).
    footprints: Vec<Option<crate::stacking::Footprint>>,
    /// The connected components of the mesh so far (patches only ever join them).
    components: UnionFind,
    /// A front loop this short is a hole (the caller's `max_hole_edges`): gluing it to another
    /// loop of its own component would add a handle (see `glue_adds_a_handle`).
    pub hole_edges: usize,
    /// While the candidates of one front edge are tried: the edge, the stamp its scan left on
    /// the points of N(u) ∪ N(v), and those of them a triangle may not cover, with their
    /// positions (the covering guard reads them from here, not from the whole cloud).
    around_edge: (u32, u32),
    around_stamp: u32,
    around: Vec<(u32, Vec3)>,
    /// The pairs the layer split put on two layers, and the cloud index of this builder's
    /// point 0 (a tile's builder numbers its points from the tile's start).
    separated: Option<(&'a crate::layers::Separated, u32)>,
    /// Triangles no patch may make again in their orientation: those of islands taken out for
    /// facing the wrong way (see `islands`), each from its least corner.
    banned: std::collections::HashSet<[u32; 3]>,
}

/// Triangle `t` rotated so that its least corner comes first (its orientation kept).
fn least_corner_first(t: [u32; 3]) -> [u32; 3] {
    let i = (0..3).min_by_key(|&i| t[i]).unwrap_or(0);
    [t[i], t[(i + 1) % 3], t[(i + 2) % 3]]
}

/// What a growth move adds: the triangle on the front edge, and for a glue the ear beside it.
/// Kept inline, so that a move allocates nothing.
struct Move {
    tris: [[u32; 3]; 2],
    len: usize,
}

impl Move {
    fn triangles(&self) -> &[[u32; 3]] {
        &self.tris[..self.len]
    }
}

impl<'a> Builder<'a> {
    pub(crate) fn new(
        pos: &'a [Vec3],
        exact: &'a [glam::DVec3],
        nbrs: &'a Neighbours,
        alive: &'a [bool],
        rules: Rules,
    ) -> Self {
        let n = pos.len();
        Builder {
            stats: GrowthStats::default(),
            last_blocker: NONE,
            last_covered: NONE,
            covered_refusal: NONE,
            split_rules: Rules {
                min_height: rules.relaxed().min_height,
                ..rules
            },
            dead: Vec::new(),
            ear_angle: EAR_ANGLE_DEG.to_radians(),
            pos,
            exact,
            nbrs,
            alive,
            rules,
            reach2: (0..n as u32).map(|p| nbrs.radius2_of(p, pos)).collect(),
            gate: None,
            mesh: Mesh::new(n),
            vstamp: vec![0; n],
            tstamp: Vec::new(),
            long: Default::default(),
            long_near: Vec::new(),
            stamp: 0,
            queue: VecDeque::new(),
            queued: vec![false; n],
            later_passes_newest_first: false,
            scratch: Vec::new(),
            patch_scratch: PatchScratch::default(),
            side_scratch: Default::default(),
            fill_scratch: Default::default(),
            near: Vec::new(),
            corners: Vec::new(),
            footprints: Vec::new(),
            components: UnionFind::new(n),
            hole_edges: crate::Params::default().max_hole_edges,
            around_edge: (NONE, NONE),
            around_stamp: 0,
            around: Vec::new(),
            separated: None,
            banned: Default::default(),
        }
    }

    /// No patch may join two points `separated` put on two layers; this builder's point i is
    /// the cloud's point `first + i`.
    pub(crate) fn keep_apart(&mut self, separated: &'a crate::layers::Separated, first: u32) {
        self.separated = (separated.len() > 0).then_some((separated, first));
    }

    /// Bans triangles from being made again in their orientation (see `banned`).
    pub(crate) fn ban_triangles(&mut self, tris: &[[u32; 3]]) {
        self.banned
            .extend(tris.iter().map(|&t| least_corner_first(t)));
    }

    /// Lifts the ban of `ban_triangles` (the island was put back).
    pub(crate) fn unban_triangles(&mut self, tris: &[[u32; 3]]) {
        for &t in tris {
            self.banned.remove(&least_corner_first(t));
        }
    }

    fn makes_a_banned_triangle(&self, patch: &[[u32; 3]]) -> bool {
        !self.banned.is_empty()
            && patch
                .iter()
                .any(|&t| self.banned.contains(&least_corner_first(t)))
    }

    /// Whether an edge of the patch joins two points the layer split put on two layers (see
    /// `PatchLimits::keep_layers_apart`).
    fn joins_layers(&self, patch: &[[u32; 3]]) -> bool {
        let Some((separated, first)) = self.separated else {
            return false;
        };
        patch
            .iter()
            .any(|t| (0..3).any(|i| separated.apart(t[i] + first, t[(i + 1) % 3] + first)))
    }

    fn next_stamp(&mut self) -> u32 {
        self.stamp = self.stamp.wrapping_add(1);
        if self.stamp == 0 {
            self.vstamp.fill(0);
            self.tstamp.fill(0);
            self.stamp = 1;
        }
        self.stamp
    }

    /// Whether a patch is valid: topology, fold angles, shape of the secondary triangles, and no
    /// intersection with the triangles near it.
    pub(crate) fn patch_is_valid(&mut self, patch: &[[u32; 3]], limits: PatchLimits) -> bool {
        self.covered_refusal = NONE;
        let mut scratch = std::mem::take(&mut self.patch_scratch);
        let fits = self.mesh.check_patch_with(patch, &mut scratch)
            && !(limits.keep_layers_apart && self.joins_layers(patch))
            && !self.makes_a_banned_triangle(patch);
        let shaped = fits
            && (!limits.edge_reach.is_finite()
                || self.edges_within_reach(patch, limits.edge_reach))
            && self.patch_geometry_ok(patch, &scratch.effect, limits);
        self.patch_scratch = scratch;
        if !fits {
            self.stats.refused_topology += 1;
            return false;
        }
        if !shaped {
            self.stats.refused_fold += 1;
            return false;
        }
        if limits.guard_points {
            // The point that refused the last patch is likely to refuse the next (the next
            // candidate of the same edge): it is tried first.
            let known = self.last_covered;
            if known != NONE
                && patch
                    .iter()
                    .any(|t| self.point_under(*t, known, limits.guard_front_points))
            {
                self.covered_refusal = known;
                self.stats.refused_covering += 1;
                return false;
            }
            if let Some(x) = patch
                .iter()
                .find_map(|t| self.covered_point(*t, limits.guard_front_points))
            {
                self.last_covered = x;
                self.covered_refusal = x;
                self.stats.refused_covering += 1;
                return false;
            }
        }
        if self.patch_intersects(patch, limits.wide_guard, limits.guard_stacking) {
            self.stats.refused_intersection += 1;
            return false;
        }
        true
    }

    fn patch_geometry_ok(
        &self,
        patch: &[[u32; 3]],
        effect: &PatchEffect,
        limits: PatchLimits,
    ) -> bool {
        // Growth patches have one or two triangles: their normals stay on the stack.
        let normal = |t: &[u32; 3]| {
            let p = t.map(|v| self.pos[v as usize]);
            crate::geometry::triangle_normal(p[0], p[1], p[2])
        };
        let mut few = [Vec3::ZERO; 2];
        let many: Vec<Vec3>;
        let normals: &[Vec3] = if patch.len() <= few.len() {
            for (n, t) in few.iter_mut().zip(patch) {
                *n = normal(t);
            }
            &few[..patch.len()]
        } else {
            many = patch.iter().map(normal).collect();
            &many
        };
        if normals.contains(&Vec3::ZERO) {
            return false;
        }
        for (i, t) in patch.iter().enumerate().skip(1) {
            let p = t.map(|v| self.pos[v as usize]);
            if min_max_angle(p[0], p[1], p[2]).1 > limits.max_secondary_angle {
                return false;
            }
            let _ = i;
        }
        if limits.corners_in_sectors && !patch.iter().all(|t| self.corners_fit_sectors(t)) {
            return false;
        }
        let folds_ok = effect.consumed.iter().all(|&(_, _, pi, old)| {
            let fold = normals[pi].dot(self.mesh.normals[old as usize]);
            fold >= limits.cos_fold
                && !(limits.corners_in_sectors
                    && (SIDE_CHECK_MIN_COS..SIDE_CHECK_MAX_COS).contains(&fold)
                    && self.turns_over_the_surface(&patch[pi], normals[pi]))
        });
        folds_ok
            && effect
                .internal
                .iter()
                .all(|&(a, b)| normals[a].dot(normals[b]) >= limits.cos_fold)
    }

    /// Whether triangle `t` (normal `n`) faces the other side of the surface through its first
    /// corner's neighbourhood than the mesh there does (see `surface_side`). The mesh's side is
    /// the mean vertex normal over the triangle's corners and that neighbourhood's meshed
    /// points: at the corners alone it is the fins' once a front has begun to turn (a fin
    /// standing across the crease faces along it, and decides nothing), while the faces
    /// meshed around outnumber them.
    fn turns_over_the_surface(&self, t: &[u32; 3], n: Vec3) -> bool {
        let mesh_side = t
            .iter()
            .copied()
            .chain(self.nbrs.of(t[0]).iter().copied())
            .filter(|&v| self.mesh.in_mesh(v))
            .map(|v| self.vertex_normal(v))
            .sum::<Vec3>()
            .normalize_or_zero();
        if mesh_side == Vec3::ZERO {
            return false;
        }
        let neighbourhood = std::iter::once(t[0])
            .chain(self.nbrs.of(t[0]).iter().copied())
            .map(|v| self.pos[v as usize]);
        let mut scratch = self.side_scratch.take();
        let turns = crate::surface_side::turns_over(neighbourhood, n, mesh_side, &mut scratch);
        self.side_scratch.set(scratch);
        turns
    }

    /// The mean normal of the triangles at `p`.
    fn vertex_normal(&self, p: u32) -> Vec3 {
        self.mesh.vertex_normal(p)
    }

    /// The free angle at front vertex `p`: from its outgoing front edge counter-clockwise to its
    /// incoming one, around its mean normal (2π minus the angle its fan covers, on a flat fan).
    pub(crate) fn free_angle(&self, p: u32) -> f32 {
        let axis = self.vertex_normal(p);
        let at = self.pos[p as usize];
        let (next, prev) = (self.mesh.next[p as usize], self.mesh.prev[p as usize]);
        if next == NONE || prev == NONE {
            return 0.0;
        }
        crate::geometry::ccw_angle(
            self.pos[next as usize] - at,
            self.pos[prev as usize] - at,
            axis,
        )
    }

    /// Whether each corner of `t` at a front vertex lies inside that vertex's free sector: the
    /// angle, around the vertex's mean normal, that runs counter-clockwise from its outgoing
    /// front edge to its incoming one. A corner outside it would fold over the vertex's fan;
    /// such a triangle need not intersect anything (it can lie under the fan, as a chord of a
    /// curved surface), so the intersection test alone does not catch it.
    fn corners_fit_sectors(&self, t: &[u32; 3]) -> bool {
        // cos 60°: the paper's smooth fold limit.
        const CREASE_AXIS_COS: f32 = 0.5;
        // In pseudo-angle units: 1e-4 to 2e-4 radians.
        const SLACK: f32 = 1e-4;
        let [a, b, c] = t.map(|v| self.pos[v as usize]);
        let corner_normal = crate::geometry::triangle_normal(a, b, c);
        for i in 0..3 {
            let p = t[i];
            if !self.mesh.on_front(p) {
                continue;
            }
            let (q, r) = (t[(i + 1) % 3], t[(i + 2) % 3]);
            let m = &self.mesh;
            let (next, prev) = (m.next[p as usize], m.prev[p as usize]);
            let fan = self.vertex_normal(p);
            if fan == Vec3::ZERO {
                return false;
            }
            // Across a sharp crease the new triangle stands on edge to the fan, and around the
            // fan's normal its edges project onto the front edges (at 90°: exactly). There the
            // sector is measured around the bisector of the two normals instead; on smooth
            // surfaces (folds under 60°) the fan's normal is the better axis and stays.
            let axis = if fan.dot(corner_normal) < CREASE_AXIS_COS {
                (fan + corner_normal).normalize_or(fan)
            } else {
                fan
            };
            let at = self.pos[p as usize];
            let dir = |x: u32| self.pos[x as usize] - at;
            let start = dir(next);
            let end = crate::geometry::ccw_pseudo_angle(start, dir(prev), axis);
            let a = if q == next {
                0.0
            } else {
                crate::geometry::ccw_pseudo_angle(start, dir(q), axis)
            };
            let b = if r == prev {
                end
            } else {
                crate::geometry::ccw_pseudo_angle(start, dir(r), axis)
            };
            if (q != next && a <= SLACK) || a >= b || b > end + SLACK {
                return false;
            }
        }
        true
    }

    /// Whether patch triangles `a` and `b` lie over one another (see `stacking`).
    fn stacked(&self, a: &[u32; 3], b: &[u32; 3]) -> bool {
        crate::stacking::stacked(
            a.map(|v| self.pos[v as usize]),
            b.map(|v| self.pos[v as usize]),
        )
    }

    /// Tests the patch against mesh triangles incident to the mesh vertices among the
    /// neighbourhoods of its vertices.
    fn patch_intersects(&mut self, patch: &[[u32; 3]], wide: bool, stacking: bool) -> bool {
        // The patch against itself: a fan or a loop triangulation over a twisted loop can
        // cross itself.
        for (i, a) in patch.iter().enumerate() {
            for b in &patch[i + 1..] {
                let shared = crate::geometry::shared_corners(a, b);
                let (pa, pb) = (
                    a.map(|v| self.exact[v as usize]),
                    b.map(|v| self.exact[v as usize]),
                );
                if triangles_intersect_f64(pa, pb, &shared)
                    || (stacking && shared.len() < 2 && self.stacked(a, b))
                {
                    return true;
                }
            }
        }
        let stamp = self.next_stamp();
        if self.tstamp.len() < self.mesh.tris.len() {
            self.tstamp.resize(self.mesh.tris.len(), 0);
        }
        self.near.clear();
        // Bounding box and sphere of the patch.
        let mut lo = Vec3::splat(f32::INFINITY);
        let mut hi = Vec3::splat(f32::NEG_INFINITY);
        let mut corners = std::mem::take(&mut self.corners);
        corners.clear();
        for t in patch {
            for &v in t {
                lo = lo.min(self.pos[v as usize]);
                hi = hi.max(self.pos[v as usize]);
                if !corners.contains(&v) {
                    corners.push(v);
                }
            }
        }
        let centre = (lo + hi) * 0.5;
        let radius = (hi - lo).length() * 0.5;
        let slack = Vec3::splat(1e-6 * radius);
        let (lo, hi) = (lo - slack, hi + slack);
        // Every triangle at a mesh vertex w lies within `fan_reach(w)` of it, so only vertices
        // that close to the patch's bounding sphere can carry a triangle that meets the patch.
        // The vertices looked at are the patch's own and their k nearest neighbours.
        for &v in &corners {
            let row = self.nbrs.of(v);
            for &w in std::iter::once(&v).chain(row.iter()) {
                if self.vstamp[w as usize] == stamp || !self.mesh.in_mesh(w) {
                    continue;
                }
                self.vstamp[w as usize] = stamp;
                let (at, fan) = (self.pos[w as usize], self.mesh.fan_reach(w));
                // The wide guard grows its ring from the triangles near the patch's bounding
                // sphere; the plain guard needs only the fans that reach the box itself (the
                // tighter test skips about a quarter of the fans walked).
                let near = if wide {
                    at.distance_squared(centre) <= (radius + fan) * (radius + fan)
                } else {
                    ball_meets_box(at.extend(fan), lo, hi)
                };
                if !near {
                    continue;
                }
                for tri in self.mesh.triangles_at(w) {
                    // Each triangle is looked at once, from the first of its corners walked
                    // (its ball is read once, whatever the test says). The wide guard's ring
                    // grows from every gathered triangle, far or not; otherwise a triangle
                    // whose ball misses the box is dismissed here.
                    if self.tstamp[tri as usize] != stamp {
                        self.tstamp[tri as usize] = stamp;
                        if wide || ball_meets_box(self.mesh.balls[tri as usize], lo, hi) {
                            self.near.push(tri);
                        }
                    }
                }
            }
        }
        self.corners = corners;
        // The long triangles the rows may not reach (see `long_triangles`).
        self.long.catch_up(&self.mesh, self.pos);
        let mut long_near = std::mem::take(&mut self.long_near);
        self.long.near(lo, hi, &mut long_near);
        for &tri in &long_near {
            if self.tstamp[tri as usize] != stamp
                && self.mesh.tris[tri as usize][0] != NONE
                && ball_meets_box(self.mesh.balls[tri as usize], lo, hi)
            {
                self.tstamp[tri as usize] = stamp;
                self.near.push(tri);
            }
        }
        self.long_near = long_near;
        if wide {
            let ring: Vec<u32> = self.near.clone();
            for tri in ring {
                for v in self.mesh.tris[tri as usize] {
                    for t in self.mesh.triangles_at(v) {
                        if self.tstamp[t as usize] != stamp {
                            self.tstamp[t as usize] = stamp;
                            self.near.push(t);
                        }
                    }
                }
            }
        }
        let mut footprints = std::mem::take(&mut self.footprints);
        footprints.clear();
        if stacking {
            footprints.extend(
                patch
                    .iter()
                    .map(|t| crate::stacking::Footprint::of(t.map(|v| self.pos[v as usize]))),
            );
        }
        let blocker = self.near.iter().copied().find(|&tri| {
            let other = self.mesh.tris[tri as usize];
            // A triangle stacked on the patch need not meet it: tested before the boxes are.
            let q32 = other.map(|v| self.pos[v as usize]);
            let stacked = patch.iter().zip(&footprints).any(|(t, footprint)| {
                footprint.is_some_and(|f| {
                    crate::geometry::shared_corners(t, &other).len() < 2
                        && f.stacks_with(q32, self.mesh.normals[tri as usize])
                })
            });
            stacked || self.meets_patch(patch, tri, lo, hi)
        });
        self.footprints = footprints;
        if let Some(tri) = blocker {
            self.last_blocker = tri;
            return true;
        }
        false
    }

    /// Whether mesh triangle `tri` meets a triangle of the patch whose box is `lo`..`hi`.
    fn meets_patch(&self, patch: &[[u32; 3]], tri: u32, lo: Vec3, hi: Vec3) -> bool {
        let other = self.mesh.tris[tri as usize];
        let q32 = other.map(|v| self.pos[v as usize]);
        let (qlo, qhi) = (
            q32[0].min(q32[1]).min(q32[2]),
            q32[0].max(q32[1]).max(q32[2]),
        );
        if qlo.cmpgt(hi).any() || qhi.cmplt(lo).any() {
            return false;
        }
        let q = other.map(|v| self.exact[v as usize]);
        patch.iter().any(|t| {
            let shared = crate::geometry::shared_corners(t, &other);
            !clearly_apart(t.map(|v| self.pos[v as usize]), q32, &shared)
                && triangles_intersect_f64(t.map(|v| self.exact[v as usize]), q, &shared)
        })
    }

    /// Adds a valid patch and queues the front edges around it.
    pub(crate) fn add_patch(&mut self, patch: &[[u32; 3]]) {
        self.mesh.apply_patch(patch, self.pos);
        self.confirm_patch(patch);
    }

    /// Adds a valid patch on trial: nothing is queued and no components join until
    /// `confirm_patch`; until then it can be taken back with `Mesh::remove_triangle`, last
    /// triangle first, and leaves nothing behind.
    pub(crate) fn add_trial_patch(&mut self, patch: &[[u32; 3]]) {
        self.mesh.apply_patch(patch, self.pos);
    }

    /// Confirms triangles added on trial: their components join and the front around them is
    /// queued.
    pub(crate) fn confirm_patch(&mut self, patch: &[[u32; 3]]) {
        self.join_components(patch);
        for t in patch {
            for &x in t {
                if self.mesh.on_front(x) {
                    self.enqueue(x);
                    let p = self.mesh.prev[x as usize];
                    if p != NONE {
                        self.enqueue(p);
                    }
                }
            }
        }
    }

    /// Replaces mesh triangles `old` by `new` in one step (see `Mesh::replacement_keeps_manifold`)
    /// if every vertex keeps one fan and `new` passes the layer and intersection checks of
    /// `limits` (with `old` out); returns whether it did. Nothing changes when it does not. The
    /// folds, the shape and the point guard are for the caller to judge.
    pub(crate) fn replace_if_clear(
        &mut self,
        old: &[u32],
        new: &[[u32; 3]],
        limits: PatchLimits,
    ) -> bool {
        if !self.mesh.replacement_keeps_manifold(old, new)
            || (limits.keep_layers_apart && self.joins_layers(new))
        {
            return false;
        }
        let touched = self.mesh.touched_by(old, new);
        let kept: Vec<[u32; 3]> = old.iter().map(|&t| self.mesh.tris[t as usize]).collect();
        self.mesh.unlink_triangles(old);
        // With `old` out, the guard looks at the mesh `new` goes into; it reads no front link.
        let clear = !self.patch_intersects(new, limits.wide_guard, limits.guard_stacking);
        let put = if clear { new } else { &kept[..] };
        self.mesh.link_triangles(put, self.pos, &touched);
        clear
    }

    /// Puts back a triangle the hole stage took out and could not use: the mesh is as before,
    /// and nothing is queued (the front there did not change).
    pub(crate) fn restore_triangle(&mut self, tri: [u32; 3]) {
        debug_assert!(self.mesh.check_patch(&[tri]).is_some());
        self.mesh.apply_patch(&[tri], self.pos);
    }

    /// Keeps the triangles longer than one of their corners' k-nearest radii `reach` (taken
    /// before the layer split) in a spatial index the intersection guard also reads.
    pub(crate) fn index_long_triangles(&mut self, reach: Vec<f32>) {
        self.long = crate::long_triangles::LongTriangles::new(reach);
    }

    /// Takes in triangles grown elsewhere (the tiles') and queues their front.
    pub(crate) fn insert_grown(
        &mut self,
        tris: &[[u32; 3]],
        rep: &mut dyn Ticker,
        fraction: f32,
    ) -> Result<(), Error> {
        self.take_in(tris, rep, fraction, |_| true)
    }

    /// Makes the mesh again from `tris` alone (the same points' triangles, some of them turned)
    /// and queues the front edges that may grow now: those of the vertices `changed` marks
    /// and of their neighbours. The others were dead, and nothing changed around them.
    pub(crate) fn restart_from(
        &mut self,
        tris: &[[u32; 3]],
        changed: &[bool],
        rep: &mut dyn Ticker,
        fraction: f32,
    ) -> Result<(), Error> {
        let n = self.pos.len();
        self.mesh = Mesh::new(n);
        self.components = UnionFind::new(n);
        self.long.forget_triangles();
        self.last_blocker = NONE;
        self.tstamp.clear();
        self.dead.clear();
        self.queue.clear();
        self.queued.fill(false);
        let nbrs = self.nbrs;
        self.take_in(tris, rep, fraction, |v| {
            changed[v as usize] || nbrs.of(v).iter().any(|&w| changed[w as usize])
        })
    }

    /// Adds `tris` to the mesh and queues the front vertices `queue_it` picks.
    fn take_in(
        &mut self,
        tris: &[[u32; 3]],
        rep: &mut dyn Ticker,
        fraction: f32,
        queue_it: impl Fn(u32) -> bool,
    ) -> Result<(), Error> {
        let mut tick = || rep.tick(Stage::Growth, fraction);
        self.mesh.insert_grown(tris, self.pos, &mut tick)?;
        self.join_components(tris);
        tick()?;
        for v in 0..self.pos.len() as u32 {
            if self.mesh.on_front(v) && queue_it(v) {
                self.enqueue(v);
            }
        }
        Ok(())
    }

    fn join_components(&mut self, tris: &[[u32; 3]]) {
        for t in tris {
            self.components.union(t[0], t[1]);
            self.components.union(t[1], t[2]);
        }
    }

    /// Whether the relaxed and crease passes expand the newest front edges first too (the
    /// first pass always does, see `grow_all_passes`); by default they take the oldest first.
    /// Over the seams between tiles, which run through the whole cloud, oldest first jumps from
    /// one seam to another at every step, each time into memory the cache no longer holds;
    /// newest first follows one piece of front along its seam instead, and the seam growth
    /// takes about 40% less time.
    pub(crate) fn follow_the_front(&mut self, newest_first: bool) {
        self.later_passes_newest_first = newest_first;
    }

    pub(crate) fn enqueue(&mut self, u: u32) {
        if !self.queued[u as usize] {
            self.queued[u as usize] = true;
            self.queue.push_back(u);
        }
    }

    fn growth_limits(&self) -> PatchLimits {
        PatchLimits {
            cos_fold: self.rules.cos_max_normal,
            max_secondary_angle: MAX_EAR_ANGLE_DEG.to_radians(),
            guard_front_points: true,
            guard_points: true,
            wide_guard: false,
            guard_stacking: true,
            keep_layers_apart: true,
            edge_reach: 1.0,
            corners_in_sectors: true,
        }
    }

    /// Expands front edges until none can be expanded, taking the queue from its newest or
    /// its oldest end.
    fn grow(
        &mut self,
        reporter: &mut dyn Ticker,
        total: usize,
        newest_first: bool,
    ) -> Result<(), Error> {
        let mut pops = 0usize;
        loop {
            let next = if newest_first {
                self.queue.pop_back()
            } else {
                self.queue.pop_front()
            };
            let Some(u) = next else {
                break;
            };
            self.queued[u as usize] = false;
            if self.mesh.on_front(u) && !self.expand(u) {
                self.dead.push(u);
            }
            pops += 1;
            if pops % 256 == 0 {
                let frac = (self.mesh.tris.len() / 2) as f32 / total.max(1) as f32;
                reporter.tick(Stage::Growth, frac.min(0.99))?;
            }
        }
        Ok(())
    }

    /// Whether an edge a–c joins neighbours: one of the two is within the other's k-nearest
    /// radius. The distance rules are relative to the edge being expanded, so on their own
    /// they let edge lengths grow step after step (a front can zip across an opening with
    /// ever longer triangles); this bound is relative to the sampling, whatever its density.
    fn within_reach(&self, a: u32, c: u32) -> bool {
        self.within_reach_by(a, c, 1.0)
    }

    pub(crate) fn within_reach_by(&self, a: u32, c: u32, factor: f32) -> bool {
        let d = self.pos[a as usize].distance_squared(self.pos[c as usize]) / (factor * factor);
        d <= self.reach2[a as usize] || d <= self.reach2[c as usize]
    }

    /// Whether the edge u→v is one step along a row of points about as far apart: u has a
    /// neighbour as near as v straight behind it, or v one straight ahead. So are the edges
    /// along the rows of an anisotropic sampling, whose next row lies many steps away: a
    /// stretched move (see `Rules::stretch_from`) is allowed only from such an edge. A short
    /// edge in an isotropic sampling is an accident of two points close together, whose other
    /// neighbours lie a spacing away in every direction; a stretched move from it is a sliver,
    /// and changes the growth around it (over four pairs of random sheets closer than their
    /// spacing, 51 triangles bridged them with such moves, 37 without; with this condition 39).
    fn edge_on_a_row(&self, u: u32, v: u32) -> bool {
        // Within 1.5 steps, and within ~25° of the edge's line.
        const STEP_RATIO: f32 = 1.5;
        const COS_ALONG: f32 = 0.9;
        let (pu, pv) = (self.pos[u as usize], self.pos[v as usize]);
        let e = pv - pu;
        let len = e.length();
        let continues = |at: Vec3, from: u32, dir: Vec3| {
            self.nbrs.of(from).iter().any(|&w| {
                let d = self.pos[w as usize] - at;
                let dl = d.length();
                w != u && w != v && dl <= STEP_RATIO * len && d.dot(dir) >= COS_ALONG * dl * len
            })
        };
        continues(pu, u, -e) || continues(pv, v, e)
    }

    /// Whether every edge of the patch the mesh does not have yet is within `factor` × reach.
    fn edges_within_reach(&self, patch: &[[u32; 3]], factor: f32) -> bool {
        patch.iter().all(|t| {
            (0..3).all(|i| {
                let (a, b) = (t[i], t[(i + 1) % 3]);
                self.within_reach_by(a, b, factor) || self.mesh.edge_exists(a, b)
            })
        })
    }

    /// Tries to expand the front edge u→next[u]; returns whether a patch was added.
    fn expand(&mut self, u: u32) -> bool {
        if self.close_ear_at_ends(u) {
            self.stats.expansions += 1;
            return true;
        }
        let m = &self.mesh;
        let v = m.next[u as usize];
        let w = m.front_apex(u);
        let n_old = m.normals[m.front_tri[u as usize] as usize];
        let (pu, pv) = (self.pos[u as usize], self.pos[v as usize]);
        let stamp = self.next_stamp();
        let mut cands = std::mem::take(&mut self.scratch);
        cands.clear();
        self.around.clear();
        // Whether u→v lies along a row (see `edge_on_a_row`): asked once the first stretched
        // candidate comes, which between an anisotropic sampling's rows is most of them.
        let mut on_a_row: Option<bool> = None;
        for &c in self.nbrs.of(u).iter().chain(self.nbrs.of(v).iter()) {
            if c == u || c == v || self.vstamp[c as usize] == stamp {
                continue;
            }
            self.vstamp[c as usize] = stamp;
            if !self.alive[c as usize] || self.mesh.is_interior(c) {
                continue;
            }
            let pc = self.pos[c as usize];
            self.around.push((c, pc));
            if c == w {
                continue;
            }
            if let Some(s) = self.rules.evaluate(pu, pv, pc, n_old)
                && self.within_reach(u, c)
                && self.within_reach(v, c)
                && match s.flat_at {
                    // A flat move stands on its short edge, end to candidate.
                    Some(at_u) => self.edge_on_a_row(if at_u { u } else { v }, c),
                    None => {
                        !s.stretched || *on_a_row.get_or_insert_with(|| self.edge_on_a_row(u, v))
                    }
                }
            {
                cands.push((s.score, c));
            }
        }
        self.around_edge = (u, v);
        self.around_stamp = stamp;
        let limits = self.growth_limits();
        let mut added = false;
        let mut split_tried = NONE;
        for i in 0..cands.len().min(MAX_TRIES_PER_EDGE) {
            // Best first, by selection: the first candidate is taken about nine times in ten,
            // so sorting the whole list would be wasted.
            let best = (i..cands.len())
                .min_by(|&x, &y| {
                    let (a, b) = (&cands[x], &cands[y]);
                    b.0.total_cmp(&a.0).then(a.1.cmp(&b.1))
                })
                .unwrap_or(i);
            cands.swap(i, best);
            let (_, c) = cands[i];
            // Only the candidates tried are looked at under the gate: most edges take their
            // first.
            let pc = self.pos[c as usize];
            if self
                .gate
                .is_some_and(|g| g.evaluate(pu, pv, pc, n_old).is_none())
            {
                break;
            }
            if let Some(patch) = self.patch_for(u, v, c, limits) {
                self.add_patch(patch.triangles());
                added = true;
                break;
            }
            // The move was refused because its triangle lies over a point the rules did not
            // offer (nearer the edge than rule 2's bound, typically). Every other candidate
            // beyond that point would lie over it too, and leaving the edge open strands the
            // point in a hole: the point itself is the move, if it is not a needle.
            let x = self.covered_refusal;
            if x == NONE || x == split_tried || !self.alive[x as usize] {
                continue;
            }
            split_tried = x;
            let px = self.pos[x as usize];
            if self.split_rules.evaluate(pu, pv, px, n_old).is_none() {
                continue;
            }
            if let Some(patch) = self.patch_for(u, v, x, limits) {
                self.add_patch(patch.triangles());
                added = true;
                break;
            }
        }
        self.around_edge = (NONE, NONE);
        if cands.is_empty() {
            self.stats.no_candidate += 1;
        }
        if added {
            self.stats.expansions += 1;
        } else {
            self.stats.dead_edges += 1;
        }
        self.scratch = cands;
        added
    }

    /// A point of the neighbourhood that the triangle (u, v, c) would lie over and that is not
    /// yet interior: such a point (too close to the edge for rule 2, say) could never be reached
    /// again once covered, so the edge waits for another move instead.
    fn covered_point(&self, t: [u32; 3], front_too: bool) -> Option<u32> {
        let [u, v, c] = t;
        let under = self.under(t);
        if front_too && (u, v) == self.around_edge {
            // A triangle on the edge whose candidates are being tried: N(u) ∪ N(v) was
            // gathered with its status, only N(c) is left to read.
            let seen = self.around_stamp;
            return self
                .around
                .iter()
                .find(|&&(x, p)| x != c && under.holds(p))
                .map(|&(x, _)| x)
                .or_else(|| {
                    self.nbrs.of(c).iter().copied().find(|&x| {
                        self.vstamp[x as usize] != seen
                            && x != u
                            && x != v
                            && under.holds(self.pos[x as usize])
                            && self.may_not_be_covered(x, front_too)
                    })
                });
        }
        // The cheap geometric test first: most neighbours are nowhere near the triangle.
        self.nbrs
            .of(u)
            .iter()
            .chain(self.nbrs.of(v).iter())
            .chain(self.nbrs.of(c).iter())
            .copied()
            .find(|&x| {
                x != u
                    && x != v
                    && x != c
                    && under.holds(self.pos[x as usize])
                    && self.may_not_be_covered(x, front_too)
            })
    }

    /// Whether point `x` lies under triangle `t` and may not be covered (see `covered_point`).
    fn point_under(&self, t: [u32; 3], x: u32, front_too: bool) -> bool {
        !t.contains(&x)
            && self.under(t).holds(self.pos[x as usize])
            && self.may_not_be_covered(x, front_too)
    }

    /// The prism of triangle `t` for the covering guard, wider across the edges the mesh does
    /// not have yet (see `Under`).
    fn under(&self, t: [u32; 3]) -> Under {
        let new_edge = |i: usize| {
            let (a, b) = (t[i], t[(i + 1) % 3]);
            // A free point has no edge: most candidates are free, so most walks are skipped.
            !(self.mesh.in_mesh(a) && self.mesh.in_mesh(b) && self.mesh.edge_exists(a, b))
        };
        Under::new(
            t.map(|i| self.pos[i as usize]),
            [new_edge(0), new_edge(1), new_edge(2)],
        )
    }

    fn may_not_be_covered(&self, x: u32, front_too: bool) -> bool {
        self.alive[x as usize]
            && if front_too {
                !self.mesh.is_interior(x)
            } else {
                !self.mesh.in_mesh(x)
            }
    }

    /// Ear filling first: when the front turns sharply at an end of the edge u→v (free angle
    /// under `ear_angle`), the triangle joining the two front edges there is the only one that
    /// does not leave a needle-shaped notch, so it is taken whatever the distance rules say
    /// (folds, sectors and intersections still checked).
    fn close_ear_at_ends(&mut self, u: u32) -> bool {
        let m = &self.mesh;
        let v = m.next[u as usize];
        let (a, w) = (m.prev[u as usize], m.next[v as usize]);
        // At most two ears, sharpest first; none is left out as infinitely wide.
        let mut ears = [(f32::INFINITY, [u, v, w]), (f32::INFINITY, [a, u, v])];
        if w != u && w != NONE {
            ears[0].0 = self.free_angle(v);
        }
        if a != v && a != NONE && a != w {
            ears[1].0 = self.free_angle(u);
        }
        if ears[1].0 < ears[0].0 {
            ears.swap(0, 1);
        }
        // An ear is forced by the front's shape, not chosen among candidates: it may bend up to
        // a right angle against its two neighbours (a thin tube has few points around).
        let limits = PatchLimits {
            cos_fold: self
                .rules
                .cos_max_normal
                .min(MAX_EAR_FOLD_DEG.to_radians().cos()),
            ..self.growth_limits()
        };
        for (angle, ear) in ears {
            if angle >= self.ear_angle || angle.is_nan() {
                continue;
            }
            if self.patch_is_valid(&[ear], limits) {
                self.add_patch(&[ear]);
                return true;
            }
            // A free point in the notch: the ear is closed by the fan from it instead.
            let x = self.covered_refusal;
            if x != NONE && self.alive[x as usize] && !self.mesh.in_mesh(x) {
                let [a, b, c] = ear;
                let fan = [[a, b, x], [b, c, x]];
                if self.patch_is_valid(&fan, limits) {
                    self.add_patch(&fan);
                    return true;
                }
            }
        }
        false
    }

    /// The patch that attaches candidate c to the front edge u→v, if one is valid.
    fn patch_for(&mut self, u: u32, v: u32, c: u32, limits: PatchLimits) -> Option<Move> {
        // A glue refused for its handle tries no patch: the point an earlier patch was refused
        // for must not be read as this move's (it may be interior by now).
        self.covered_refusal = NONE;
        let first = [u, v, c];
        let m = &self.mesh;
        let adjacent = !m.in_mesh(c) || m.next[v as usize] == c || m.prev[u as usize] == c;
        if adjacent {
            return self.patch_is_valid(&[first], limits).then_some(Move {
                tris: [first, first],
                len: 1,
            });
        }
        // Gluing: c is on the front elsewhere. Alone, the triangle would pinch c; with the ear
        // on one side of c it does not. Try both sides, the better-shaped ear first.
        let (x, y) = (m.prev[c as usize], m.next[c as usize]);
        let mut options = [[x, c, v], [u, c, y]];
        let quality = |t: &[u32; 3]| {
            let p = t.map(|i| self.pos[i as usize]);
            min_max_angle(p[0], p[1], p[2]).0
        };
        if quality(&options[1]) > quality(&options[0]) {
            options.swap(0, 1);
        }
        if self.glue_adds_a_handle(u, c) {
            return None;
        }
        for ear in options {
            let tris = [first, ear];
            if self.patch_is_valid(&tris, limits) {
                return Some(Move { tris, len: 2 });
            }
        }
        None
    }

    /// Whether gluing front vertex `c` to the front edge at `u` would join two different front
    /// loops of one component, one of them a short loop around a hole. Gluing within one loop
    /// splits it (a hole closes off); gluing two components joins them; but joining two loops
    /// of one component adds a handle to the surface. A closed surface of genus g needs 2g such
    /// joins, between loops that wrap around it: long ones (the kitten's are ~32 edges), or,
    /// around a tube a few spacings thin, short ones that ring the tube. A loop no longer than
    /// the holes the filler closes that spans its surface like a hole (see `rings_a_tube`) is
    /// a hole left where fronts met, and attaching it to another loop is the tunnel of
    /// topological noise, so it is refused and the hole is left to the hole filling.
    fn glue_adds_a_handle(&mut self, u: u32, c: u32) -> bool {
        if self.components.find(u) != self.components.find(c) {
            return false;
        }
        let bound = self.hole_edges.max(3);
        // The loop through `from` if it closes within the bound without passing `other`.
        let short_without = |b: &Self, from: u32, other: u32| {
            let next = &b.mesh.next;
            let mut lp = vec![from];
            let mut x = next[from as usize];
            for _ in 0..bound {
                if x == other || x == NONE {
                    return None;
                }
                if x == from {
                    return Some(lp);
                }
                lp.push(x);
                x = next[x as usize];
            }
            None
        };
        [(u, c), (c, u)].into_iter().any(|(from, other)| {
            short_without(self, from, other).is_some_and(|lp| !self.rings_a_tube(&lp))
        })
    }

    /// Whether front loop `lp` rings a tube rather than bounds a hole: the triangles along a
    /// hole lie across the plane the loop spans (its Newell normal is theirs, about), those
    /// along a ring around a tube lie along it (their normals point away from the tube's
    /// axis, which is the ring's normal). A torus two to three spacings thin was left with an
    /// annulus open around its tube, between two such rings the growth would not join.
    fn rings_a_tube(&self, lp: &[u32]) -> bool {
        if lp.len() < RING_MIN_EDGES {
            return false;
        }
        let p: Vec<Vec3> = lp.iter().map(|&v| self.pos[v as usize]).collect();
        let axis = crate::loop_triangulation::newell_normal(&p);
        if axis == Vec3::ZERO {
            return false;
        }
        let centre = p.iter().copied().sum::<Vec3>() / p.len() as f32;
        let (mut across, mut outward) = (0.0f32, 0.0f32);
        for (&v, &at) in lp.iter().zip(&p) {
            let t = self.mesh.front_tri[v as usize];
            if t == NONE {
                return false;
            }
            let normal = self.mesh.normals[t as usize];
            across += normal.dot(axis).abs();
            outward += normal.dot((at - centre).normalize_or_zero());
        }
        let n = lp.len() as f32;
        across / n < RING_MAX_ACROSS && (outward / n).abs() > RING_MIN_OUTWARD
    }

    /// Grows the current front to exhaustion in three passes: the paper's rules, then the
    /// relaxed rules over the edges the first pass left, then the crease rules over what is
    /// still open. In the first pass the candidates are scored under the relaxed rules and an
    /// edge whose best candidate breaks the paper's waits for the second pass: taking the best
    /// of those that keep them instead (a candidate the circle through u, v and the best one
    /// would hold) makes a needle or a sliver where a random sampling has a Delaunay triangle
    /// with an obtuse or a flat apex, and every later triangle around it inherits the damage.
    /// Each pass revisits only the dead edges of the one before, so the cost stays
    /// proportional to the triangles made, however many seeds there are.
    pub(crate) fn grow_all_passes(
        &mut self,
        reporter: &mut dyn Ticker,
        total: usize,
    ) -> Result<(), Error> {
        let strict = self.rules;
        let strict_ears = self.ear_angle;
        self.dead.clear();
        self.rules = strict.relaxed();
        self.gate = Some(strict);
        // The first pass takes the newest edge first: the front follows itself around the
        // patch it grows, which keeps the patch compact and meets fewer other fronts at odd
        // angles (Beethoven: 4558 -> 4641 triangles, 44 -> 41 loops). The later passes take the
        // oldest first: newest first there closes most of the small holes of a uniform
        // sampling, but on a coarse or noisy scan it runs relaxed moves into corners that
        // leave large regions open (Beethoven -400 triangles, raw scans +60% boundary edges).
        self.grow(reporter, total, true)?;
        self.gate = None;
        for pass in [Pass::Relaxed, Pass::Crease] {
            self.rules = match pass {
                Pass::Relaxed => strict.relaxed(),
                Pass::Crease => strict.crease(),
            };
            if pass == Pass::Crease {
                self.ear_angle = CREASE_EAR_ANGLE_DEG.to_radians();
            }
            for u in std::mem::take(&mut self.dead) {
                if self.mesh.on_front(u) {
                    self.enqueue(u);
                }
            }
            self.grow(reporter, total, self.later_passes_newest_first)?;
        }
        self.dead.clear();
        self.rules = strict;
        self.ear_angle = strict_ears;
        Ok(())
    }
}

/// Slope of the wedge beyond a new edge (see `Under`): tan 14°, enough for the ridge between
/// two triangles folded by up to ~28°, little enough not to claim the points a curved or noisy
/// surface puts just beyond the edge, which the next triangle across it meshes.
const WEDGE_SLOPE: f32 = 0.25;

/// The prism over a triangle in which a point counts as lying under it: within half the
/// triangle's longest edge of its plane, and in projection inside its edges, the edges
/// included; beyond an edge it would add, the prism widens into a shallow wedge. On an edge
/// the mesh already has counts as under: on an exactly gridded part, a chord across a crease
/// projects the point of the crease between its ends exactly onto that edge, and a point the
/// mesh across the edge holds lies beyond it by that triangle's height, never on it. A
/// point on a new edge, or above it where the surface bends (over the ridge between this
/// triangle and the next one across that edge, which projects outside both), is under it:
/// otherwise the two would sandwich it, never meshed.
struct Under {
    corners: [Vec3; 3],
    /// The rounding margin by which a point may fall outside an edge in projection (signed
    /// area units): on an edge counts as inside.
    margin: f32,
    /// Per edge: its length if new (the wedge's slope), else 0.
    wedge: [f32; 3],
    normal: Vec3,
    depth: f32,
    /// A sphere around the prism, for a quick rejection of the many points far from it.
    centre: Vec3,
    radius2: f32,
}

impl Under {
    fn new(corners: [Vec3; 3], new_edges: [bool; 3]) -> Under {
        let [a, b, d] = corners;
        let scale = (b - a).length().max((d - a).length()).max((d - b).length());
        let centre = (a + b + d) / 3.0;
        let spread2 = centre
            .distance_squared(a)
            .max(centre.distance_squared(b))
            .max(centre.distance_squared(d));
        let depth = 0.5 * scale;
        let margin = 1e-4 * scale * scale;
        let edges = [b - a, d - b, a - d];
        Under {
            corners,
            margin,
            wedge: [0, 1, 2].map(|i| {
                if new_edges[i] {
                    WEDGE_SLOPE * edges[i].length()
                } else {
                    0.0
                }
            }),
            normal: crate::geometry::triangle_normal(a, b, d),
            depth,
            centre,
            // Slack for rounding: the exact test below decides.
            radius2: (spread2 + depth * depth) * (1.0 + 1e-4),
        }
    }

    fn holds(&self, x: Vec3) -> bool {
        if x.distance_squared(self.centre) > self.radius2 {
            return false;
        }
        let [a, b, d] = self.corners;
        let off = (x - a).dot(self.normal);
        if off.abs() > self.depth {
            return false;
        }
        let q = x - self.normal * off;
        let e = |p: Vec3, r: Vec3| (r - p).cross(q - p).dot(self.normal);
        let h = off.abs();
        e(a, b) > -self.margin - h * self.wedge[0]
            && e(b, d) > -self.margin - h * self.wedge[1]
            && e(d, a) > -self.margin - h * self.wedge[2]
    }
}

/// A few points for the unit tests of the builder's users, each the neighbour of all the others,
/// grown under the default rules.
#[cfg(test)]
pub(crate) struct TinyCloud {
    pos: Vec<Vec3>,
    exact: Vec<glam::DVec3>,
    nbrs: Neighbours,
    alive: Vec<bool>,
}

#[cfg(test)]
impl TinyCloud {
    pub(crate) fn new(pos: &[Vec3]) -> TinyCloud {
        TinyCloud::with_k(pos, pos.len() - 1)
    }

    /// A cloud whose rows hold only the `k` nearest points (ties by index).
    pub(crate) fn with_k(pos: &[Vec3], k: usize) -> TinyCloud {
        let n = pos.len() as u32;
        // The nearest first (ties by index), as `knn` gives them.
        let ids = (0..n)
            .flat_map(|i| {
                let mut row: Vec<u32> = (0..n).filter(|&j| j != i).collect();
                let d = |j: u32| pos[i as usize].distance_squared(pos[j as usize]);
                row.sort_by(|&x, &y| d(x).total_cmp(&d(y)).then(x.cmp(&y)));
                row.truncate(k);
                row
            })
            .collect();
        TinyCloud {
            pos: pos.to_vec(),
            exact: pos.iter().map(|p| p.as_dvec3()).collect(),
            nbrs: Neighbours { k, ids },
            alive: vec![true; pos.len()],
        }
    }

    pub(crate) fn builder(&self) -> Builder<'_> {
        let rules = Rules::from_params(&crate::Params::default());
        Builder::new(&self.pos, &self.exact, &self.nbrs, &self.alive, rules)
    }
}

/// The live triangles of a test's mesh, each from its smallest index (orientation kept), sorted.
#[cfg(test)]
pub(crate) fn canonical_triangles(mesh: &Mesh) -> Vec<[u32; 3]> {
    let mut tris: Vec<[u32; 3]> = mesh
        .live_triangles()
        .into_iter()
        .map(least_corner_first)
        .collect();
    tris.sort_unstable();
    tris
}

#[cfg(test)]
mod under_tests {
    use super::Under;
    use glam::Vec3;

    fn v(x: f32, y: f32, z: f32) -> Vec3 {
        Vec3::new(x, y, z)
    }

    const CORNERS: [Vec3; 3] = [
        Vec3::new(0.0, 0.0, 0.0),
        Vec3::new(2.0, 0.0, 0.0),
        Vec3::new(0.0, 2.0, 0.0),
    ];

    #[test]
    fn a_point_inside_the_prism_is_under_and_one_beyond_it_is_not() {
        let under = Under::new(CORNERS, [false; 3]);
        assert!(under.holds(v(0.5, 0.5, 0.3)));
        assert!(under.holds(v(0.5, 0.5, -0.9)));
        // Deeper than half the longest edge (√8 / 2).
        assert!(!under.holds(v(0.5, 0.5, 1.5)));
        // Beyond an edge the mesh has.
        assert!(!under.holds(v(1.0, -0.05, -0.5)));
    }

    /// A point projecting exactly onto an edge the mesh has, below it: a cube's edge point
    /// under a chord across the crease, on an exactly gridded part. It is under.
    #[test]
    fn a_point_exactly_on_an_existing_edge_is_under() {
        let under = Under::new(CORNERS, [false; 3]);
        assert!(under.holds(v(1.0, 0.0, -0.7)));
        assert!(under.holds(v(1.0, 1.0, 0.5)));
    }

    /// Beyond a new edge the prism widens with the height: a point above the ridge there is
    /// under; beyond an edge the mesh has, it is not.
    #[test]
    fn the_prism_widens_beyond_new_edges_only() {
        let point = v(1.0, -0.1, 0.8);
        assert!(Under::new(CORNERS, [true, false, false]).holds(point));
        assert!(!Under::new(CORNERS, [false, true, true]).holds(point));
    }
}
