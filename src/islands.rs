//! Islands the front grew wrong side out, taken out and regrown.
//!
//! At a sharp rim a front can turn over. A triangle standing sideways on an edge that runs
//! across the rim folds less than the normal rule allows against the face it leaves, yet faces
//! into the part; the next triangle, a fin along the other face, follows it within the rule,
//! and the front grows on from there over the free points of that face with its orientation
//! reversed. Where such an island meets the rest of its face, grown the right way, no triangle
//! can join them (the edge between would be traversed the same way twice), so a long loop runs
//! round the island and no filler can close it (randomly sampled cylinders, pipes and flanges
//! with 90° rims: loops of 37–128 edges, and a handle where an island hangs by two fins).
//!
//! Such a loop is told by its banks: edges whose triangles lie in one plane, side by side
//! across the gap, facing opposite ways. The two sheets of a thin part face opposite ways too,
//! but lie one over the other, not side by side; overlapping scans of one surface face the same
//! way. The island is the smaller of the two smooth regions behind the banks (it ends at its
//! fins, which turn away from it; the other bank's region is the rest of the face). It is taken
//! out, its triangles are never made again in that orientation, and its points are regrown from
//! the fronts around them.

use crate::Error;
use crate::front::Builder;
use crate::mesh::NONE;
use crate::progress::{Reporter, Stage};
use glam::Vec3;
use std::collections::{HashMap, HashSet};

/// Loops shorter than this hold no island: the gap round the smallest island of a few
/// triangles already has more edges.
const MIN_LOOP_EDGES: usize = 8;
/// Edges of a loop that must face an opposite bank before it is taken for an island's: a few
/// opposite triangles can also be a crumpled spot of a noisy scan.
const MIN_OPPOSED_EDGES: usize = 4;
/// Two bank triangles face opposite ways when their normals are within ~25° of opposite.
const COS_OPPOSED: f32 = -0.9;
/// How far each bank triangle's centroid may lie off the other's plane, in their mean edge
/// lengths: side by side in one face (a random sampling of a flat or gently curved face is
/// within a few hundredths), not one over the other as two sheets of a thin part.
const MAX_OFF_PLANE: f32 = 0.2;
/// How far apart two facing bank triangles may lie, in their mean edge lengths (the gap
/// between an island and its face is one to two spacings wide).
const MAX_GAP: f32 = 8.0;
/// The smooth region behind a bank: triangles within 60° of the bank triangle's normal,
/// reached through edges that fold less than 60°.
const COS_SMOOTH: f32 = 0.5;
/// The first bound on the floods behind the banks (see `smaller_side`).
const FIRST_LIMIT: usize = 64;
/// The island must have at most half the triangles of the region behind the other bank.
const MAX_ISLAND_SHARE: usize = 2;
/// Rounds over the loops (a loop the regrowth of an island beside it changed is passed over
/// in its round), and steps within one island's trial (a regrowth can leave an island of its
/// own where the banned triangles pushed the front to a neighbouring candidate that turns over
/// as well: the pipe of the round-part battery).
const ROUNDS: usize = 3;

/// Takes out the islands grown wrong side out and regrows their points; returns how many
/// were taken out.
pub(crate) fn turn_islands_over(b: &mut Builder, rep: &mut Reporter) -> Result<usize, Error> {
    let mut removed = 0;
    let mut kept = HashSet::new();
    for _ in 0..ROUNDS {
        let now = take_islands_out(b, rep, &mut kept)?;
        if now == 0 {
            break;
        }
        removed += now;
    }
    Ok(removed)
}

/// One round over the loops; `kept` holds the loops whose island stayed (the regrowth left
/// more open), each as `front_loops` lists it, so that a later round passes over them while
/// they are exactly the same.
fn take_islands_out(
    b: &mut Builder,
    rep: &mut Reporter,
    kept: &mut HashSet<Vec<u32>>,
) -> Result<usize, Error> {
    let mut removed = 0;
    let loops = crate::holes::front_loops(b);
    let count = loops.len();
    for (i, lp) in loops.into_iter().enumerate() {
        if i % 64 == 0 {
            rep.tick(Stage::Holes, i as f32 / count.max(1) as f32)?;
        }
        if lp.len() < MIN_LOOP_EDGES
            || lp.iter().any(|&v| !b.mesh.on_front(v))
            || kept.contains(&lp)
        {
            continue; // short, changed by the regrowth of an island beside it, or tried
        }
        let Some((bank, other)) = opposed_banks(b, &lp) else {
            continue;
        };
        let limit = (lp.len() * lp.len()).max(FIRST_LIMIT);
        let Some(island) = smaller_side(b, bank, other, limit) else {
            continue;
        };
        if regrow(b, &lp, island, limit, rep)? {
            removed += 1;
        } else {
            kept.insert(lp);
        }
    }
    Ok(removed)
}

