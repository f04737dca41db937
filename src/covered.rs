//! Points the finished mesh passes over, put into it.
//!
//! The growth's covering guard refuses a triangle that would lie over a free point, but only
//! within a prism half the triangle's longest edge deep. Across a sharp crease or a corner the
//! front can still take chords under a point that stands higher than that: triangles with
//! vertices on a cube's three faces leave the corner above them, unused, and the mesh bevels
//! the corner off; triangles across a 90° edge do the same to a point on the edge. A hole
//! closed by its only triangle can also lie over a point the front left in it.
//!
//! Once the holes are closed, each such point is put in the mesh as Bowyer and Watson insert
//! a point: the triangles it stands over (it projects into them, no higher above their plane
//! than their longest edge), connected across edges to the nearest of them, make a cavity —
//! with the triangle across an edge the point projects next to, where one triangle alone would
//! leave a sliver — and the fan from the point to the cavity's rim replaces them (for a point
//! just over one triangle: one triangle → three; over an edge: two → four; over a bevel: the
//! bevel → the corner). The fan passes the growth's checks but the free sectors (topology,
//! folds, exact intersections; see `fan_limits`); it may fold across a ridge of 20°
//! (`rules::RIDGE_FOLD_DEG`), whatever its triangles' shape. The cavity
//! must be a disk that frees no vertex, and only points whose neighbour list holds every
//! corner of it are taken, so no edge joins two layers the layer split separated.
//!
//! The cavity is replaced by the fan in one step (`Builder::replace_if_clear`): one that reaches
//! the mesh's boundary in the middle of a vertex's fan (a point next to a hole of a raw scan,
//! over a triangle whose corner is on the hole's rim) cannot be taken out one triangle at a
//! time, since the vertex's fan would split in two on the way, which the front cannot hold,
//! though the point's fan joins it again (raw bunny scans: 3428 → 2698 points left out, 99.05%
//! → 99.26% used, when such cavities were first let in).
//!
//! A point just outside a boundary edge (too near it for the growth's rule 2) projects just
//! outside that edge's triangle; the fan skips the boundary rim edges the point stands beyond,
//! so the triangle splits in two and the boundary runs through the point (raw bunny scans:
//! 2698 → 2499 points left out).
//!
//! Where the fan over that cavity folds more than it may (against the triangles around it or
//! within itself), the cavity takes in, one at a time, the triangle across its rim that makes
//! the fan fold least, while that helps: a corner the growth bevelled with a few triangles
//! projects into one or two of them, and the fan over those folds back against the rest; over
//! the whole bevel it is the corner. A point that projects into no triangle, only just outside
//! one (a bevelled corner over a bevel's vertex), starts from that one.

use crate::Error;
use crate::front::{Builder, PatchLimits};
use crate::geometry::triangle_normal;
use crate::mesh::has_half_edge;
use crate::progress::{Reporter, Stage};
use glam::Vec3;

/// A point whose projection has a barycentric coordinate under this share lies next to the
/// edge opposite that corner: the triangle across that edge joins the cavity.
const EDGE_SHARE: f32 = 0.15;
/// How far outside a triangle (barycentric units) a point may project and still stand over
/// it: a point on a crease projects onto the chord across it at or just past the chord's edge
/// (rounding alone puts it on either side of an exact grid's edge).
const INSIDE_SLACK: f32 = 0.05;
/// For a point that stands over no triangle within `INSIDE_SLACK`, the one nearest its plane
/// within this: a corner the growth bevelled projects onto the bevel near one of its
/// vertices, just outside every triangle there (the cavity then widens across the folds).
const NEAR_SLACK: f32 = 0.2;
/// Most triangles a cavity may have (a bevel over a corner has a handful).
const MAX_CAVITY: usize = 8;

/// A triangle a free point stands over, and the point's barycentric coordinates in it.
struct Over {
    tri: u32,
    bary: [f32; 3],
}

/// Puts the free points the mesh passes over into it (see the module); returns how many.
pub(crate) fn insert_covered_points(b: &mut Builder, rep: &mut Reporter) -> Result<usize, Error> {
    let mut inserted = 0;
    for p in 0..b.pos.len() as u32 {
        if p % 4096 == 0 {
            rep.tick(Stage::Holes, 0.9)?;
        }
        if !b.alive[p as usize] || b.mesh.in_mesh(p) {
            continue;
        }
        if insert_covered_point(b, p) {
            inserted += 1;
        }
    }
    Ok(inserted)
}

