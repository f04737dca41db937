//! Closing the small holes a front leaves behind.
//!
//! The front stops where no candidate passes the rules; between fronts that met, that leaves
//! small loops of front edges with no free point inside. A loop of at most `max_hole_edges`
//! edges (and every 3-edge loop) is closed by clipping ears best-first: an ear (a, b, c) of
//! consecutive loop vertices is a patch like any other, checked for topology, folds against its
//! two neighbours and intersections, and scored by its smallest angle. Ears whose largest angle
//! exceeds `MAX_HOLE_ANGLE_DEG` are refused, which is also what keeps true boundaries open: the
//! loop around a real opening is long and nearly straight at every vertex, so it has no
//! acceptable ear, while a gap in the sampling is small and has.
//!
//! One kind of loop is closed though its fill breaks those bounds: the flat end of a thin part
//! that has no point inside its rim (`ends_a_part`), capped whole.
//!
//! A loop held open by a fold next to it (a stray sample the front wrapped around, so that
//! triangles along the loop face against the surface and no fill can lie flat against them)
//! is closed by taking the fold out with it (`unfold_and_fill`): the folded triangles, found
//! against the mean normal of a few rings around the loop, go in one step with the loop's own,
//! the wider loop is filled around the points they freed, and a freed point the fill leaves
//! out lies under the surface there and goes in as a covered point does (`covered`).

use crate::Error;
use crate::front::{Builder, PatchLimits};
use crate::geometry::{min_max_angle, smallest_angle};
use crate::loop_triangulation::{FillBounds, best_triangulation_with};
use crate::mesh::NONE;
use crate::progress::{Reporter, Stage};
use crate::rules::{CREASE_FOLD_DEG, CREASE_MIN_ANGLE_DEG, RIDGE_FOLD_DEG};
use glam::{Vec2, Vec3};

const MAX_HOLE_ANGLE_DEG: f32 = 150.0;
/// How far a hole triangle's new edge may reach, in k-nearest radii (the growth's bound is 1):
/// a gap in the sampling is bridged by edges a little longer than the growth's, while the
/// opening of a real boundary (the base holes of the Stanford bunny, five to twelve spacings
/// wide) would need longer ones. At 1 the small loops of random samplings stay open (igea 1M:
/// 1427 loops against 230); without a bound the bunny's base holes were bridged.
const HOLE_EDGE_REACH: f32 = 1.25;
/// Loops of at most this many edges take new edges of any reach (within `MAX_DIAGONAL_RATIO`
/// of their mean edge): each loop edge is itself within the fillers' reach, so the diagonal of
/// a quadrilateral spans at most two reaches and no opening wider than that can hide behind
/// one. The loops this closes are empty spots of a random sampling whose diagonals are just
/// beyond the bound (igea 1M: four flat quadrilaterals, diagonals 1.29–1.42 k-nearest radii).
const ANY_REACH_LOOP_EDGES: usize = 4;
/// Folds allowed between a hole triangle and its neighbours: looser than the growth rule, since
/// a hole on a curved part must bend to close.
const MAX_HOLE_FOLD_DEG: f32 = 80.0;

/// The vertices of every front loop, each loop in front order.
pub(crate) fn front_loops(b: &Builder) -> Vec<Vec<u32>> {
    let n = b.pos.len();
    let mut seen = vec![false; n];
    let mut loops = Vec::new();
    for s in 0..n as u32 {
        if seen[s as usize] || !b.mesh.on_front(s) {
            continue;
        }
        let mut lp = Vec::new();
        let mut v = s;
        while v != NONE && !seen[v as usize] {
            seen[v as usize] = true;
            lp.push(v);
            v = b.mesh.next[v as usize];
        }
        loops.push(lp);
    }
    loops
}

/// Components of at most this many triangles are specks (see `dissolve_specks`).
pub(crate) const SPECK_TRIANGLES: usize = 2;

/// Removes the specks, components of one or two triangles, and regrows the front into the
/// points they held. A speck is almost always a seed that started inside a hole the fronts
/// around it left and could grow no further: as a component of its own it counts two loops
/// (its own and the hole's) and keeps the hole from being filled. Freed, its points are
/// candidates again for the front edges around them. A speck with no other mesh among its
/// points' neighbours stays. Returns how many specks were removed.
pub(crate) fn dissolve_specks(b: &mut Builder, rep: &mut Reporter) -> Result<usize, Error> {
    let mut freed: Vec<u32> = Vec::new();
    let mut dissolved = 0;
    for lp in front_loops(b) {
        if lp.len() > SPECK_TRIANGLES + 2 || lp.iter().any(|&v| !b.mesh.on_front(v)) {
            continue;
        }
        let mut speck: Vec<u32> = lp.iter().flat_map(|&v| b.mesh.triangles_at(v)).collect();
        speck.sort_unstable();
        speck.dedup();
        let isolated = speck.len() <= SPECK_TRIANGLES
            && speck
                .iter()
                .all(|&t| b.mesh.tris[t as usize].iter().all(|v| lp.contains(v)));
        // Stuck in a hole: other mesh among its points' neighbours. A speck with none is a part
        // of its own (a cloud of three or four points), whose points would only stay unused.
        let surrounded = || {
            lp.iter().any(|&v| {
                b.nbrs
                    .of(v)
                    .iter()
                    .any(|&x| !lp.contains(&x) && b.mesh.in_mesh(x))
            })
        };
        if !isolated || !surrounded() {
            continue;
        }
        let mut removed = 0;
        for &t in &speck {
            removed += usize::from(b.mesh.remove_triangle(t));
        }
        if removed > 0 {
            dissolved += 1;
            freed.extend(lp.iter().copied().filter(|&v| !b.mesh.in_mesh(v)));
        }
    }
    if freed.is_empty() {
        return Ok(0);
    }
    // The front vertices near the freed points are where the regrowth starts.
    let nbrs = b.nbrs;
    for &p in &freed {
        for &x in nbrs.of(p) {
            if b.mesh.on_front(x) {
                b.enqueue(x);
            }
        }
    }
    b.grow_all_passes(rep, b.pos.len())?;
    Ok(dissolved)
}

/// Full sweeps over every loop: the repair of one loop can leave a neighbour fillable.
const FULL_SWEEPS: usize = 2;
/// Sweeps after those, at most, while they close any; each passes over the loops that are
/// exactly as they were when they last failed (raw bunny scans: 5991 → 5625 loops for 0.8 s
/// more; sweeping everything again would cost 1.5 s a sweep there).
const LATE_SWEEPS: usize = 4;

/// Closes the holes it can, sweep after sweep (the specks go after the first), first under the
/// covering guard, then without it; returns how many loops were closed.
pub(crate) fn close_all(
    b: &mut Builder,
    max_edges: usize,
    rep: &mut Reporter,
) -> Result<usize, Error> {
    let mut closed = 0;
    let mut failed = FailedLoops::new();
    for covering in [Covering::Refused, Covering::Allowed] {
        // Without the guard, one full sweep: what the repairs could reach they reached.
        let full = match covering {
            Covering::Refused => FULL_SWEEPS,
            Covering::Allowed => 1,
        };
        for i in 0..full + LATE_SWEEPS {
            let late = i >= full;
            // A late sweep skips what failed in the last full sweep or a late one since.
            if !late {
                failed.clear();
            }
            let now = close_holes(b, max_edges, rep, &mut failed, late, covering)?;
            closed += now;
            if covering == Covering::Refused && i == 0 {
                dissolve_specks(b, rep)?;
            }
            if late && now == 0 {
                break;
            }
        }
    }
    Ok(closed)
}

