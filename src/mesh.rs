//! The growing mesh: triangles, the vertex → triangle incidence, and the front.
//!
//! The front is the set of boundary half-edges: `next[u] = v` when the edge u→v bounds the mesh
//! (a triangle holds v→u and nothing holds u→v yet). The growth keeps every vertex manifold at
//! every step, so a front vertex has exactly one outgoing and one incoming front edge and two
//! arrays hold the whole front: no edge list to search, no allocation per edge. A vertex is
//! *free* (in no triangle), *on the front*, or *interior* (its fan is a closed disk: the paper's
//! interior point, which no new triangle may use).
//!
//! New triangles are added as a *patch* of one or two triangles, checked as a whole by
//! [`Mesh::check_patch`]: a patch may consume front edges, must create every other edge fresh,
//! and must leave each vertex with at most one front edge out and one in. Those few rules cover
//! the cases of an advancing front: extension (a free vertex), ear filling (a neighbour on the
//! front), hole filling (a 3-edge loop) and gluing (a distant front vertex, made manifold by the
//! ear that a two-triangle patch adds with it).

use glam::Vec3;

pub(crate) const NONE: u32 = u32::MAX;

pub(crate) struct Mesh {
    pub tris: Vec<[u32; 3]>,
    pub normals: Vec<Vec3>,
    /// Per triangle: a ball that holds it (centre, radius), so the intersection guard can
    /// dismiss a distant triangle from one read instead of four (its corners and positions).
    pub balls: Vec<glam::Vec4>,
    /// Per corner (3·t + i): the next corner at the same vertex, or NONE.
    corner_next: Vec<u32>,
    /// Per vertex: its first corner, or NONE when the vertex is free.
    first_corner: Vec<u32>,
    /// Front successor and predecessor of each vertex (NONE when not on the front).
    pub next: Vec<u32>,
    pub prev: Vec<u32>,
    /// For a front edge u→next[u]: the triangle that holds next[u]→u.
    pub front_tri: Vec<u32>,
    /// Per vertex: the sum of the unit normals of its triangles (kept as triangles come and go,
    /// so the growth's sector tests need not walk the fan).
    normal_sum: Vec<Vec3>,
    /// Per vertex: the longest edge any of its triangles has had. It never shrinks, so every
    /// triangle at the vertex lies within this distance of it: the intersection guard's bound.
    longest_edge: Vec<f32>,
    /// While kept (`start_journal`): every triangle taken out, with its corners, so that a
    /// change made of many steps, some of which put triangles back as new ones, can be undone.
    journal: Option<Vec<(u32, [u32; 3])>>,
}

/// The buffers [`Mesh::check_patch_with`] works in: the effect it reports, and the front links
/// and new edges of the patch it looks at.
#[derive(Debug, Default)]
pub(crate) struct PatchScratch {
    pub effect: PatchEffect,
    links: Vec<(u32, u32, u32)>,
    fresh: Vec<(u32, u32)>,
}

/// What a valid patch does to the front.
#[derive(Debug, Default)]
pub(crate) struct PatchEffect {
    /// Front edges (u, v) the patch closes, with the patch triangle that closes each and the
    /// existing triangle across it.
    pub consumed: Vec<(u32, u32, usize, u32)>,
    /// Pairs of patch triangles sharing an edge.
    pub internal: Vec<(usize, usize)>,
}

impl Mesh {
    pub(crate) fn new(n: usize) -> Mesh {
        // A surface of n points has about 2n triangles, and the hole stage's flips add a few
        // percent of slots more. Reserved once, the per-triangle arrays never double: a doubling
        // near the end copied arrays of ~100 bytes per point into new ones twice their size
        // (pages never touched cost no memory, so the headroom is free).
        let expected = n * 2 + n / 4;
        Mesh {
            tris: Vec::with_capacity(expected),
            normals: Vec::with_capacity(expected),
            balls: Vec::with_capacity(expected),
            corner_next: Vec::with_capacity(3 * expected),
            first_corner: vec![NONE; n],
            next: vec![NONE; n],
            prev: vec![NONE; n],
            front_tri: vec![NONE; n],
            normal_sum: vec![Vec3::ZERO; n],
            longest_edge: vec![0.0; n],
            journal: None,
        }
    }

    /// Starts recording the triangles taken out (see `journal`).
    pub(crate) fn start_journal(&mut self) {
        self.journal = Some(Vec::new());
    }