/// Puts free point `p` into the mesh if it stands over it (see the module); returns whether
/// it did.
pub(crate) fn insert_covered_point(b: &mut Builder, p: u32) -> bool {
    let mut over = standing_over(b, p, INSIDE_SLACK);
    if over.is_empty() {
        over = standing_over(b, p, NEAR_SLACK);
        over.truncate(1);
    }
    if over.is_empty() {
        return false;
    }
    let Some(mut cavity) = cavity(b, p, &over) else {
        return false;
    };
    widen_across_folds(b, p, &mut cavity);
    fill_cavity_from(b, p, &cavity)
}

/// The triangles free point `p` stands over, nearest plane first, among those whose corners
/// are all neighbours of `p`: it projects into them, within their longest edge of their plane
/// (twice the covering guard's depth: the points that guard missed stand higher).
fn standing_over(b: &Builder, p: u32, slack: f32) -> Vec<Over> {
    let row = b.nbrs.of(p);
    let x = b.pos[p as usize];
    let mut found: Vec<(f32, Over)> = Vec::new();
    for &w in row {
        for t in b.mesh.triangles_at(w) {
            let tri = b.mesh.tris[t as usize];
            // Each triangle once: from its first corner found in the row.
            if tri.iter().find(|v| row.contains(v)) != Some(&w)
                || !tri.iter().all(|v| row.contains(v))
            {
                continue;
            }
            let corners = tri.map(|v| b.pos[v as usize]);
            let Some((normal, height)) = within_reach_of_plane(x, corners) else {
                continue;
            };
            if let Some(bary) = barycentric(x, corners, normal, slack) {
                found.push((height, Over { tri: t, bary }));
            }
        }
    }
    found.sort_unstable_by(|x, y| x.0.total_cmp(&y.0).then(x.1.tri.cmp(&y.1.tri)));
    found.into_iter().map(|(_, over)| over).collect()
}

/// Barycentric coordinates of `x` projected on the plane of `t` (unit `normal`), if inside
/// or within `slack` of it.
fn barycentric(x: Vec3, t: [Vec3; 3], normal: Vec3, slack: f32) -> Option<[f32; 3]> {
    let area = |p: Vec3, q: Vec3, r: Vec3| (q - p).cross(r - p).dot(normal);
    let whole = area(t[0], t[1], t[2]);
    if whole <= 0.0 {
        return None;
    }
    let bary = [
        area(x, t[1], t[2]) / whole,
        area(t[0], x, t[2]) / whole,
        area(t[0], t[1], x) / whole,
    ];
    bary.iter().all(|&w| w >= -slack).then_some(bary)
}

/// The cavity of `p` (see the module): grown across edges from the nearest triangle it stands
/// over, through the others it stands over and across the edges it projects next to. None when
/// it is too large, is not a disk, or holds a vertex the fan could not keep (one inside it, or
/// one outside the neighbour list of `p`).
fn cavity(b: &Builder, p: u32, over: &[Over]) -> Option<Vec<u32>> {
    let mut cavity = vec![over[0].tri];
    let mut i = 0;
    while i < cavity.len() {
        let t = cavity[i];
        let tri = b.mesh.tris[t as usize];
        let bary = over.iter().find(|o| o.tri == t).map(|o| o.bary);
        for k in 0..3 {
            let (x, y) = (tri[k], tri[(k + 1) % 3]);
            let Some(across) = b.mesh.triangle_holding(y, x) else {
                continue;
            };
            if cavity.contains(&across) {
                continue;
            }
            // The edge x → y is opposite corner k + 2; a point next to two edges is next to
            // their corner, where the triangles it stands over are the cavity already.
            let beside = bary.is_some_and(|w| {
                w[(k + 2) % 3] < EDGE_SHARE && w.iter().filter(|&&s| s < EDGE_SHARE).count() == 1
            });
            if beside || over.iter().any(|o| o.tri == across) {
                cavity.push(across);
                if cavity.len() > MAX_CAVITY {
                    return None;
                }
            }
        }
        i += 1;
    }
    keeps_a_disk(b, p, &cavity).then_some(cavity)
}