/// The smallest angle (degrees) of a whole-loop fill that may fold as far as the crease pass in
/// the sweeps without the covering guard: a loop still open then is most often a crumpled spot
/// (two overlapping scans, an undersampled tip) whose only fills fold 80–135° with triangles
/// under the crease pass's 25°. At 10°, the sliver threshold of the angle figures, such a fill
/// adds no triangle under it. Raw bunny scans 3866 → 3315 loops, horse 9 → 8, oni 8 → 6,
/// Beethoven 15 → 14; the bunny's five true holes and the half sphere's rim stay open.
const LAST_CREASE_MIN_ANGLE_DEG: f32 = 10.0;

/// Whether a hole's triangles may lie over free points (`Builder::covered_point`).
#[derive(Clone, Copy, PartialEq)]
enum Covering {
    /// Refused: a free point near a loop is one its fillers should take in, and a repair's
    /// regrowth may still reach it.
    Refused,
    /// Allowed, once the sweeps under the guard are done: the point stays free whether the hole
    /// closes or not, and over a closed mesh `covered` may insert it. Raw bunny scans: 4316 →
    /// 3866 loops, 7109 → 6914 unused points, 23 → 21 components (the hole stage 8.3 → 10.1 s);
    /// igea 1M: 186 → 178 loops, 30 → 27 unused points.
    ///
    /// These sweeps also judge a fill by the stacking guard rather than the free sectors (see
    /// `hole_limits`).
    Allowed,
}

/// Loops no filler closed, each as `front_loops` lists it (from its smallest vertex, in front
/// order), so that a later sweep can pass over a loop that is still exactly the same.
type FailedLoops = std::collections::HashSet<Vec<u32>>;

/// Closes the loops it can in one sweep; returns how many were closed completely. Loops that
/// stay open are added to `failed`; with `skip_failed`, a loop already there is not tried again.
fn close_holes(
    b: &mut Builder,
    max_edges: usize,
    rep: &mut Reporter,
    failed: &mut FailedLoops,
    skip_failed: bool,
    covering: Covering,
) -> Result<usize, Error> {
    let mut closed = 0;
    let loops = front_loops(b);
    let count = loops.len();
    for (i, lp) in loops.into_iter().enumerate() {
        if i % 64 == 0 {
            rep.tick(Stage::Holes, i as f32 / count as f32)?;
        }
        if lp.len() > max_edges.max(3) || lp.iter().any(|&v| !b.mesh.on_front(v)) {
            continue; // too long, or already changed by the repair of a neighbouring loop
        }
        if skip_failed && failed.contains(&lp) {
            continue;
        }
        b.last_blocker = NONE;
        if fill(b, &lp, covering)
            || widen_and_fill(b, &lp, max_edges, covering)
            || unfold_and_fill(b, &lp, max_edges, covering)
            || repair_and_fill(b, &lp, max_edges, covering, rep)?
            || (covering == Covering::Allowed && fold_across_a_ridge(b, &lp))
        {
            closed += 1;
        } else {
            failed.insert(lp);
        }
    }
    Ok(closed)
}

/// The fillers in order: the fan from an enclosed point, the whole-loop triangulation, the
/// points enclosed meshed first, ears.
fn fill(b: &mut Builder, lp: &[u32], covering: Covering) -> bool {
    let free = free_neighbours(b, lp);
    fill_around_a_point(b, lp, &free, covering)
        || triangulate_loop(b, lp, covering)
        || (lp.len() <= MAX_ENCLOSING_LOOP_EDGES && fill_around_points(b, lp, &free, covering))
        || close_loop(b, lp.to_vec(), false, covering)
        || cap_an_end(b, lp, covering)
}

/// The flattest a loop may be for `ends_a_part`: its vertices within this share of its mean
/// radius of its plane.
const MAX_CAP_ROUGHNESS: f32 = 0.1;
/// The widest loop capped, in its mean edge lengths of mean radius: a hoof's sole in the
/// horse's vertex set is 1.7–2.2 (its rim is every point it has); the rim of a half sphere
/// sampled as coarsely as `cgal_half_325` is 4.8.
const MAX_CAP_RADIUS_EDGES: f32 = 3.0;
/// How far a neighbour of the loop may lie beyond its plane, away from the part it ends, in
/// mean edge lengths (the horse's soles: 0.06–0.08; the bunny's true base holes, in a base that
/// bends on past them: 0.33–1.34).
const MAX_CAP_BEYOND_EDGES: f32 = 0.15;
/// The triangles along the loop must stand off its plane, on average, by at least this angle
/// (as the cosine of the angle between normal and axis): a hole in a flat face has them in it.
const MAX_CAP_WALL_COS: f32 = 0.8;

/// Whether loop `lp` is the flat open end of a part: its vertices in a plane, the triangles
/// along it standing off that plane, and no point around it beyond the plane. Such an end,
/// where the sampling has no point inside (a hoof's sole in a model's vertex set, a rod's
/// end), cannot be filled under the diagonal and reach bounds that keep real openings open,
/// nor within the hole folds (its fill folds ~60–90° against the wall).
fn ends_a_part(b: &Builder, lp: &[u32]) -> bool {
    let p: Vec<Vec3> = lp.iter().map(|&v| b.pos[v as usize]).collect();
    let n = p.len();
    let axis = crate::loop_triangulation::newell_normal(&p);
    if n < 4 || axis == Vec3::ZERO {
        return false;
    }
    let centre = p.iter().copied().sum::<Vec3>() / n as f32;
    let mean_edge = (0..n).map(|i| p[i].distance(p[(i + 1) % n])).sum::<f32>() / n as f32;
    let radius = p.iter().map(|q| q.distance(centre)).sum::<f32>() / n as f32;
    let height = |q: Vec3| (q - centre).dot(axis);
    if radius > MAX_CAP_RADIUS_EDGES * mean_edge
        || p.iter()
            .any(|&q| height(q).abs() > MAX_CAP_ROUGHNESS * radius)
    {
        return false;
    }
    // The side the part lies on: that of the triangles along the loop.
    let mut wall_cos = 0.0;
    let mut side = 0.0;
    for &v in lp {
        let t = b.mesh.front_tri[v as usize];
        if t == NONE {
            return false;
        }
        wall_cos += b.mesh.normals[t as usize].dot(axis).abs();
        let corners = b.mesh.tris[t as usize].map(|w| b.pos[w as usize]);
        side += height((corners[0] + corners[1] + corners[2]) / 3.0);
    }
    if wall_cos / n as f32 > MAX_CAP_WALL_COS || side == 0.0 {
        return false;
    }
    let up = side.signum();
    lp.iter()
        .flat_map(|&v| b.nbrs.of(v).iter().copied())
        .filter(|&w| w != NONE && b.alive[w as usize])
        .all(|w| up * height(b.pos[w as usize]) >= -MAX_CAP_BEYOND_EDGES * mean_edge)
}

/// Caps a part's flat open end (see `ends_a_part`) with its best triangulation, as long as its
/// edges may be and folding against the wall as far as the crease pass.
fn cap_an_end(b: &mut Builder, lp: &[u32], covering: Covering) -> bool {
    if !ends_a_part(b, lp) {
        return false;
    }
    let p: Vec<Vec3> = lp.iter().map(|&v| b.pos[v as usize]).collect();
    let n = lp.len();
    let across: Vec<Option<Vec3>> = (0..n)
        .map(|i| {
            let (u, v) = (lp[i], lp[(i + 1) % n]);
            (b.mesh.next[u as usize] == v)
                .then(|| b.mesh.normals[b.mesh.front_tri[u as usize] as usize])
        })
        .collect();
    let bounds = FillBounds {
        across: &across,
        cos_fold: CREASE_FOLD_DEG.to_radians().cos(),
        min_angle: 0.0,
    };
    let mut scratch = std::mem::take(&mut b.fill_scratch);
    let found = best_triangulation_with(
        &p,
        &bounds,
        |i, j| !b.mesh.edge_exists(lp[i], lp[j]),
        &mut scratch,
    );
    b.fill_scratch = scratch;
    let Some(fill) = found else {
        return false;
    };
    let patch: Vec<[u32; 3]> = fill.triangles.iter().map(|t| t.map(|i| lp[i])).collect();
    let limits = PatchLimits {
        edge_reach: f32::INFINITY,
        ..hole_limits(covering, lp).crease_folds()
    };
    b.patch_is_valid(&patch, limits) && {
        b.add_patch(&patch);
        true
    }
}