    /// Stops recording; returns the triangles taken out since `start_journal`, in order.
    pub(crate) fn take_journal(&mut self) -> Vec<(u32, [u32; 3])> {
        self.journal.take().unwrap_or_default()
    }

    /// The mean normal of the triangles at `v` (zero when it has none).
    pub(crate) fn vertex_normal(&self, v: u32) -> Vec3 {
        self.normal_sum[v as usize].normalize_or_zero()
    }

    /// A distance from `v` within which every triangle at `v` lies.
    pub(crate) fn fan_reach(&self, v: u32) -> f32 {
        self.longest_edge[v as usize]
    }

    pub(crate) fn in_mesh(&self, v: u32) -> bool {
        self.first_corner[v as usize] != NONE
    }

    pub(crate) fn on_front(&self, v: u32) -> bool {
        self.next[v as usize] != NONE
    }

    /// In the mesh with a closed fan: no triangle may be added at it.
    pub(crate) fn is_interior(&self, v: u32) -> bool {
        self.in_mesh(v) && !self.on_front(v)
    }

    /// Triangles incident to `v`.
    pub(crate) fn triangles_at(&self, v: u32) -> impl Iterator<Item = u32> + '_ {
        let mut c = self.first_corner[v as usize];
        std::iter::from_fn(move || {
            if c == NONE {
                return None;
            }
            let t = c / 3;
            c = self.corner_next[c as usize];
            Some(t)
        })
    }

    /// The triangle that holds the half-edge a → b, if any.
    pub(crate) fn triangle_holding(&self, a: u32, b: u32) -> Option<u32> {
        self.triangles_at(a)
            .find(|&t| has_half_edge(&self.tris[t as usize], a, b))
    }

    /// Whether some triangle has the edge {a, b}.
    pub(crate) fn edge_exists(&self, a: u32, b: u32) -> bool {
        // A point outside the mesh has no edge, and most candidates are such points: their
        // answer needs no walk around `a`.
        self.in_mesh(b)
            && self
                .triangles_at(a)
                .any(|t| self.tris[t as usize].contains(&b))
    }

    /// The vertex of the triangle that holds v→u (the front edge u→v) opposite the edge.
    pub(crate) fn front_apex(&self, u: u32) -> u32 {
        let t = self.tris[self.front_tri[u as usize] as usize];
        let v = self.next[u as usize];
        t.into_iter().find(|&x| x != u && x != v).unwrap_or(NONE)
    }

    /// Checks the topology of a patch of triangles against the current mesh; `None` when adding
    /// it would make an edge or a vertex non-manifold or break the orientation.
    pub(crate) fn check_patch(&self, patch: &[[u32; 3]]) -> Option<PatchEffect> {
        let mut scratch = PatchScratch::default();
        self.check_patch_with(patch, &mut scratch)
            .then_some(scratch.effect)
    }

    /// [`Mesh::check_patch`] on the caller's buffers, which it clears first: the growth checks
    /// a patch or more per triangle, and allocates nothing for it. On success the effect is in
    /// `scratch.effect`.
    pub(crate) fn check_patch_with(&self, patch: &[[u32; 3]], scratch: &mut PatchScratch) -> bool {
        let PatchScratch {
            effect,
            links: local,
            fresh,
        } = scratch;
        effect.consumed.clear();
        effect.internal.clear();
        local.clear();
        fresh.clear();
        // Local copies of the front links of the patch's vertices.
        for t in patch {
            for &x in t {
                if self.is_interior(x) {
                    return false;
                }
                if !local.iter().any(|e| e.0 == x) {
                    local.push((x, self.next[x as usize], self.prev[x as usize]));
                }
            }
            if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
                return false;
            }
        }
        let slot = |local: &mut Vec<(u32, u32, u32)>, x: u32| -> usize {
            local.iter().position(|e| e.0 == x).unwrap_or(0)
        };
        for (pi, t) in patch.iter().enumerate() {
            for i in 0..3 {
                let (x, y) = (t[i], t[(i + 1) % 3]);
                if let Some(pj) = patch.iter().position(|s| has_half_edge(s, y, x)) {
                    if pj == pi {
                        return false;
                    }
                    if pi < pj {
                        if self.edge_exists(x, y) {
                            return false;
                        }
                        effect.internal.push((pi, pj));
                    }
                    continue;
                }
                if patch
                    .iter()
                    .enumerate()
                    .any(|(pj, s)| pj != pi && has_half_edge(s, x, y))
                {
                    return false; // the same half-edge twice: inconsistent orientation
                }
                if self.next[x as usize] == y {
                    effect.consumed.push((x, y, pi, self.front_tri[x as usize]));
                    let (sx, sy) = (slot(local, x), slot(local, y));
                    local[sx].1 = NONE;
                    local[sy].2 = NONE;
                } else {
                    if self.edge_exists(x, y) {
                        return false;
                    }
                    fresh.push((y, x));
                }
            }
        }
        for &(y, x) in fresh.iter() {
            let (sy, sx) = (slot(local, y), slot(local, x));
            if local[sy].1 != NONE || local[sx].2 != NONE {
                return false; // a second front edge at a vertex: a bowtie
            }
            local[sy].1 = x;
            local[sx].2 = y;
        }
        true
    }

    /// Adds a patch that [`Mesh::check_patch`] accepted.
    pub(crate) fn apply_patch(&mut self, patch: &[[u32; 3]], positions: &[Vec3]) {
        let base = self.tris.len() as u32;
        // Close consumed front edges first, then open the new ones.
        for t in patch {
            for i in 0..3 {
                let (x, y) = (t[i], t[(i + 1) % 3]);
                if self.next[x as usize] == y {
                    self.next[x as usize] = NONE;
                    self.prev[y as usize] = NONE;
                    self.front_tri[x as usize] = NONE;
                }
            }
        }
        for (pi, t) in patch.iter().enumerate() {
            for i in 0..3 {
                let (x, y) = (t[i], t[(i + 1) % 3]);
                let internal = patch.iter().any(|s| has_half_edge(s, y, x));
                let had_triangle = self.edge_exists(x, y);
                if !internal && !had_triangle {
                    self.next[y as usize] = x;
                    self.prev[x as usize] = y;
                    self.front_tri[y as usize] = base + pi as u32;
                }
            }
            // Link after the loop above so `edge_exists` sees only older triangles.
        }
        for t in patch {
            self.push_triangle(*t, positions);
        }
    }

    /// Adds triangles grown elsewhere on vertices this mesh does not have yet (a tile's), and
    /// puts their boundary on the front. They must form a mesh whose every vertex is manifold,
    /// as a builder's are. Works in slices so that a million triangles still let `tick` report
    /// progress (and a cancel) every few milliseconds.
    pub(crate) fn insert_grown(
        &mut self,
        tris: &[[u32; 3]],
        positions: &[Vec3],
        tick: &mut dyn FnMut() -> Result<(), crate::Error>,
    ) -> Result<(), crate::Error> {
        const SLICE: usize = 1 << 16;
        let base = self.tris.len();
        for slice in tris.chunks(SLICE) {
            for t in slice {
                self.push_triangle(*t, positions);
            }
            tick()?;
        }
        for start in (base..self.tris.len()).step_by(SLICE) {
            for ti in start..(start + SLICE).min(self.tris.len()) {
                let t = self.tris[ti];
                for i in 0..3 {
                    let (x, y) = (t[i], t[(i + 1) % 3]);
                    if self.triangle_holding(y, x).is_none() {
                        self.next[y as usize] = x;
                        self.prev[x as usize] = y;
                        self.front_tri[y as usize] = ti as u32;
                    }
                }
            }
            tick()?;
        }
        Ok(())
    }

    fn push_triangle(&mut self, t: [u32; 3], positions: &[Vec3]) {
        let ti = self.tris.len() as u32;
        let p = t.map(|v| positions[v as usize]);
        let normal = crate::geometry::triangle_normal(p[0], p[1], p[2]);
        self.normals.push(normal);
        self.balls.push(bounding_ball(p));
        self.tris.push(t);
        let longest = p[0]
            .distance(p[1])
            .max(p[1].distance(p[2]))
            .max(p[2].distance(p[0]));
        for &v in &t {
            self.normal_sum[v as usize] += normal;
            let reach = &mut self.longest_edge[v as usize];
            *reach = reach.max(longest);
        }
        for (i, &v) in t.iter().enumerate() {
            self.corner_next.push(self.first_corner[v as usize]);
            self.first_corner[v as usize] = ti * 3 + i as u32;
        }
    }
}