/// Whether the cavity is a disk (V − E + F = 1, E counted from the half-edges, interior ones
/// twice) whose every corner is on its rim and a neighbour of `p`: the fan keeps them all.
fn keeps_a_disk(b: &Builder, p: u32, cavity: &[u32]) -> bool {
    let row = b.nbrs.of(p);
    let tris: Vec<[u32; 3]> = cavity.iter().map(|&t| b.mesh.tris[t as usize]).collect();
    let mut corners: Vec<u32> = tris.iter().flatten().copied().collect();
    corners.sort_unstable();
    corners.dedup();
    let rim = rim_edges(&tris);
    let edges = (3 * tris.len() + rim.len()) / 2;
    let disk = corners.len() + tris.len() == edges + 1;
    disk && corners
        .iter()
        .all(|&v| row.contains(&v) && rim.iter().any(|&(x, _)| x == v))
}

/// Takes into the cavity, one at a time, a triangle across its rim whose plane `p` is near,
/// while the fan from `p` folds more than it may (against the mesh around or within itself)
/// and the triangle taken makes it fold less. At a corner the growth bevelled, `p` projects
/// onto the bevel's outer triangles just past their corners, so the cavity found from where
/// it projects inside is part of the bevel, and the fan over it folds back against the rest;
/// over the whole bevel, the fan is the corner.
fn widen_across_folds(b: &Builder, p: u32, cavity: &mut Vec<u32>) {
    let mut margin = fold_margin(b, p, cavity);
    while margin < 0.0 && cavity.len() < MAX_CAVITY {
        let old: Vec<[u32; 3]> = cavity.iter().map(|&t| b.mesh.tris[t as usize]).collect();
        let mut best: Option<(f32, u32)> = None;
        for (x, y) in rim_edges(&old) {
            let Some(across) = b.mesh.triangle_holding(y, x) else {
                continue;
            };
            // Where `p` projects is for the folds to judge: a bevel's far triangles lie beside
            // the corner's projection.
            let corners = b.mesh.tris[across as usize].map(|v| b.pos[v as usize]);
            if within_reach_of_plane(b.pos[p as usize], corners).is_none() {
                continue;
            }
            cavity.push(across);
            if keeps_a_disk(b, p, cavity) {
                let m = fold_margin(b, p, cavity);
                if best.is_none_or(|(bm, bt)| m > bm || (m == bm && across < bt)) {
                    best = Some((m, across));
                }
            }
            cavity.pop();
        }
        match best {
            Some((m, across)) if m > margin => {
                cavity.push(across);
                margin = m;
            }
            _ => return,
        }
    }
}

/// The unit normal of the triangle `t` and the height of `x` over its plane, when `x` is no
/// higher than the triangle's longest edge (and the triangle not degenerate).
fn within_reach_of_plane(x: Vec3, t: [Vec3; 3]) -> Option<(Vec3, f32)> {
    let [a, c, d] = t;
    let normal = triangle_normal(a, c, d);
    let height = (x - a).dot(normal).abs();
    let longest = a.distance(c).max(c.distance(d)).max(d.distance(a));
    (normal != Vec3::ZERO && height <= longest).then_some((normal, height))
}

/// How far (in cosine) the fan from `p` over the cavity stays within the fold it may make:
/// its sharpest fold against the triangles across the rim or between its own triangles,
/// against the limit; negative when it folds too far.
fn fold_margin(b: &Builder, p: u32, cavity: &[u32]) -> f32 {
    let old: Vec<[u32; 3]> = cavity.iter().map(|&t| b.mesh.tris[t as usize]).collect();
    let fan = fan_over(b, &old, p);
    let normals: Vec<Vec3> = fan.iter().map(|&t| normal_of(b, t)).collect();
    let mut worst = 1.0f32;
    for (i, t) in fan.iter().enumerate() {
        if let Some(across) = b.mesh.triangle_holding(t[1], t[0]) {
            worst = worst.min(normals[i].dot(b.mesh.normals[across as usize]));
        }
        // The fan triangle after this one around `p` starts where this one ends.
        if let Some(j) = fan.iter().position(|s| s[0] == t[1]) {
            worst = worst.min(normals[i].dot(normals[j]));
        }
    }
    worst - fan_limits(b).cos_fold
}