/// The points near a loop that may still be meshed: the alive neighbours of its vertices not
/// in the mesh, sorted by index. Most loops have none.
fn free_neighbours(b: &Builder, lp: &[u32]) -> Vec<u32> {
    let mut free: Vec<u32> = lp
        .iter()
        .flat_map(|&v| b.nbrs.of(v).iter().copied())
        .filter(|&x| b.alive[x as usize] && !b.mesh.in_mesh(x))
        .collect();
    free.sort_unstable();
    free.dedup();
    free
}

/// Most free points a loop may enclose for `fill_around_points` to take them in.
const MAX_ENCLOSED_POINTS: usize = 16;
/// Longest loop `fill_around_points` is tried on. The short loops are where the growth left
/// points against an edge it made (a 3-edge loop would otherwise close over them); longer ones
/// are left to the repair's regrowth: trying every loop cost the raw bunny scans 1 s more in
/// the hole stage and closed none more.
const MAX_ENCLOSING_LOOP_EDGES: usize = 6;

/// Those of the `free` points that a loop encloses: they project inside it on the plane of its
/// Newell normal, no farther from that plane than its mean edge. A loop whose Newell normal
/// points away from the mesh around it bounds the mesh from outside and encloses nothing.
fn enclosed_points(b: &Builder, lp: &[u32], free: &[u32]) -> Vec<u32> {
    if free.is_empty() {
        return Vec::new();
    }
    let p: Vec<Vec3> = lp.iter().map(|&v| b.pos[v as usize]).collect();
    let normal = crate::loop_triangulation::newell_normal(&p);
    let n = p.len();
    let around: Vec3 = (0..n)
        .filter(|&i| b.mesh.next[lp[i] as usize] == lp[(i + 1) % n])
        .map(|i| b.mesh.normals[b.mesh.front_tri[lp[i] as usize] as usize])
        .sum();
    if normal == Vec3::ZERO || normal.dot(around) <= 0.0 {
        return Vec::new();
    }
    let centre = p.iter().sum::<Vec3>() / n as f32;
    let mean_edge = (0..n).map(|i| p[i].distance(p[(i + 1) % n])).sum::<f32>() / n as f32;
    let (e1, e2) = normal.any_orthonormal_pair();
    let flat = |x: Vec3| Vec2::new((x - centre).dot(e1), (x - centre).dot(e2));
    let ring: Vec<Vec2> = p.iter().map(|&x| flat(x)).collect();
    free.iter()
        .copied()
        .filter(|&x| {
            let q = b.pos[x as usize];
            (q - centre).dot(normal).abs() <= mean_edge && winds_around(&ring, flat(q))
        })
        .collect()
}

/// Whether the closed polygon `ring` winds around `q` (a non-zero winding number).
fn winds_around(ring: &[Vec2], q: Vec2) -> bool {
    let n = ring.len();
    let mut winding = 0i32;
    for i in 0..n {
        let (a, c) = (ring[i], ring[(i + 1) % n]);
        let side = (c - a).perp_dot(q - a);
        if a.y <= q.y && c.y > q.y && side > 0.0 {
            winding += 1;
        } else if a.y > q.y && c.y <= q.y && side < 0.0 {
            winding -= 1;
        }
    }
    winding != 0
}

/// A loop around free points the growth could not use (each too close to a loop edge for the
/// distance rule, or in a notch its sectors refuse; a 3-edge loop would otherwise close over
/// them) takes them in one at a time, each time by the best-shaped triangle from a loop edge
/// to an enclosed point that passes the hole checks, and the loop left, enclosing none, is
/// triangulated whole. All or nothing: unless the hole closes, the triangles are taken back.
fn fill_around_points(b: &mut Builder, lp: &[u32], free: &[u32], covering: Covering) -> bool {
    let mut inner = enclosed_points(b, lp, free);
    if inner.is_empty() || inner.len() > MAX_ENCLOSED_POINTS {
        return false;
    }
    let blocker = b.last_blocker;
    let mut lp = lp.to_vec();
    let limits = hole_limits(covering, &lp);
    let first = b.mesh.tris.len();
    let mut moves: Vec<(f32, usize, usize)> = Vec::new();
    while !inner.is_empty() {
        moves.clear();
        let n = lp.len();
        for i in 0..n {
            let (u, v) = (lp[i], lp[(i + 1) % n]);
            if b.mesh.next[u as usize] != v {
                continue;
            }
            let behind = b.mesh.normals[b.mesh.front_tri[u as usize] as usize];
            for (j, &c) in inner.iter().enumerate() {
                let [pu, pv, pc] = [u, v, c].map(|x| b.pos[x as usize]);
                let normal = crate::geometry::triangle_normal(pu, pv, pc);
                if normal.dot(behind) >= limits.cos_fold {
                    moves.push((min_max_angle(pu, pv, pc).0, i, j));
                }
            }
        }
        moves.sort_unstable_by(|x, y| y.0.total_cmp(&x.0).then((x.1, x.2).cmp(&(y.1, y.2))));
        let move_at = |i: usize, j: usize| [lp[i], lp[(i + 1) % n], inner[j]];
        let Some(&(_, i, j)) = moves
            .iter()
            .find(|&&(_, i, j)| b.patch_is_valid(&[move_at(i, j)], limits))
        else {
            break;
        };
        b.add_trial_patch(&[move_at(i, j)]);
        lp.insert(i + 1, inner.remove(j));
    }
    let closed = inner.is_empty()
        && (triangulate_loop(b, &lp, covering) || close_loop(b, lp.clone(), true, covering));
    let added = first..b.mesh.tris.len();
    if closed {
        let tris = b.mesh.tris[added].to_vec();
        b.confirm_patch(&tris);
        return true;
    }
    for t in added.rev() {
        let taken_back = b.mesh.remove_triangle(t as u32);
        debug_assert!(taken_back, "a trial triangle is the last one at the front");
    }
    b.last_blocker = blocker;
    false
}

/// Triangles a loop may take from the mesh around it before the widened loop is filled.
const MAX_WIDENING: usize = 3;

/// A loop with no acceptable triangulation of its own, most often a sliver (a vertex lying on
/// the segment between its neighbours, where two parts of the front met edge to vertex): it
/// is widened by taking in the triangle across one of its edges, whose apex joins the loop,
/// and the widened loop is filled as a whole, which re-triangulates that triangle with the
/// hole (for the sliver: the flat vertex joined to the apex). At each depth every loop edge is
/// tried, longest first (a flat vertex lies against the longest edge); when none works the
/// longest stays taken and the next depth tries again, up to `MAX_WIDENING` triangles. Nothing
/// changes unless a filler closes the widened loop: the taken triangles are put back.
fn widen_and_fill(b: &mut Builder, lp: &[u32], max_edges: usize, covering: Covering) -> bool {
    let mut lp = lp.to_vec();
    let mut taken: Vec<[u32; 3]> = Vec::new();
    while taken.len() < MAX_WIDENING && lp.len() < max_edges.max(3) {
        let gaps = widenable_edges(b, &lp);
        let Some(&longest) = gaps.first() else {
            break;
        };
        for &i in &gaps {
            let Some((wider, tri)) = take_in(b, &lp, i) else {
                continue;
            };
            b.last_blocker = NONE;
            // Only the fillers that change nothing when they fail: ear clipping may stop
            // half-way.
            if fill_around_a_point(b, &wider, &free_neighbours(b, &wider), covering)
                || triangulate_loop(b, &wider, covering)
            {
                return true;
            }
            b.restore_triangle(tri);
        }
        let Some((wider, tri)) = take_in(b, &lp, longest) else {
            break;
        };
        taken.push(tri);
        lp = wider;
    }
    // Put back what was taken, last first: each re-closes the front edges its removal opened.
    // Unlike a single try's, these are queued, so the repair that comes next regrows there too.
    for tri in taken.into_iter().rev() {
        b.add_patch(&[tri]);
    }
    false
}