/// Takes `island` out and regrows its points from the fronts around, and again the island the
/// regrowth leaves if it turns over once more (up to `ROUNDS` in all); keeps the result only if
/// it leaves fewer points open (on the front or out of the mesh) round loop `lp` than before,
/// cuts no piece off and leaves no island, and puts everything back otherwise.
fn regrow(
    b: &mut Builder,
    lp: &[u32],
    mut cavity: Vec<u32>,
    limit: usize,
    rep: &mut Reporter,
) -> Result<bool, Error> {
    if !crate::holes::close_cavity_fans(b, &mut cavity, 2 * limit) {
        return Ok(false);
    }
    let mut around: Vec<u32> = b.mesh.touched_by(&cavity, &[]);
    around.extend_from_slice(lp);
    around.sort_unstable();
    around.dedup();
    let open =
        |b: &Builder, v: u32| b.mesh.on_front(v) || (b.alive[v as usize] && !b.mesh.in_mesh(v));
    let before = around.iter().filter(|&&v| open(b, v)).count();
    let first = b.mesh.tris.len() as u32;
    b.mesh.start_journal();
    let mut banned: Vec<[u32; 3]> = Vec::new();
    let mut rims: Vec<u32> = Vec::new();
    let mut next = Some(cavity);
    let mut made: Vec<u32> = Vec::new();
    for _ in 0..ROUNDS {
        let Some(cavity) = next.take() else {
            break;
        };
        let touched = b.mesh.touched_by(&cavity, &[]);
        let island: Vec<[u32; 3]> = cavity.iter().map(|&t| b.mesh.tris[t as usize]).collect();
        b.ban_triangles(&island);
        banned.extend(island);
        b.mesh.unlink_triangles(&cavity);
        b.mesh.link_triangles(&[], b.pos, &touched);
        let nbrs = b.nbrs;
        let freed: Vec<u32> = touched
            .iter()
            .copied()
            .filter(|&v| !b.mesh.in_mesh(v))
            .collect();
        for &p in &freed {
            for &x in nbrs.of(p) {
                if b.mesh.on_front(x) {
                    b.enqueue(x);
                }
            }
        }
        rims.extend(touched);
        b.grow_all_passes(rep, b.pos.len())?;
        made = b.mesh.live_since(first);
        next = island_left(b, &around, &made, limit);
        if let Some(c) = &mut next
            && (c.is_empty() || !crate::holes::close_cavity_fans(b, c, 2 * limit))
        {
            break;
        }
    }
    let taken_out = b.mesh.take_journal();
    // The front the regrowth left where it reached beyond the island's rim counts too.
    let beyond = b
        .mesh
        .touched_by(&made, &[])
        .into_iter()
        .filter(|v| around.binary_search(v).is_err() && b.mesh.on_front(*v))
        .count();
    let after = around.iter().filter(|&&v| open(b, v)).count() + beyond;
    if after < before && next.is_none() && !cuts_off_a_piece(b, &rims) {
        return Ok(true);
    }
    b.mesh.undo_since(first, &taken_out, b.pos);
    b.unban_triangles(&banned);
    Ok(false)
}

/// The island a regrowth left, if a loop through the vertices of `around` or of the triangles
/// `made` has banks facing each other: the front turned over again (a neighbouring candidate
/// of the banned triangle's edge standing sideways as well).
fn island_left(b: &Builder, around: &[u32], made: &[u32], limit: usize) -> Option<Vec<u32>> {
    let mut seen: HashSet<u32> = HashSet::new();
    let corners = made.iter().flat_map(|&t| b.mesh.tris[t as usize]);
    for v in around.iter().copied().chain(corners) {
        if !b.mesh.on_front(v) || seen.contains(&v) {
            continue;
        }
        let Some(lp) = crate::holes::loop_through(b, v, usize::MAX) else {
            continue;
        };
        seen.extend(lp.iter().copied());
        if lp.len() < MIN_LOOP_EDGES {
            continue;
        }
        if let Some((bank, other)) = opposed_banks(b, &lp) {
            // One the regrowth cannot take out is left as it is, which fails the trial.
            return Some(smaller_side(b, bank, other, limit).unwrap_or_default());
        }
    }
    None
}