/// The fan from `p` to the rim of the triangles `old`, but over a rim edge on the mesh's
/// boundary that `p` stands beyond: there the fan's triangle would lie folded back over the
/// cavity's, and the boundary runs through `p` instead. So a point just outside a boundary
/// edge, too near it for any move of the growth (rule 2), splits that edge's triangle in two.
fn fan_over(b: &Builder, old: &[[u32; 3]], p: u32) -> Vec<[u32; 3]> {
    rim_edges(old)
        .into_iter()
        .filter(|&(x, y)| {
            let on_boundary = b.mesh.triangle_holding(y, x).is_none();
            let beyond = || {
                old.iter()
                    .find(|t| has_half_edge(t, x, y))
                    .is_some_and(|&t| normal_of(b, [x, y, p]).dot(normal_of(b, t)) < 0.0)
            };
            !(on_boundary && beyond())
        })
        .map(|(x, y)| [x, y, p])
        .collect()
}

/// The checks a fan passes: folds up to a ridge's, whatever the fan's triangles' shape; no
/// point guard (the fan covers what the cavity did); every new edge joins `p` to a neighbour
/// of it (see `cavity`), within its reach. A point that a noisy or overlapping scan puts a
/// fraction of a spacing off the mesh stands steeply over it, and its fan folds 60–135°
/// against the triangles around, often with a sliver where the point stands near a rim
/// vertex. The paper's 60° kept half of the raw bunny scans' unused points out (6907 → 3513
/// when fans without a sliver could fold as far as the crease pass); slivers kept to 60° still
/// left 2499 out, 1803 without that (99.31% → 99.50% used; slivers 2.20% → 2.34%, which the
/// flips after this step work on; Hausdorff 0.98% either way; a noisy double-layer sphere
/// 99.39% → 99.63% used). Up to the crease pass's 135° only, the raw scans kept 2348 points
/// out (99.35% used): half of those points stand so steeply over the mesh, one or two
/// spacings off it in a second scan layer, that their fans fold 135–180°. To a 20° ridge
/// (160°): 1592 (99.56%), loops 1237 → 1218, slivers 2.217% → 2.226%, Hausdorff 0.98% either
/// way, the triangles added as near the bunny's truth as the others (median 0.076% of the
/// diagonal against 0.068%), the mean normal deviation from the truth's 25.9° → 26.1°;
/// Beethoven 7 → 6 loops, 2 points more used. No free-sector test at the rim: the
/// sectors are measured around the rim vertices' mean normals, which a bevel under a knife
/// edge tilts so far that a fan lying flat on the two faces falls outside them (a 60° prism
/// edge kept ~40 of its points out); the fan covers the cavity's own footprint, whose rim it
/// keeps, and its folds against the triangles across the rim and exact intersections are
/// still checked.
fn fan_limits(b: &Builder) -> PatchLimits {
    PatchLimits {
        cos_fold: b.rules.cos_max_normal,
        max_secondary_angle: std::f32::consts::PI,
        guard_front_points: false,
        guard_points: false,
        wide_guard: false,
        guard_stacking: true,
        keep_layers_apart: true,
        edge_reach: f32::INFINITY,
        corners_in_sectors: false,
    }
    .folding_up_to(crate::rules::RIDGE_FOLD_DEG)
}

/// The half-edges of `tris` whose twin is not among them: the rim of the cavity, each in the
/// orientation of its triangle.
fn rim_edges(tris: &[[u32; 3]]) -> Vec<(u32, u32)> {
    tris.iter()
        .flat_map(|t| (0..3).map(move |k| (t[k], t[(k + 1) % 3])))
        .filter(|&(x, y)| !tris.iter().any(|s| has_half_edge(s, y, x)))
        .collect()
}

/// Replaces the cavity by the fan from `p` to its rim if that fan passes the checks; returns
/// whether it did. Nothing changes when it does not. The replacement is one step: a cavity
/// that reaches the front in the middle of a vertex's fan cannot be taken out one triangle at a
/// time (that fan would split in two on the way), though the fan from `p` joins it again.
fn fill_cavity_from(b: &mut Builder, p: u32, cavity: &[u32]) -> bool {
    let old: Vec<[u32; 3]> = cavity.iter().map(|&t| b.mesh.tris[t as usize]).collect();
    let fan = fan_over(b, &old, p);
    fan_folds_within(b, p, cavity, &fan) && b.replace_if_clear(cavity, &fan, fan_limits(b))
}