/// Removes the triangle across loop edge `i`; returns the widened loop and the triangle.
fn take_in(b: &mut Builder, lp: &[u32], i: usize) -> Option<(Vec<u32>, [u32; 3])> {
    let t = b.mesh.front_tri[lp[i] as usize];
    let tri = b.mesh.tris[t as usize];
    let apex = b.mesh.front_apex(lp[i]);
    if !b.mesh.remove_triangle(t) {
        return None;
    }
    let mut wider = lp.to_vec();
    wider.insert(i + 1, apex);
    Some((wider, tri))
}

/// The loop edges whose triangle can be taken in (its apex is interior, so the widened loop
/// stays simple), longest first, by their index in the loop.
fn widenable_edges(b: &Builder, lp: &[u32]) -> Vec<usize> {
    let n = lp.len();
    let mut gaps: Vec<(f32, usize)> = (0..n)
        .filter_map(|i| {
            let (u, v) = (lp[i], lp[(i + 1) % n]);
            if b.mesh.next[u as usize] != v {
                return None;
            }
            let apex = b.mesh.front_apex(u);
            (apex != NONE && b.mesh.is_interior(apex))
                .then(|| (b.pos[u as usize].distance_squared(b.pos[v as usize]), i))
        })
        .collect();
    gaps.sort_unstable_by(|x, y| y.0.total_cmp(&x.0).then(x.1.cmp(&y.1)));
    gaps.into_iter().map(|(_, i)| i).collect()
}

/// Triangles turned more than this (degrees) against the surface around a loop are its fold:
/// they face away from it. The faces at a sharp corner or crease stay within it, each 45–55°
/// from the mean of a 90° crease or a cube corner, 75° from that of a 30° knife edge (at 60°,
/// a face of a cube corner counted as folded where the rings took in more of the other two,
/// and the refill cut the corner). 60° → 90°: raw bunny scans 1618 → 1534 loops, Beethoven
/// 10 → 9.
const FOLD_TURN_DEG: f32 = 90.0;

/// A fold bigger than this many triangles is not crumpled sampling but a surface of its own.
const MAX_FOLD_TRIANGLES: usize = 48;

/// Most freed points an unfold may leave out of the mesh. A crumple is a point or two the
/// front wrapped around, and what the refill does not take in mostly goes back in as a covered
/// point; a fold that strands more is two layers of a scan the growth took in on both. Raw
/// bunny scans, with this bound: 2372 -> 1534 loops, 1803 -> 2002 points left out (99.50% ->
/// 99.45% used); with none (and the folds at 60°, before the stranded points were put back as
/// covered ones), 1529 loops but 2343 left out; igea 134k's last hole, a fold, needs the one.
const MAX_UNFOLD_LEFT_OUT: usize = 1;

/// Rings of triangles around a loop whose area-weighted normal is the surface it lies in.
const SURFACE_RINGS: usize = 4;

/// The triangles within `rings` rings of the vertices `lp`.
fn rings_around(b: &Builder, lp: &[u32], rings: usize) -> Vec<u32> {
    let mut verts: Vec<u32> = lp.to_vec();
    let mut tris: Vec<u32> = Vec::new();
    for _ in 0..rings {
        let mut next = Vec::new();
        for &v in &verts {
            for t in b.mesh.triangles_at(v) {
                tris.push(t);
                next.extend(b.mesh.tris[t as usize]);
            }
        }
        next.sort_unstable();
        next.dedup();
        verts = next;
    }
    tris.sort_unstable();
    tris.dedup();
    tris
}

/// The surface normal around loop `lp`: the area-weighted mean over a few rings, so that a
/// fold of a few triangles does not turn it.
fn surface_normal(b: &Builder, lp: &[u32]) -> Vec3 {
    rings_around(b, lp, SURFACE_RINGS)
        .iter()
        .map(|&t| {
            let p = b.mesh.tris[t as usize].map(|v| b.pos[v as usize]);
            (p[1] - p[0]).cross(p[2] - p[0])
        })
        .sum::<Vec3>()
        .normalize_or_zero()
}

/// The fold that holds loop `lp` open: the triangles turned more than `FOLD_TURN_DEG` against
/// `surface`, connected through their vertices to the loop's own triangles. `None` when there
/// is none or it is too big to be one.
fn fold_at(b: &Builder, lp: &[u32], surface: Vec3) -> Option<Vec<u32>> {
    let cos_turn = FOLD_TURN_DEG.to_radians().cos();
    let folded = |t: u32| b.mesh.normals[t as usize].dot(surface) < cos_turn;
    let mut fold: Vec<u32> = Vec::new();
    let mut seen: Vec<u32> = lp.to_vec();
    for &v in lp.iter().filter(|&&v| b.mesh.on_front(v)) {
        seen.extend(b.mesh.tris[b.mesh.front_tri[v as usize] as usize]);
    }
    seen.sort_unstable();
    seen.dedup();
    let mut stack = seen.clone();
    while let Some(v) = stack.pop() {
        for t in b.mesh.triangles_at(v) {
            if !folded(t) || fold.contains(&t) {
                continue;
            }
            if fold.len() == MAX_FOLD_TRIANGLES {
                return None;
            }
            fold.push(t);
            for w in b.mesh.tris[t as usize] {
                if !seen.contains(&w) {
                    seen.push(w);
                    stack.push(w);
                }
            }
        }
    }
    (!fold.is_empty()).then_some(fold)
}

/// A loop held open by a fold: triangles near it turned over against the surface. Takes them
/// out in one step, with the triangles along the loop (and any a vertex would be left holding
/// as a second fan), and fills the wider loop that leaves around the points they held; a freed
/// point the wider loop does not enclose lies under the surface there and goes in as a covered
/// point does, or stays out (`MAX_UNFOLD_LEFT_OUT`). All or nothing.
fn unfold_and_fill(b: &mut Builder, lp: &[u32], max_edges: usize, covering: Covering) -> bool {
    let surface = surface_normal(b, lp);
    let Some(mut cavity) = fold_at(b, lp, surface) else {
        return false;
    };
    cavity.extend(
        lp.iter()
            .filter(|&&v| b.mesh.on_front(v))
            .map(|&v| b.mesh.front_tri[v as usize]),
    );
    cavity.sort_unstable();
    cavity.dedup();
    if !close_cavity_fans(b, &mut cavity, MAX_FOLD_TRIANGLES) {
        return false;
    }
    let touched = b.mesh.touched_by(&cavity, &[]);
    // Every step below may take triangles out, and a failed one puts them back as new
    // triangles: undoing the whole takes out all the triangles made since `first` and puts
    // back all the older ones taken out.
    let first = b.mesh.tris.len() as u32;
    b.mesh.start_journal();
    b.mesh.unlink_triangles(&cavity);
    b.mesh.link_triangles(&[], b.pos, &touched);
    let freed: Vec<u32> = touched
        .iter()
        .copied()
        .filter(|&v| !b.mesh.in_mesh(v))
        .collect();
    let mut closed = match cavity_loop(b, &touched, max_edges) {
        Some(wide) if front_is_unfolded(b, &wide, surface) => {
            (!freed.is_empty() && fill_around_points(b, &wide, &freed, covering))
                || triangulate_loop(b, &wide, covering)
        }
        _ => false,
    };
    if closed {
        // A freed point outside the wider loop lies under the surface around it: it goes in
        // as the covered points do. Only where that leaves out at most one point does the
        // fold go.
        let left_out = freed
            .iter()
            .filter(|&&p| !b.mesh.in_mesh(p) && !crate::covered::insert_covered_point(b, p))
            .count();
        closed = left_out <= MAX_UNFOLD_LEFT_OUT;
    }
    let taken_out = b.mesh.take_journal();
    if !closed {
        b.mesh.undo_since(first, &taken_out, b.pos);
    }
    closed
}