impl Mesh {
    /// Removes triangle `t` if every vertex keeps a single fan (a vertex in the middle of its
    /// fan's boundary would split into a bowtie); returns whether it did. Removed triangles stay
    /// in `tris` as `[NONE; 3]` so indices stay valid; `live_triangles` drops them.
    pub(crate) fn remove_triangle(&mut self, t: u32) -> bool {
        let tri = self.tris[t as usize];
        if tri[0] == NONE {
            return false;
        }
        for &x in &tri {
            let fan = self.triangles_at(x).take(2).count();
            let borders_front = self.on_front(x)
                && (self.front_tri[x as usize] == t
                    || self.front_tri[self.prev[x as usize] as usize] == t);
            if fan > 1 && self.on_front(x) && !borders_front {
                return false;
            }
        }
        // Front edges the triangle owned disappear; its interior edges become front edges.
        let mut opened = Vec::with_capacity(3);
        for i in 0..3 {
            let (a, b) = (tri[i], tri[(i + 1) % 3]);
            if self.next[b as usize] == a && self.front_tri[b as usize] == t {
                self.next[b as usize] = NONE;
                self.prev[a as usize] = NONE;
                self.front_tri[b as usize] = NONE;
            } else {
                let other = self
                    .triangles_at(a)
                    .find(|&s| s != t && has_half_edge(&self.tris[s as usize], b, a))
                    .unwrap_or(NONE);
                opened.push((a, b, other));
            }
        }
        for (a, b, other) in opened {
            self.next[a as usize] = b;
            self.prev[b as usize] = a;
            self.front_tri[a as usize] = other;
        }
        self.unlink_triangle(t);
        true
    }