/// A piece this small, cut off from the mesh by taking an island out, would stay a speck of
/// its own (the raw bunny scans: one of 4 triangles).
const MAX_PIECE_TRIANGLES: usize = 64;

/// Whether a vertex of `rim` lies on a piece of mesh of fewer than `MAX_PIECE_TRIANGLES`
/// triangles: a piece that hung on the island, cut off from the mesh by its removal. A piece
/// of one or two triangles does not count: it is a speck the hole stage dissolves and regrows
/// (`holes::dissolve_specks`).
fn cuts_off_a_piece(b: &Builder, rim: &[u32]) -> bool {
    rim.iter().any(|&v| {
        if !b.mesh.in_mesh(v) {
            return false;
        }
        let mut seen: HashSet<u32> = HashSet::new();
        let mut stack = vec![v];
        let mut reached = HashSet::from([v]);
        while let Some(x) = stack.pop() {
            for t in b.mesh.triangles_at(x) {
                if !seen.insert(t) {
                    continue;
                }
                if seen.len() >= MAX_PIECE_TRIANGLES {
                    return false;
                }
                for w in b.mesh.tris[t as usize] {
                    if reached.insert(w) {
                        stack.push(w);
                    }
                }
            }
        }
        seen.len() > crate::holes::SPECK_TRIANGLES
    })
}

/// The region behind one of two banks that has at most `1 / MAX_ISLAND_SHARE` of the other's
/// triangles, if one has and it holds at most `limit`. The floods grow four times bigger at each
/// try, so that finding an island costs a few times its size, not the size of its face.
fn smaller_side(b: &Builder, bank: u32, other: u32, limit: usize) -> Option<Vec<u32>> {
    let mut cap = FIRST_LIMIT;
    loop {
        let cap_now = cap.min(limit);
        match (
            smooth_region(b, bank, cap_now),
            smooth_region(b, other, cap_now),
        ) {
            (Some(x), Some(y)) if x.len() * MAX_ISLAND_SHARE <= y.len() => return Some(x),
            (Some(x), Some(y)) if y.len() * MAX_ISLAND_SHARE <= x.len() => return Some(y),
            (Some(_), Some(_)) => return None,
            (Some(x), None) if x.len() * MAX_ISLAND_SHARE <= cap_now => return Some(x),
            (None, Some(y)) if y.len() * MAX_ISLAND_SHARE <= cap_now => return Some(y),
            _ if cap_now == limit => return None,
            _ => cap *= 4,
        }
    }
}

/// One loop edge's triangle, as the bank test reads it.
struct Bank {
    tri: u32,
    normal: Vec3,
    centroid: Vec3,
    midpoint: Vec3,
    /// In the triangle's plane, across the edge away from its apex: into the gap.
    out: Vec3,
    length: f32,
}

fn bank(b: &Builder, u: u32) -> Bank {
    let v = b.mesh.next[u as usize];
    let tri = b.mesh.front_tri[u as usize];
    let normal = b.mesh.normals[tri as usize];
    let corners = b.mesh.tris[tri as usize].map(|x| b.pos[x as usize]);
    let centroid = (corners[0] + corners[1] + corners[2]) / 3.0;
    let (pu, pv) = (b.pos[u as usize], b.pos[v as usize]);
    let midpoint = (pu + pv) / 2.0;
    let apex = b.pos[b.mesh.front_apex(u) as usize];
    let away = midpoint - apex;
    let out = (away - normal * away.dot(normal)).normalize_or_zero();
    Bank {
        tri,
        normal,
        centroid,
        midpoint,
        out,
        length: pu.distance(pv),
    }
}

/// Whether two bank triangles face each other across a gap in one face, wrong way round.
fn opposed(x: &Bank, y: &Bank) -> bool {
    let scale = 0.5 * (x.length + y.length);
    let d = y.centroid - x.centroid;
    x.normal.dot(y.normal) < COS_OPPOSED
        && d.length() <= MAX_GAP * scale
        && d.dot(x.normal).abs() <= MAX_OFF_PLANE * scale
        && d.dot(y.normal).abs() <= MAX_OFF_PLANE * scale
        && (y.midpoint - x.midpoint).dot(x.out) > 0.0
        && (x.midpoint - y.midpoint).dot(y.out) > 0.0
}