/// Grows `cavity` until taking it out leaves every vertex with at most one fan: of a vertex
/// that would keep two or more pieces, all but the biggest join the cavity. False when the
/// cavity outgrows `limit` triangles.
pub(crate) fn close_cavity_fans(b: &Builder, cavity: &mut Vec<u32>, limit: usize) -> bool {
    loop {
        let mut grown = false;
        for v in b.mesh.touched_by(cavity, &[]) {
            let mut pieces = fan_pieces(b, v, cavity);
            if pieces.len() > 1 {
                pieces.sort_by_key(|p| std::cmp::Reverse(p.len()));
                cavity.extend(pieces[1..].iter().flatten());
                grown = true;
            }
        }
        cavity.sort_unstable();
        cavity.dedup();
        if cavity.len() > limit {
            return false;
        }
        if !grown {
            return true;
        }
    }
}

/// The pieces vertex `v`'s fan falls into without the triangles `out`: runs of triangles each
/// holding the edge the one before it ends at.
fn fan_pieces(b: &Builder, v: u32, out: &[u32]) -> Vec<Vec<u32>> {
    let fan: Vec<(u32, u32, u32)> = b
        .mesh
        .triangles_at(v)
        .filter(|t| !out.contains(t))
        .map(|t| {
            let tri = b.mesh.tris[t as usize];
            let i = tri.iter().position(|&x| x == v).unwrap_or(0);
            (t, tri[(i + 1) % 3], tri[(i + 2) % 3])
        })
        .collect();
    // A fan has a few triangles: label each with the least index it is joined to.
    let mut piece_of: Vec<usize> = (0..fan.len()).collect();
    let mut changed = true;
    while changed {
        changed = false;
        for i in 0..fan.len() {
            for j in 0..fan.len() {
                if fan[i].2 == fan[j].1 && piece_of[i] != piece_of[j] {
                    let least = piece_of[i].min(piece_of[j]);
                    (piece_of[i], piece_of[j]) = (least, least);
                    changed = true;
                }
            }
        }
    }
    let mut labels = piece_of.clone();
    labels.sort_unstable();
    labels.dedup();
    labels
        .into_iter()
        .map(|l| {
            (0..fan.len())
                .filter(|&i| piece_of[i] == l)
                .map(|i| fan[i].0)
                .collect()
        })
        .collect()
}

/// The one front loop through the vertices `touched` that a cavity's removal opened; `None`
/// if they lie on more than one loop or it has more than `max_edges` edges.
fn cavity_loop(b: &Builder, touched: &[u32], max_edges: usize) -> Option<Vec<u32>> {
    let on_front: Vec<u32> = touched
        .iter()
        .copied()
        .filter(|&v| b.mesh.on_front(v))
        .collect();
    let wide = loop_through(b, *on_front.first()?, max_edges)?;
    on_front.iter().all(|v| wide.contains(v)).then_some(wide)
}

/// The front loop through front vertex `v`, from `v` in front order; `None` if it has more
/// than `max_edges` edges.
pub(crate) fn loop_through(b: &Builder, v: u32, max_edges: usize) -> Option<Vec<u32>> {
    let mut lp = vec![v];
    let mut x = b.mesh.next[v as usize];
    while x != v {
        if x == NONE || lp.len() == max_edges {
            return None;
        }
        lp.push(x);
        x = b.mesh.next[x as usize];
    }
    Some(lp)
}

/// Whether every triangle along loop `wide` lies within `FOLD_TURN_DEG` of `surface`: the
/// fold is out.
fn front_is_unfolded(b: &Builder, wide: &[u32], surface: Vec3) -> bool {
    let cos_turn = FOLD_TURN_DEG.to_radians().cos();
    wide.iter()
        .all(|&v| b.mesh.normals[b.mesh.front_tri[v as usize] as usize].dot(surface) >= cos_turn)
}

/// Free angle (degrees) above which a loop vertex is a spike: a sliver poking into the hole,
/// left where two parts of the front met, that no filler can get around.
const SPIKE_ANGLE_DEG: f32 = 200.0;

/// A loop no filler could close: remove the spike triangles at its reflex vertices, let the
/// front regrow there under the relaxed rules (points the spikes freed get meshed again), then
/// fill the loops that remain around it.
fn repair_and_fill(
    b: &mut Builder,
    lp: &[u32],
    max_edges: usize,
    covering: Covering,
    rep: &mut Reporter,
) -> Result<bool, Error> {
    let spike = SPIKE_ANGLE_DEG.to_radians();
    let mut touched_extra: Vec<u32> = Vec::new();
    let mut doomed: Vec<u32> = lp
        .iter()
        .filter(|&&v| b.mesh.on_front(v) && b.free_angle(v) > spike)
        .flat_map(|&v| b.mesh.triangles_at(v).collect::<Vec<_>>())
        .collect();
    // And the ring of triangles along the loop: a sliver loop (three nearly collinear vertices,
    // a zig-zag) closes well once the triangles across its edges are redone with it.
    doomed.extend(
        lp.iter()
            .filter(|&&v| b.mesh.on_front(v))
            .map(|&v| b.mesh.front_tri[v as usize]),
    );
    // And the triangle that stood in the way of the fillers: a flap over the hole.
    if b.last_blocker != NONE && b.mesh.tris[b.last_blocker as usize][0] != NONE {
        doomed.push(b.last_blocker);
        touched_extra = b.mesh.tris[b.last_blocker as usize].to_vec();
    }
    doomed.sort_unstable();
    doomed.dedup();
    let mut touched: Vec<u32> = lp.to_vec();
    touched.extend(touched_extra.iter().copied().filter(|&v| v != NONE));
    let mut removed = false;
    // At most one point may be freed: the fan around a point re-meshes one, not two.
    let mut freed = 0;
    // A triangle inside the mesh can go only once the front reaches it (its corners would
    // split into bowties otherwise): the removals repeat while the front opens up to more.
    let mut progress = true;
    while progress {
        progress = false;
        for &t in &doomed {
            let tri = b.mesh.tris[t as usize];
            if tri[0] == NONE {
                continue;
            }
            let frees = tri
                .iter()
                .filter(|&&v| b.mesh.triangles_at(v).take(2).count() == 1)
                .count();
            if freed + frees > 1 {
                continue;
            }
            if b.mesh.remove_triangle(t) {
                freed += frees;
                removed = true;
                progress = true;
                touched.extend_from_slice(&tri);
            }
        }
    }
    if !removed {
        return Ok(false);
    }
    for &v in &touched {
        if b.mesh.on_front(v) {
            b.enqueue(v);
        }
    }
    b.grow_all_passes(rep, b.pos.len())?;
    // Fill what is left around the repaired place.
    let mut all_closed = true;
    for &v in &touched {
        if !b.mesh.on_front(v) {
            continue;
        }
        match loop_through(b, v, max_edges) {
            Some(lp) if fill(b, &lp, covering) => {}
            _ => all_closed = false,
        }
    }
    Ok(all_closed)
}

/// Longest new edge of a hole triangulation, as a multiple of the loop's mean edge length.
/// A gap in the sampling closes with short diagonals; the loop around a real opening (a cut-out,
/// the rim of a half sphere) cannot be triangulated without long ones, so it stays open.
const MAX_DIAGONAL_RATIO: f32 = 2.5;