    /// Takes triangle `t` out of its corners' fans and marks it removed, leaving the front
    /// links to the caller.
    fn unlink_triangle(&mut self, t: u32) {
        let tri = self.tris[t as usize];
        for (i, &x) in tri.iter().enumerate() {
            let corner = 3 * t + i as u32;
            let mut at = self.first_corner[x as usize];
            if at == corner {
                self.first_corner[x as usize] = self.corner_next[corner as usize];
            } else {
                while at != NONE {
                    let nx = self.corner_next[at as usize];
                    if nx == corner {
                        self.corner_next[at as usize] = self.corner_next[corner as usize];
                        break;
                    }
                    at = nx;
                }
            }
        }
        let normal = self.normals[t as usize];
        for &x in &tri {
            self.normal_sum[x as usize] = if self.in_mesh(x) {
                self.normal_sum[x as usize] - normal
            } else {
                Vec3::ZERO
            };
        }
        if let Some(journal) = &mut self.journal {
            journal.push((t, tri));
        }
        self.tris[t as usize] = [NONE; 3];
    }

    /// The triangles made since slot `first` and still in the mesh.
    pub(crate) fn live_since(&self, first: u32) -> Vec<u32> {
        (first..self.tris.len() as u32)
            .filter(|&t| self.tris[t as usize][0] != NONE)
            .collect()
    }

    /// Undoes a change of many steps begun when the mesh had `first` triangle slots, with the
    /// journal `taken_out` kept since: takes out every triangle made since and puts back every
    /// older one taken out (a step that put triangles back made them new ones, so the older
    /// ones are all that was there before).
    pub(crate) fn undo_since(
        &mut self,
        first: u32,
        taken_out: &[(u32, [u32; 3])],
        positions: &[Vec3],
    ) {
        let made = self.live_since(first);
        let older: Vec<[u32; 3]> = taken_out
            .iter()
            .filter(|&&(t, _)| t < first)
            .map(|&(_, tri)| tri)
            .collect();
        let around = self.touched_by(&made, &older);
        self.unlink_triangles(&made);
        self.link_triangles(&older, positions, &around);
    }

    /// The triangles that were not removed.
    pub(crate) fn live_triangles(&self) -> Vec<[u32; 3]> {
        self.tris.iter().copied().filter(|t| t[0] != NONE).collect()
    }
}