/// The triangles of two opposite banks of loop `lp`, when at least `MIN_OPPOSED_EDGES` of its
/// edges face one across the gap.
fn opposed_banks(b: &Builder, lp: &[u32]) -> Option<(u32, u32)> {
    let banks: Vec<Bank> = lp.iter().map(|&u| bank(b, u)).collect();
    // Partners are looked up in cells of the widest gap at the loop's mean edge length.
    let mean = banks.iter().map(|x| x.length).sum::<f32>() / banks.len() as f32;
    let cell = MAX_GAP * mean;
    if !(cell > 0.0 && cell.is_finite()) {
        return None;
    }
    let key = |p: Vec3| (p / cell).floor().as_ivec3();
    let mut cells: HashMap<glam::IVec3, Vec<usize>> = HashMap::new();
    for (i, x) in banks.iter().enumerate() {
        cells.entry(key(x.centroid)).or_default().push(i);
    }
    let mut first = None;
    let mut facing = 0;
    for (i, x) in banks.iter().enumerate() {
        let at = key(x.centroid);
        let partner = (0..27)
            .map(|c| at + glam::IVec3::new(c % 3 - 1, c / 3 % 3 - 1, c / 9 - 1))
            .filter_map(|k| cells.get(&k))
            .flatten()
            .find(|&&j| j != i && opposed(x, &banks[j]));
        if let Some(&j) = partner {
            facing += 1;
            first.get_or_insert((x.tri, banks[j].tri));
        }
    }
    (facing >= MIN_OPPOSED_EDGES).then_some(first?)
}

/// The triangles reached from `seed` through edges folding less than 60°, each within 60° of
/// the seed's normal; `None` when they are more than `limit`.
fn smooth_region(b: &Builder, seed: u32, limit: usize) -> Option<Vec<u32>> {
    let reference = b.mesh.normals[seed as usize];
    let mut seen: HashSet<u32> = HashSet::from([seed]);
    let mut region = vec![seed];
    let mut at = 0;
    while at < region.len() {
        let t = region[at];
        at += 1;
        let tri = b.mesh.tris[t as usize];
        let normal = b.mesh.normals[t as usize];
        for i in 0..3 {
            let (x, y) = (tri[i], tri[(i + 1) % 3]);
            let Some(s) = b.mesh.triangle_holding(y, x) else {
                continue;
            };
            let ns = b.mesh.normals[s as usize];
            if ns.dot(normal) < COS_SMOOTH || ns.dot(reference) < COS_SMOOTH || !seen.insert(s) {
                continue;
            }
            if region.len() == limit {
                return None;
            }
            region.push(s);
        }
    }
    debug_assert!(region.iter().all(|&t| b.mesh.tris[t as usize][0] != NONE));
    Some(region)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A bank triangle with edge (u, v) along y at x = `x`, its apex `reach` away in x (the
    /// side it lies on), at height `z`, facing `up` or down.
    fn bank_at(x: f32, reach: f32, z: f32, up: bool) -> Bank {
        let (u, v) = (Vec3::new(x, 0.0, z), Vec3::new(x, 1.0, z));
        let apex = Vec3::new(x + reach, 0.5, z);
        let normal = if up { Vec3::Z } else { -Vec3::Z };
        let midpoint = (u + v) / 2.0;
        Bank {
            tri: 0,
            normal,
            centroid: (u + v + apex) / 3.0,
            midpoint,
            out: (midpoint - apex).normalize(),
            length: 1.0,
        }
    }

    #[test]
    fn banks_face_each_other_only_side_by_side_in_one_plane_facing_opposite_ways() {
        // An island's bank and its face's, a spacing apart across the gap, wrong way round.
        let face = bank_at(0.0, -0.9, 0.0, true);
        let island = bank_at(1.0, 0.9, 0.0, false);
        assert!(opposed(&face, &island) && opposed(&island, &face));
        // The same banks facing one way: a gap in one sheet, a hole to fill.
        assert!(!opposed(&face, &bank_at(1.0, 0.9, 0.0, true)));
        // The other sheet of a thin part, under the rim of this one: one over the other.
        assert!(!opposed(&face, &bank_at(0.0, -0.9, -0.5, false)));
        // Its rim just beyond this one's, both reaching over the same side.
        assert!(!opposed(&face, &bank_at(0.3, -0.9, -0.05, false)));
        // Side by side but a tenth of a spacing off the plane of each other: still one face.
        assert!(opposed(&face, &bank_at(1.0, 0.9, 0.1, false)));
        // Too far apart across the gap to be the two sides of one.
        assert!(!opposed(&face, &bank_at(MAX_GAP + 1.0, 0.9, 0.0, false)));
    }
}