/// The longest new edge a filler may make across loop `lp` (see `MAX_DIAGONAL_RATIO`).
fn max_diagonal(b: &Builder, lp: &[u32]) -> f32 {
    let n = lp.len();
    let perimeter: f32 = (0..n)
        .map(|i| b.pos[lp[i] as usize].distance(b.pos[lp[(i + 1) % n] as usize]))
        .sum();
    MAX_DIAGONAL_RATIO * (perimeter / n as f32)
}

/// The best triangulation of the whole loop at once (see `loop_triangulation`): no diagonal
/// the mesh already has, longer than `MAX_DIAGONAL_RATIO` × the mean edge or beyond the hole
/// fillers' reach, and every fold within the hole limit; failing that, a triangulation as well
/// shaped as the crease pass asks may fold as far as it lets the growth (in the sweeps without
/// the covering guard, last, one with `LAST_CREASE_MIN_ANGLE_DEG`). Unlike ear clipping it
/// reaches triangulations whose every first ear is a sliver (zig-zag loops with a reflex
/// vertex, common where two parts of the front met).
fn triangulate_loop(b: &mut Builder, lp: &[u32], covering: Covering) -> bool {
    // Per attempt: the fold the fill is searched under, the smallest angle it must keep, and
    // the smallest angle from which its validation lets it fold as far as the crease pass (a
    // fill within the hole folds may still cross a crease with good triangles).
    let attempts = [
        (MAX_HOLE_FOLD_DEG, 0.0, CREASE_MIN_ANGLE_DEG),
        (CREASE_FOLD_DEG, CREASE_MIN_ANGLE_DEG, CREASE_MIN_ANGLE_DEG),
        (
            CREASE_FOLD_DEG,
            LAST_CREASE_MIN_ANGLE_DEG,
            LAST_CREASE_MIN_ANGLE_DEG,
        ),
    ];
    let tried = match covering {
        Covering::Refused => 2,
        Covering::Allowed => 3,
    };
    // Without the covering guard, a loop with no free point near it may then fold across a
    // ridge: the fillers after this one have no point to take in there. A loop with free
    // points near it leaves them to those fillers first and folds only as its last try.
    triangulate_loop_under(b, lp, covering, &attempts[..tried])
        || (covering == Covering::Allowed
            && free_neighbours(b, lp).is_empty()
            && fold_across_a_ridge(b, lp))
}

/// The last try on a loop, in the sweeps without the covering guard: its whole-loop
/// triangulation may fold by up to `RIDGE_FOLD_DEG` against the mesh around it and within
/// itself, with no triangle under `LAST_CREASE_MIN_ANGLE_DEG`; the intersection and stacking
/// guards still refuse a fill that lies over the mesh. Raw bunny scans 1414 → 1237 loops and
/// 2356 → 2348 unused points, the triangles added there as near the bunny's truth as the
/// others (median 0.08% of the diagonal); Beethoven 9 → 7 loops; the other shared clouds
/// unchanged. Let fold over free points too (first, in place of the fillers that take such
/// points in), the raw scans kept 960 loops but 2378 unused points.
fn fold_across_a_ridge(b: &mut Builder, lp: &[u32]) -> bool {
    let attempt = (
        RIDGE_FOLD_DEG,
        LAST_CREASE_MIN_ANGLE_DEG,
        LAST_CREASE_MIN_ANGLE_DEG,
    );
    triangulate_loop_under(b, lp, Covering::Allowed, &[attempt])
}

/// `triangulate_loop_with` on the builder's scratch tables.
fn triangulate_loop_under(
    b: &mut Builder,
    lp: &[u32],
    covering: Covering,
    attempts: &[(f32, f32, f32)],
) -> bool {
    let mut scratch = std::mem::take(&mut b.fill_scratch);
    let closed = triangulate_loop_with(b, lp, covering, attempts, &mut scratch);
    b.fill_scratch = scratch;
    closed
}

/// The first of `attempts` (fold searched under, smallest angle kept, smallest angle from
/// which the validation folds as far as the crease pass) whose best fill is valid, added.
/// Each is validated folding as far as it was searched, or as the crease pass if shaped so.
fn triangulate_loop_with(
    b: &mut Builder,
    lp: &[u32],
    covering: Covering,
    attempts: &[(f32, f32, f32)],
    scratch: &mut crate::loop_triangulation::FillScratch,
) -> bool {
    let n = lp.len();
    if n < 4 {
        return false;
    }
    let p: Vec<glam::Vec3> = lp.iter().map(|&v| b.pos[v as usize]).collect();
    let max_edge = max_diagonal(b, lp);
    let reach = hole_reach(lp);
    let across: Vec<Option<glam::Vec3>> = (0..n)
        .map(|i| {
            let (u, v) = (lp[i], lp[(i + 1) % n]);
            (b.mesh.next[u as usize] == v)
                .then(|| b.mesh.normals[b.mesh.front_tri[u as usize] as usize])
        })
        .collect();
    for &(fold_deg, min_angle_deg, shaped_at) in attempts {
        let bounds = FillBounds {
            across: &across,
            cos_fold: fold_deg.to_radians().cos(),
            min_angle: min_angle_deg.to_radians(),
        };
        let edge_ok = |i: usize, j: usize| {
            p[i].distance(p[j]) <= max_edge
                && (reach.is_infinite() || b.within_reach_by(lp[i], lp[j], reach))
                && !b.mesh.edge_exists(lp[i], lp[j])
        };
        let Some(fill) = best_triangulation_with(&p, &bounds, edge_ok, scratch) else {
            continue;
        };
        let patch: Vec<[u32; 3]> = fill.triangles.iter().map(|t| t.map(|i| lp[i])).collect();
        let limits = hole_limits(covering, lp)
            .crease_folds_if_at_least(fill.smallest_angle, shaped_at)
            .folding_up_to(fold_deg);
        if b.patch_is_valid(&patch, limits) {
            b.add_patch(&patch);
            return true;
        }
    }
    false
}

/// A hole the front closed around a point it could not use (too close to an edge for rule 2)
/// is filled by the fan from that point, which puts the point in the mesh.
fn fill_around_a_point(b: &mut Builder, lp: &[u32], free: &[u32], covering: Covering) -> bool {
    let centre = lp.iter().fold(Vec3::ZERO, |s, &v| s + b.pos[v as usize]) / lp.len() as f32;
    let mut inner: Vec<(f32, u32)> = free
        .iter()
        .map(|&x| (b.pos[x as usize].distance_squared(centre), x))
        .collect();
    inner.sort_unstable_by(|p, q| p.0.total_cmp(&q.0).then(p.1.cmp(&q.1)));
    let limits = hole_limits(covering, lp);
    for &(_, x) in inner.iter().take(3) {
        let fan: Vec<[u32; 3]> = (0..lp.len())
            .map(|i| [lp[i], lp[(i + 1) % lp.len()], x])
            .collect();
        let shaped = limits.crease_folds_if_shaped(smallest_angle(&fan, b.pos));
        if b.patch_is_valid(&fan, shaped) {
            b.add_patch(&fan);
            return true;
        }
    }
    false
}