/// Replacing triangles by others in one step (a point's cavity by its fan, see `covered`).
/// Where the cavity reaches a front vertex in the middle of its fan, taking the cavity out one
/// triangle at a time would split that fan in two on the way (a bowtie, which the front links
/// cannot hold), though the fan that replaces the cavity joins it again.
impl Mesh {
    /// Whether, with triangles `old` replaced by `new`, every vertex of either keeps one fan
    /// (a disk, or a wedge open on one side) with each of its edges once in each direction, so
    /// every edge has at most two triangles, oriented alike; no vertex may be left bare.
    pub(crate) fn replacement_keeps_manifold(&self, old: &[u32], new: &[[u32; 3]]) -> bool {
        if old.iter().any(|&t| self.tris[t as usize][0] == NONE)
            || new
                .iter()
                .any(|t| t[0] == t[1] || t[1] == t[2] || t[2] == t[0])
        {
            return false;
        }
        // Each triangle at v as (a, b), its corners after v in order: it follows the one
        // ending at a and precedes the one starting at b.
        let mut fan: Vec<(u32, u32)> = Vec::new();
        for v in self.touched_by(old, new) {
            fan.clear();
            let kept = self.triangles_at(v).filter(|t| !old.contains(t));
            fan.extend(kept.map(|t| after(self.tris[t as usize], v)));
            fan.extend(new.iter().filter(|t| t.contains(&v)).map(|&t| after(t, v)));
            let n = fan.len();
            let twice =
                (0..n).any(|i| (i + 1..n).any(|j| fan[i].0 == fan[j].0 || fan[i].1 == fan[j].1));
            if n == 0 || twice {
                return false;
            }
            // From the triangle nothing precedes (any, around a disk): one walk must visit all;
            // a second piece of fan is never reached.
            let start = (0..n)
                .find(|&i| !fan.iter().any(|f| f.1 == fan[i].0))
                .unwrap_or(0);
            let (mut at, mut walked) = (start, 1);
            while let Some(next) = fan.iter().position(|f| f.0 == fan[at].1) {
                if next == start || walked > n {
                    break;
                }
                (at, walked) = (next, walked + 1);
            }
            if walked != n {
                return false;
            }
        }
        true
    }

    /// The corners of triangles `old` and `new`, sorted, each once.
    pub(crate) fn touched_by(&self, old: &[u32], new: &[[u32; 3]]) -> Vec<u32> {
        let mut touched: Vec<u32> = old
            .iter()
            .flat_map(|&t| self.tris[t as usize])
            .chain(new.iter().flatten().copied())
            .collect();
        touched.sort_unstable();
        touched.dedup();
        touched
    }

    /// Takes triangles `old` out of the fans; the front links stay as they were, stale, until
    /// `link_triangles` puts the replacement in.
    pub(crate) fn unlink_triangles(&mut self, old: &[u32]) {
        for &t in old {
            self.unlink_triangle(t);
        }
    }

    /// Adds `tris` and rebuilds the front links at the vertices `touched` (every corner of the
    /// triangles unlinked and added): an edge with one triangle is a front edge.
    pub(crate) fn link_triangles(
        &mut self,
        tris: &[[u32; 3]],
        positions: &[Vec3],
        touched: &[u32],
    ) {
        for t in tris {
            self.push_triangle(*t, positions);
        }
        for &v in touched {
            self.next[v as usize] = NONE;
            self.prev[v as usize] = NONE;
            self.front_tri[v as usize] = NONE;
        }
        for &v in touched {
            let fan: Vec<u32> = self.triangles_at(v).collect();
            for t in fan {
                let tri = self.tris[t as usize];
                for i in 0..3 {
                    let (x, y) = (tri[i], tri[(i + 1) % 3]);
                    if (x == v || y == v) && self.triangle_holding(y, x).is_none() {
                        self.next[y as usize] = x;
                        self.prev[x as usize] = y;
                        self.front_tri[y as usize] = t;
                    }
                }
            }
        }
    }
}

/// The corners of `t` after `v`, in order.
fn after(t: [u32; 3], v: u32) -> (u32, u32) {
    match t.iter().position(|&x| x == v) {
        Some(0) => (t[1], t[2]),
        Some(1) => (t[2], t[0]),
        _ => (t[0], t[1]),
    }
}

/// A ball around the centroid that holds the triangle, padded by a few units in the last place
/// of the coordinates so that rounding never leaves a corner outside.
fn bounding_ball(p: [Vec3; 3]) -> glam::Vec4 {
    let centre = (p[0] + p[1] + p[2]) / 3.0;
    let r2 = p
        .iter()
        .map(|&q| q.distance_squared(centre))
        .fold(0.0f32, f32::max);
    let ulps = 8.0 * f32::EPSILON * centre.abs().max_element().max(r2.sqrt());
    centre.extend(r2.sqrt() * (1.0 + 1e-5) + ulps)
}