/// Whether the fan from `p` over the cavity has no degenerate triangle and folds no more than
/// its limits let it (`fold_margin`), as the growth's fold checks would judge it.
fn fan_folds_within(b: &Builder, p: u32, cavity: &[u32], fan: &[[u32; 3]]) -> bool {
    let degenerate = fan.iter().any(|&t| is_needle(b, t));
    !degenerate && fold_margin(b, p, cavity) >= 0.0
}

/// Largest angle (radians: 179°) of a fan triangle. A point on a scan line lies on the cavity's
/// rim edge between its two neighbours along the line, and its fan then holds the needle of
/// those three points, whose normal rounding decides: the intersection guard let one through
/// that crossed two triangles at its tip (a crop of the raw bunny scans, stress seed 7010).
const MAX_FAN_ANGLE: f32 = 179.0 * std::f32::consts::PI / 180.0;

/// Whether triangle `t` is degenerate or a needle (see `MAX_FAN_ANGLE`).
fn is_needle(b: &Builder, t: [u32; 3]) -> bool {
    let q = t.map(|v| b.pos[v as usize]);
    normal_of(b, t) == Vec3::ZERO
        || crate::geometry::min_max_angle(q[0], q[1], q[2]).1 > MAX_FAN_ANGLE
}

/// The unit normal of triangle `t` over the builder's points (zero when degenerate).
fn normal_of(b: &Builder, t: [u32; 3]) -> Vec3 {
    let q = t.map(|v| b.pos[v as usize]);
    triangle_normal(q[0], q[1], q[2])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::front::{TinyCloud, canonical_triangles};
    use crate::mesh::Mesh;
    use crate::progress::Reporter;
    use std::ops::ControlFlow;

    /// The unit square as two triangles (0, 1, 2) and (0, 2, 3), normal +z, with a free point
    /// at `free`: how many points went in, and the triangles after.
    fn square_over(free: Vec3) -> (usize, Vec<[u32; 3]>) {
        let pos = [
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
            free,
        ];
        insert_into(&pos, &[[0, 1, 2], [0, 2, 3]], |inserted, mesh| {
            (inserted, canonical_triangles(mesh))
        })
    }

    /// The mesh `tris` over the points `pos`, each of which neighbours all the others, after the
    /// free ones are put in: what `look` sees of it, given how many went in.
    fn insert_into<R>(pos: &[Vec3], tris: &[[u32; 3]], look: impl FnOnce(usize, &Mesh) -> R) -> R {
        let cloud = TinyCloud::new(pos);
        let mut b = cloud.builder();
        let mut cb = |_: Stage, _: f32| ControlFlow::Continue(());
        let mut rep = Reporter::new(&mut cb);
        b.insert_grown(tris, &mut rep, 0.0).unwrap();
        let inserted = insert_covered_points(&mut b, &mut rep).unwrap();
        look(inserted, &b.mesh)
    }

    #[test]
    fn a_point_over_a_triangle_splits_it_in_three() {
        let (inserted, tris) = square_over(Vec3::new(0.7, 0.25, 0.05));
        assert_eq!(inserted, 1);
        assert_eq!(tris, vec![[0, 1, 4], [0, 2, 3], [0, 4, 2], [1, 2, 4]]);
    }

    #[test]
    fn a_point_on_a_rim_edge_makes_no_needle() {
        // Nearly on the rim edge 0–1 (a point of the scan line the edge joins): its fan would
        // hold the needle (0, 1, 4), 179.998° at the point. The square stays as it was.
        let (inserted, tris) = square_over(Vec3::new(0.5, 1e-5, 0.0));
        assert_eq!(inserted, 0);
        assert_eq!(tris, vec![[0, 1, 2], [0, 2, 3]]);
        // A hundredth of the edge off it (177.7° at the point), it goes in.
        let (inserted, _) = square_over(Vec3::new(0.5, 0.01, 0.0));
        assert_eq!(inserted, 1);
    }

    #[test]
    fn a_point_over_an_edge_splits_the_edge() {
        // Next to the diagonal 0–2: both triangles go, four come, and no sliver along it.
        let (inserted, tris) = square_over(Vec3::new(0.52, 0.5, 0.03));
        assert_eq!(inserted, 1);
        assert_eq!(tris, vec![[0, 1, 4], [0, 4, 3], [1, 2, 4], [2, 3, 4]]);
    }

    #[test]
    fn a_point_over_the_middle_of_a_rim_fan_goes_in() {
        // Three triangles around vertex 0 on the rim of a half disk; the point stands over the
        // middle one, which cannot be taken out alone (vertex 0's fan would split in two).
        let ring = |deg: f32| Vec3::new(deg.to_radians().cos(), deg.to_radians().sin(), 0.0);
        let pos = [
            Vec3::ZERO,
            ring(0.0),
            ring(60.0),
            ring(120.0),
            ring(180.0),
            Vec3::new(0.0, 0.58, 0.02),
        ];
        insert_into(
            &pos,
            &[[0, 1, 2], [0, 2, 3], [0, 3, 4]],
            |inserted, mesh| {
                assert_eq!(inserted, 1);
                assert_eq!(
                    canonical_triangles(mesh),
                    vec![[0, 1, 2], [0, 2, 5], [0, 3, 4], [0, 5, 3], [2, 3, 5]]
                );
                assert!(mesh.is_interior(5));
            },
        );
    }

    #[test]
    fn a_point_off_the_mesh_by_a_corner_goes_in_with_a_sliver_folded_steeply() {
        // As a noisy scan puts one: by corner 0, a tenth of the edge up. Its fan over the whole
        // square holds a 6° sliver, (0, 1, 4), standing 79° to the square: it folds past the
        // paper's 60°, within the crease pass's 135°.
        let (inserted, tris) = square_over(Vec3::new(0.05, 0.02, 0.1));
        assert_eq!(inserted, 1);
        assert_eq!(tris, vec![[0, 1, 4], [0, 4, 3], [1, 2, 4], [2, 3, 4]]);
    }

    /// A pit: a 3 × 3 grid of unit squares whose outer ring stands 4 above the centre square,
    /// so that the triangles round that square rise at 76°.
    fn pit_over(free: Vec3) -> (usize, Vec<[u32; 3]>) {
        let mut pos: Vec<Vec3> = (0..16)
            .map(|i| {
                let (x, y) = ((i % 4) as f32, (i / 4) as f32);
                let inner = (1.0..=2.0).contains(&x) && (1.0..=2.0).contains(&y);
                Vec3::new(x, y, if inner { 0.0 } else { 4.0 })
            })
            .collect();
        pos.push(free);
        let tris: Vec<[u32; 3]> = (0..9u32)
            .flat_map(|s| {
                let a = (s / 3) * 4 + s % 3;
                [[a, a + 1, a + 5], [a, a + 5, a + 4]]
            })
            .collect();
        insert_into(&pos, &tris, |inserted, mesh| {
            (inserted, canonical_triangles(mesh))
        })
    }

    #[test]
    fn a_point_standing_in_a_pit_goes_in_folded_past_the_crease_pass() {
        // One above the pit's floor, under the walls' lowest triangles too: any fan from it
        // folds past the crease pass's 135° against the walls (a fan over the floor alone:
        // 139°), and at 135° it stayed out.
        let (inserted, tris) = pit_over(Vec3::new(1.5, 1.5, 1.0));
        assert_eq!(inserted, 1);
        assert!(tris.iter().any(|t| t.contains(&16)), "{tris:?}");
    }

    #[test]
    fn a_point_high_above_or_beside_the_mesh_stays_out() {
        // Higher than the triangle's longest edge (√2): not under it.
        let (inserted, _) = square_over(Vec3::new(0.7, 0.25, 1.5));
        assert_eq!(inserted, 0);
        // Beside the square: it projects into no triangle.
        let (inserted, _) = square_over(Vec3::new(1.3, 0.5, 0.0));
        assert_eq!(inserted, 0);
    }

    #[test]
    fn a_point_just_outside_a_boundary_edge_splits_its_triangle() {
        // 0.05 below the edge 0–1 (a tenth of the triangle's height): the triangle (0, 1, 2)
        // becomes (1, 2, 4) and (2, 0, 4), and the boundary runs 0 → 4 → 1.
        let (inserted, tris) = square_over(Vec3::new(0.5, -0.05, 0.0));
        assert_eq!(inserted, 1);
        assert_eq!(tris, vec![[0, 2, 3], [0, 4, 2], [1, 2, 4]]);
    }
}