/// The limits of a hole's triangles. Under the covering guard, each corner at a loop vertex
/// must lie in that vertex's free sector, as in the growth. The loops still open after those
/// sweeps are most often crumpled spots (overlapping scans, noise above the spacing), where the
/// sectors mislead: they are measured around the vertex's mean normal, which a crumpled fan
/// tilts, so that a well-shaped fill within the crease folds falls outside them (on a six-scan
/// misregistered sphere, the sectors alone refused the best fill of ~1 loop in 10). There the
/// sectors give way to the stacking guard, which catches what they are for, a triangle lying
/// over or under a fan it does not share an edge with, and the fill keeps the layer split's
/// pairs apart, which the bunny's fold-back base no longer needs by then. Raw bunny scans 3251
/// → 2588 loops (CGAL's advancing front 3309), 3520 → 3382 unused points; the multi-scan
/// sphere 1745 → 1316 (CGAL 1481); Beethoven 14 → 12, oni 6 → 5; the true holes of the bunny
/// and the half sphere stay open.
fn hole_limits(covering: Covering, lp: &[u32]) -> PatchLimits {
    let guarded = covering == Covering::Refused;
    PatchLimits {
        cos_fold: MAX_HOLE_FOLD_DEG.to_radians().cos(),
        max_secondary_angle: std::f32::consts::PI,
        guard_front_points: false,
        guard_points: guarded,
        wide_guard: true,
        guard_stacking: !guarded,
        keep_layers_apart: !guarded,
        edge_reach: hole_reach(lp),
        corners_in_sectors: guarded,
    }
}

/// How far the new edges of a fill of loop `lp` may reach, in k-nearest radii.
fn hole_reach(lp: &[u32]) -> f32 {
    if lp.len() <= ANY_REACH_LOOP_EDGES {
        f32::INFINITY
    } else {
        HOLE_EDGE_REACH
    }
}