/// Whether a ball (centre, radius) reaches the box [lo, hi].
pub(crate) fn ball_meets_box(ball: glam::Vec4, lo: Vec3, hi: Vec3) -> bool {
    let c = ball.truncate();
    let gap = (lo - c).max(c - hi).max(Vec3::ZERO);
    gap.length_squared() <= ball.w * ball.w
}

pub(crate) fn has_half_edge(t: &[u32; 3], x: u32, y: u32) -> bool {
    (t[0] == x && t[1] == y) || (t[1] == x && t[2] == y) || (t[2] == x && t[0] == y)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> (Vec<Vec3>, Mesh) {
        let p = vec![
            Vec3::new(0., 0., 0.),
            Vec3::new(1., 0., 0.),
            Vec3::new(1., 1., 0.),
            Vec3::new(0., 1., 0.),
            Vec3::new(2., 0.5, 0.),
            Vec3::new(0.5, 3., 0.),
        ];
        let mut m = Mesh::new(p.len());
        assert!(m.check_patch(&[[0, 1, 2]]).is_some());
        m.apply_patch(&[[0, 1, 2]], &p);
        (p, m)
    }

    #[test]
    fn a_seed_opens_three_front_edges_against_its_orientation() {
        let (_, m) = square();
        assert_eq!(m.next[1], 0);
        assert_eq!(m.next[0], 2);
        assert_eq!(m.next[2], 1);
        assert_eq!(m.front_apex(1), 2);
    }

    #[test]
    fn extension_and_ear_keep_one_front_edge_per_vertex() {
        let (p, mut m) = square();
        // Extend across front edge 0→2 with free vertex 3: triangle (0, 2, 3).
        let e = m.check_patch(&[[0, 2, 3]]).expect("extension");
        assert_eq!(e.consumed.len(), 1);
        m.apply_patch(&[[0, 2, 3]], &p);
        assert_eq!((m.next[0], m.next[3], m.next[2]), (3, 2, 1));
        // Reusing the same orientation twice is refused.
        assert!(m.check_patch(&[[0, 1, 3]]).is_none());
        // Ear at vertex 2: front 3→2→1, triangle (3, 2, 1).
        assert!(m.check_patch(&[[3, 2, 1]]).is_some());
        m.apply_patch(&[[3, 2, 1]], &p);
        assert!(m.is_interior(2));
        // A triangle at an interior vertex is refused.
        assert!(m.check_patch(&[[2, 4, 5]]).is_none());
        // The last three front edges form a 3-loop 1→0→3→1; closing it empties the front.
        assert!(m.check_patch(&[[1, 0, 3]]).is_some());
        m.apply_patch(&[[1, 0, 3]], &p);
        assert!((0..4).all(|v| !m.on_front(v)));
    }

    #[test]
    fn removing_a_triangle_reopens_its_edges_and_frees_lonely_vertices() {
        let (p, mut m) = square();
        m.apply_patch(&[[0, 2, 3]], &p);
        assert!(m.remove_triangle(1));
        assert!(!m.in_mesh(3));
        assert_eq!((m.next[0], m.next[2], m.next[1]), (2, 1, 0));
        assert_eq!(m.live_triangles(), vec![[0, 1, 2]]);
        assert!(m.check_patch(&[[0, 2, 3]]).is_some());
    }

    /// Whether a triangle list is edge- and vertex-manifold around `vertices`, judged another
    /// way than `replacement_keeps_manifold`: every half-edge once, and each vertex's link (the
    /// edges opposite it) one path or one cycle.
    fn manifold_at(tris: &[[u32; 3]], vertices: &[u32]) -> bool {
        let mut all: Vec<(u32, u32)> = tris
            .iter()
            .flat_map(|&t| (0..3).map(move |i| (t[i], t[(i + 1) % 3])))
            .collect();
        all.sort_unstable();
        if all.windows(2).any(|w| w[0] == w[1]) {
            return false;
        }
        vertices.iter().all(|&v| {
            let link: Vec<(u32, u32)> = tris
                .iter()
                .filter(|t| t.contains(&v))
                .map(|&t| after(t, v))
                .collect();
            let mut ends: Vec<u32> = link.iter().flat_map(|&(a, b)| [a, b]).collect();
            ends.sort_unstable();
            let mut points = ends.clone();
            points.dedup();
            let degree_ok = points
                .iter()
                .all(|p| ends.iter().filter(|&e| e == p).count() <= 2);
            // Connected: grow from the first link edge.
            let mut reached = vec![link.first().map_or(NONE, |e| e.0)];
            let mut grew = true;
            while grew {
                grew = false;
                for &(a, b) in &link {
                    for (x, y) in [(a, b), (b, a)] {
                        if reached.contains(&x) && !reached.contains(&y) {
                            reached.push(y);
                            grew = true;
                        }
                    }
                }
            }
            let path_or_cycle = link.len() == points.len() || link.len() + 1 == points.len();
            !link.is_empty() && degree_ok && reached.len() == points.len() && path_or_cycle
        })
    }

    #[test]
    fn replacements_agree_with_a_brute_force_manifold_check_and_relink_the_front() {
        // A 6 × 6 grid, two triangles per square, with random triangles taken out (each as
        // `remove_triangle` allows), then a random connected cavity replaced by the fan from a
        // free vertex 36 to its rim: as it is, less one triangle, with a kept triangle once
        // more, or over a cavity that holds a vertex's whole star.
        let side = 6u32;
        let p: Vec<Vec3> = (0..side * side)
            .map(|i| Vec3::new((i % side) as f32, (i / side) as f32, 0.0))
            .chain([Vec3::new(2.5, 2.5, 0.3)])
            .collect();
        let free = side * side;
        let mut grid = Vec::new();
        for y in 0..side - 1 {
            for x in 0..side - 1 {
                let a = y * side + x;
                let (b, c, d) = (a + 1, a + side + 1, a + side);
                grid.push([a, b, c]);
                grid.push([a, c, d]);
            }
        }
        let mut state = 12345u64;
        let mut rand = |n: usize| {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 33) as usize) % n
        };
        let (mut accepted, mut refused) = (0, 0);
        for _ in 0..600 {
            let mut m = Mesh::new(p.len());
            m.insert_grown(&grid, &p, &mut || Ok(())).unwrap();
            for _ in 0..rand(12) {
                m.remove_triangle(rand(grid.len()) as u32);
            }
            let live: Vec<u32> = (0..m.tris.len() as u32)
                .filter(|&t| m.tris[t as usize][0] != NONE)
                .collect();
            let mode = rand(5);
            let mut cavity = vec![live[rand(live.len())]];
            if mode == 2 {
                // The whole star of one of the seed's corners: an interior one is left bare.
                let v = m.tris[cavity[0] as usize][rand(3)];
                cavity = m.triangles_at(v).collect();
            }
            for _ in 0..rand(5) {
                let t = m.tris[cavity[rand(cavity.len())] as usize];
                let k = rand(3);
                if let Some(across) = m.triangle_holding(t[(k + 1) % 3], t[k])
                    && !cavity.contains(&across)
                {
                    cavity.push(across);
                }
            }
            let old: Vec<[u32; 3]> = cavity.iter().map(|&t| m.tris[t as usize]).collect();
            let rim: Vec<(u32, u32)> = old
                .iter()
                .flat_map(|t| (0..3).map(move |i| (t[i], t[(i + 1) % 3])))
                .filter(|&(x, y)| !old.iter().any(|s| has_half_edge(s, y, x)))
                .collect();
            let mut fan: Vec<[u32; 3]> = rim.iter().map(|&(x, y)| [x, y, free]).collect();
            match mode {
                0 if !fan.is_empty() => {
                    fan.remove(rand(fan.len()));
                }
                1 => {
                    // A kept triangle again: its half-edges twice.
                    let kept: Vec<&u32> = live.iter().filter(|t| !cavity.contains(t)).collect();
                    if let Some(&&t) = kept.get(rand(kept.len().max(1))) {
                        fan.push(m.tris[t as usize]);
                    }
                }
                _ => {}
            }
            let after_tris: Vec<[u32; 3]> = live
                .iter()
                .filter(|t| !cavity.contains(t))
                .map(|&t| m.tris[t as usize])
                .chain(fan.iter().copied())
                .collect();
            let touched = m.touched_by(&cavity, &fan);
            let expected = manifold_at(&after_tris, &touched);
            assert_eq!(
                m.replacement_keeps_manifold(&cavity, &fan),
                expected,
                "cavity {old:?}, fan {fan:?}"
            );
            if !expected {
                refused += 1;
                continue;
            }
            accepted += 1;
            m.unlink_triangles(&cavity);
            m.link_triangles(&fan, &p, &touched);
            let mut now = m.live_triangles();
            let mut want = after_tris.clone();
            now.sort_unstable();
            want.sort_unstable();
            assert_eq!(now, want);
            // The front: every edge with one triangle, against its orientation, and no other.
            for v in 0..p.len() as u32 {
                let border = after_tris.iter().find_map(|t| {
                    (0..3).map(|i| (t[i], t[(i + 1) % 3])).find(|&(x, y)| {
                        x == v && !after_tris.iter().any(|s| has_half_edge(s, y, x))
                    })
                });
                match border {
                    Some((x, y)) => {
                        assert_eq!((m.next[y as usize], m.prev[x as usize]), (x, y));
                        let t = m.tris[m.front_tri[y as usize] as usize];
                        assert!(has_half_edge(&t, x, y));
                    }
                    None => assert_eq!(m.prev[v as usize], NONE, "vertex {v}"),
                }
            }
        }
        // Both verdicts come up often enough to mean something.
        assert!(
            accepted > 100 && refused > 50,
            "{accepted} accepted, {refused} refused"
        );
    }

    /// Three triangles around vertex 0 on the rim of a half disk, and the centre of the
    /// middle one as a free vertex 5.
    fn half_fan() -> (Vec<Vec3>, Mesh) {
        let ring = |deg: f32| Vec3::new(deg.to_radians().cos(), deg.to_radians().sin(), 0.0);
        let p = vec![
            Vec3::ZERO,
            ring(0.0),
            ring(60.0),
            ring(120.0),
            ring(180.0),
            Vec3::new(0.0, 0.58, 0.0),
        ];
        let mut m = Mesh::new(p.len());
        m.insert_grown(&[[0, 1, 2], [0, 2, 3], [0, 3, 4]], &p, &mut || Ok(()))
            .unwrap();
        (p, m)
    }

    #[test]
    fn a_triangle_in_the_middle_of_a_rim_fan_is_replaced_in_one_step() {
        let (p, mut m) = half_fan();
        // Taken out alone, it would split vertex 0's fan in two.
        assert!(!m.replacement_keeps_manifold(&[1], &[]));
        assert!(!m.remove_triangle(1));
        // Replaced by the fan from the free vertex, the fan at 0 is one wedge again.
        let fan = [[0, 2, 5], [2, 3, 5], [3, 0, 5]];
        assert!(m.replacement_keeps_manifold(&[1], &fan));
        let touched = m.touched_by(&[1], &fan);
        m.unlink_triangles(&[1]);
        m.link_triangles(&fan, &p, &touched);
        assert_eq!(m.live_triangles().len(), 5);
        // The rim is as it was: 4 → 3 → 2 → 1 → 0 → 4 along the front, 5 inside.
        assert_eq!(
            [m.next[4], m.next[3], m.next[2], m.next[1], m.next[0]],
            [3, 2, 1, 0, 4]
        );
        assert!(m.is_interior(5));
        assert_eq!(m.triangles_at(0).count(), 4);
    }

    #[test]
    fn a_replacement_that_repeats_a_half_edge_or_strands_a_vertex_is_refused() {
        let (_, m) = half_fan();
        // (0, 2, 5) and (0, 2, 3) both hold 0 → 2 with the middle one kept.
        assert!(!m.replacement_keeps_manifold(&[0], &[[0, 2, 5], [2, 1, 5]]));
        // Taking out the first triangle for nothing leaves vertex 1 bare.
        assert!(!m.replacement_keeps_manifold(&[0], &[]));
        // The last one: vertex 4 would be bare too. Put back as it was, it is fine.
        assert!(!m.replacement_keeps_manifold(&[2], &[]));
        assert!(m.replacement_keeps_manifold(&[2], &[[0, 3, 4]]));
    }

    #[test]
    fn touching_a_front_vertex_alone_is_a_bowtie_and_refused() {
        let (p, mut m) = square();
        m.apply_patch(&[[0, 2, 3]], &p);
        // Seed-like triangle at front vertex 3 with two free vertices.
        assert!(m.check_patch(&[[3, 4, 5]]).is_none());
    }
}