/// Clips the loop's ears, best-shaped first; with `trial`, adds them on trial (see
/// `Builder::add_trial_patch`), for the caller to confirm or take back.
fn close_loop(b: &mut Builder, mut lp: Vec<u32>, trial: bool, covering: Covering) -> bool {
    let add = |b: &mut Builder, t: [u32; 3]| {
        if trial {
            b.add_trial_patch(&[t]);
        } else {
            b.add_patch(&[t]);
        }
    };
    let limits = hole_limits(covering, &lp);
    let max_angle = MAX_HOLE_ANGLE_DEG.to_radians();
    let max_edge = max_diagonal(b, &lp);
    while lp.len() >= 3 {
        if lp.len() == 3 {
            // A 3-edge loop has only this triangle to close it: it may lie over a point the
            // front left out (reported unused) rather than leave a hole, and it may fold
            // against its neighbours as far as the crease pass lets the growth fold, if it is
            // as well shaped as the crease pass asks (a hole at a sharp edge of a coarse scan).
            let t = [lp[0], lp[1], lp[2]];
            let p = t.map(|v| b.pos[v as usize]);
            let smallest = min_max_angle(p[0], p[1], p[2]).0;
            let limits = PatchLimits {
                guard_points: false,
                ..limits.crease_folds_if_shaped(smallest)
            };
            return b.patch_is_valid(&[t], limits) && {
                add(b, t);
                true
            };
        }
        let len = lp.len();
        let mut ears: Vec<(f32, usize)> = (0..len)
            .filter_map(|i| {
                let t = [lp[(i + len - 1) % len], lp[i], lp[(i + 1) % len]];
                let p = t.map(|v| b.pos[v as usize]);
                let (lo, hi) = min_max_angle(p[0], p[1], p[2]);
                (hi <= max_angle && p[0].distance(p[2]) <= max_edge).then_some((lo, i))
            })
            .collect();
        ears.sort_unstable_by(|x, y| y.0.total_cmp(&x.0).then(x.1.cmp(&y.1)));
        let mut clipped = false;
        for &(_, i) in &ears {
            let t = [lp[(i + len - 1) % len], lp[i], lp[(i + 1) % len]];
            if b.patch_is_valid(&[t], limits) {
                add(b, t);
                lp.remove(i);
                clipped = true;
                break;
            }
        }
        if !clipped {
            return false;
        }
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::front::{TinyCloud, canonical_triangles};
    use glam::Vec3;
    use std::ops::ControlFlow;

    /// Three faces of a regular tetrahedron leave the fourth as a 3-edge loop whose only
    /// triangle folds 109.5° against each neighbour: beyond the hole fillers' 80°, within the
    /// crease pass's 135°, and equilateral. It closes, and the surface with it.
    #[test]
    fn a_three_edge_loop_closes_across_a_crease() {
        let pos = [
            Vec3::new(1.0, 1.0, 1.0),
            Vec3::new(1.0, -1.0, -1.0),
            Vec3::new(-1.0, 1.0, -1.0),
            Vec3::new(-1.0, -1.0, 1.0),
        ];
        let cloud = TinyCloud::new(&pos);
        let mut b = cloud.builder();
        // Outward faces (0, 3, 1), (0, 2, 3), (1, 3, 2); (0, 1, 2) is the hole.
        let mut cb = |_: Stage, _: f32| ControlFlow::Continue(());
        let mut rep = Reporter::new(&mut cb);
        b.insert_grown(&[[0, 3, 1], [0, 2, 3], [1, 3, 2]], &mut rep, 0.0)
            .unwrap();
        assert_eq!(front_loops(&b), vec![vec![0, 1, 2]]);
        assert_eq!(
            close_holes(
                &mut b,
                24,
                &mut rep,
                &mut FailedLoops::new(),
                false,
                Covering::Refused
            )
            .unwrap(),
            1
        );
        assert!(front_loops(&b).is_empty());
        assert_eq!(
            canonical_triangles(&b.mesh),
            vec![[0, 1, 2], [0, 2, 3], [0, 3, 1], [1, 3, 2]]
        );
    }

    /// A flat 3-edge loop A B C, twice the spacing across, around three free points each lying
    /// against one of its edges (the growth cannot take them: too close to the edge for the
    /// distance rule). Its only triangle would lie over them; instead they are meshed first.
    #[test]
    fn a_three_edge_loop_takes_in_the_points_it_encloses() {
        let h = 3f32.sqrt();
        let xy = |x: f32, y: f32| Vec3::new(x, y, 0.0);
        let pos = [
            xy(0.0, 0.0),           // 0 A
            xy(2.0, 0.0),           // 1 B
            xy(1.0, h),             // 2 C
            xy(1.0, -h),            // 3 D, below AB
            xy(3.0, h),             // 4 E, beyond BC
            xy(-1.0, h),            // 5 F, beyond CA
            xy(-1.0, -h / 3.0),     // 6 beyond A
            xy(3.0, -h / 3.0),      // 7 beyond B
            xy(1.0, 5.0 * h / 3.0), // 8 beyond C
            xy(1.0, 0.06),          // 9 against AB
            xy(1.45, h / 2.0),      // 10 against BC
            xy(0.55, h / 2.0),      // 11 against CA
        ];
        let cloud = TinyCloud::new(&pos);
        let mut b = cloud.builder();
        let ring = [
            [1, 0, 3],
            [0, 6, 3],
            [0, 5, 6],
            [0, 2, 5],
            [2, 1, 4],
            [1, 7, 4],
            [1, 3, 7],
            [2, 8, 5],
            [2, 4, 8],
        ];
        let mut cb = |_: Stage, _: f32| ControlFlow::Continue(());
        let mut rep = Reporter::new(&mut cb);
        b.insert_grown(&ring, &mut rep, 0.0).unwrap();
        assert!(fill(&mut b, &[0, 1, 2], Covering::Refused));
        for p in [9, 10, 11] {
            assert!(b.mesh.in_mesh(p), "point {p} left out");
        }
        // The ring's outer boundary is all that is open.
        assert_eq!(front_loops(&b).len(), 1);
        assert!(!front_loops(&b)[0].contains(&0));
    }

    /// A bicone over a hexagon (its apices `height` above and below the centre) with the two
    /// faces on one equator edge taken out: a 4-edge loop round the ridge, the apices and that
    /// edge's ends.
    fn bicone_with_a_ridge_hole(height: f32) -> (TinyCloud, Vec<[u32; 3]>) {
        let mut pos: Vec<Vec3> = (0..6)
            .map(|i| {
                let a = i as f32 * std::f32::consts::TAU / 6.0;
                Vec3::new(a.cos(), a.sin(), 0.0)
            })
            .collect();
        pos.push(Vec3::new(0.0, 0.0, height)); // 6, top
        pos.push(Vec3::new(0.0, 0.0, -height)); // 7, bottom
        let faces: Vec<[u32; 3]> = (0..6u32)
            .flat_map(|i| [[i, (i + 1) % 6, 6], [(i + 1) % 6, i, 7]])
            .collect();
        (TinyCloud::new(&pos), faces)
    }

    /// The bicone's equator is a ridge: 0.2 high over a unit hexagon, its faces fold by 154°
    /// there, beyond the crease pass's 135°, so no filler closes the loop round it, but the
    /// last try folds across it and gives the bicone back; 0.08 high (170°, two sheets all
    /// but face to face) it stays open.
    #[test]
    fn a_loop_round_a_sharp_ridge_closes_across_it_and_one_between_sheets_does_not() {
        let mut cb = |_: Stage, _: f32| ControlFlow::Continue(());
        let mut rep = Reporter::new(&mut cb);
        for (height, closes) in [(0.2, true), (0.08, false)] {
            let (cloud, faces) = bicone_with_a_ridge_hole(height);
            let mut b = cloud.builder();
            b.insert_grown(&faces[2..], &mut rep, 0.0).unwrap();
            let loops = front_loops(&b);
            assert_eq!(loops.len(), 1);
            let lp = loops[0].clone();
            assert_eq!(lp.len(), 4);
            assert!(!triangulate_loop(&mut b, &lp, Covering::Refused));
            assert_eq!(fold_across_a_ridge(&mut b, &lp), closes, "height {height}");
            if closes {
                assert!(front_loops(&b).is_empty());
                let mut whole = cloud.builder();
                whole.insert_grown(&faces, &mut rep, 0.0).unwrap();
                assert_eq!(
                    canonical_triangles(&b.mesh),
                    canonical_triangles(&whole.mesh)
                );
            } else {
                assert_eq!(front_loops(&b), vec![lp]);
            }
        }
    }

    /// The unit grid of `the_loop_filler_closes_over_a_free_point_only_when_allowed` without
    /// the free point, and rows of the 4 nearest points: the square hole's diagonals (√2) reach
    /// beyond 1.25 k-nearest radii (1), as the empty spots of a random sampling do, yet a
    /// quadrilateral's edges bound it: it closes.
    #[test]
    fn a_quadrilateral_hole_closes_beyond_the_fillers_reach() {
        let pos: Vec<Vec3> = (0..16)
            .map(|i| Vec3::new((i % 4) as f32, (i / 4) as f32, 0.0))
            .collect();
        let cloud = TinyCloud::with_k(&pos, 4);
        let mut b = cloud.builder();
        let mut cb = |_: Stage, _: f32| ControlFlow::Continue(());
        let mut rep = Reporter::new(&mut cb);
        b.insert_grown(&grid_without_its_centre(), &mut rep, 0.0)
            .unwrap();
        let square = [5, 6, 10, 9];
        assert!(!b.within_reach_by(5, 10, HOLE_EDGE_REACH));
        assert!(front_loops(&b).contains(&square.to_vec()));
        assert!(triangulate_loop(&mut b, &square, Covering::Refused));
        assert!(!front_loops(&b).iter().any(|lp| lp.contains(&5)));
        assert_eq!(canonical_triangles(&b.mesh).len(), 18);
    }

    /// The triangles of a 3 × 3 grid of unit squares (points `y * 4 + x`) but its centre square.
    fn grid_without_its_centre() -> Vec<[u32; 3]> {
        grid_without_square(3, (1, 1))
    }

    /// The triangles of a `side` × `side` grid of unit squares (points `y * (side + 1) + x`)
    /// but the square whose lower corner is `open`.
    fn grid_without_square(side: u32, open: (u32, u32)) -> Vec<[u32; 3]> {
        let row = side + 1;
        let mut grid = Vec::new();
        for (x, y) in (0..side).flat_map(|y| (0..side).map(move |x| (x, y))) {
            if (x, y) != open {
                let a = y * row + x;
                grid.push([a, a + 1, a + row + 1]);
                grid.push([a, a + row + 1, a + row]);
            }
        }
        grid
    }

    /// A unit square hole in a 3 × 3 grid over a free point a little below its centre (a
    /// point of a second scan layer): either triangulation of the square lies over it, so under
    /// the covering guard the whole-loop filler refuses both; allowed to cover free points, it
    /// closes the square, and the point stays free.
    #[test]
    fn the_loop_filler_closes_over_a_free_point_only_when_allowed() {
        let mut pos: Vec<Vec3> = (0..16)
            .map(|i| Vec3::new((i % 4) as f32, (i / 4) as f32, 0.0))
            .collect();
        pos.push(Vec3::new(1.5, 1.5, -0.05)); // 16
        let cloud = TinyCloud::new(&pos);
        let mut b = cloud.builder();
        let mut cb = |_: Stage, _: f32| ControlFlow::Continue(());
        let mut rep = Reporter::new(&mut cb);
        b.insert_grown(&grid_without_its_centre(), &mut rep, 0.0)
            .unwrap();
        let square = [5, 6, 10, 9];
        assert!(front_loops(&b).contains(&square.to_vec()));
        assert!(!triangulate_loop(&mut b, &square, Covering::Refused));
        assert_eq!(canonical_triangles(&b.mesh).len(), 16);
        assert!(triangulate_loop(&mut b, &square, Covering::Allowed));
        assert!(!front_loops(&b).iter().any(|lp| lp.contains(&5)));
        assert!(!b.mesh.in_mesh(16));
        assert_eq!(canonical_triangles(&b.mesh).len(), 18);
    }
    /// An 8 x 8 unit grid with its square at (2, 2) open and the point at (3, 3) pushed out
    /// over the square at (5, 4), the way a stray sample of a scan crumples the surface: three
    /// of its four triangles turn face down over their neighbours, one of them along the hole,
    /// so no fill of the hole alone can lie flat. The hole takes the fold out with it and closes;
    /// the stray point goes into the square it lies over, and every triangle faces up.
    #[test]
    fn a_hole_held_open_by_a_fold_closes_once_the_fold_is_out() {
        let mut pos: Vec<Vec3> = (0..64)
            .map(|i| Vec3::new((i % 8) as f32, (i / 8) as f32, 0.0))
            .collect();
        pos[27] = Vec3::new(5.5, 4.3, 0.05);
        let cloud = TinyCloud::new(&pos);
        let mut b = cloud.builder();
        let grid = grid_without_square(7, (2, 2));
        let face_down = |b: &Builder| {
            canonical_triangles(&b.mesh)
                .iter()
                .filter(|t| {
                    let p = t.map(|v| pos[v as usize]);
                    (p[1] - p[0]).cross(p[2] - p[0]).z < 0.0
                })
                .count()
        };
        let mut cb = |_: Stage, _: f32| ControlFlow::Continue(());
        let mut rep = Reporter::new(&mut cb);
        b.insert_grown(&grid, &mut rep, 0.0).unwrap();
        assert_eq!(face_down(&b), 3);
        let hole = vec![18, 19, 27, 26];
        assert!(front_loops(&b).contains(&hole));
        assert!(!triangulate_loop(&mut b, &hole, Covering::Refused));
        // The wider loop has more than 4 edges: nothing changes.
        let before = canonical_triangles(&b.mesh);
        assert!(!unfold_and_fill(&mut b, &hole, 4, Covering::Refused));
        assert_eq!(canonical_triangles(&b.mesh), before);
        assert!(front_loops(&b).contains(&hole));
        assert!(unfold_and_fill(&mut b, &hole, 24, Covering::Refused));
        assert_eq!(front_loops(&b).len(), 1, "only the grid's rim stays open");
        assert!(b.mesh.in_mesh(27), "the stray point left out");
        assert_eq!(face_down(&b), 0);
    }
}
