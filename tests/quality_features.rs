//! Shapes that stop the paper's rules (issue 7 items 2 and 3): sharp 90° creases and corners,
//! a density that varies 1:100 across one surface, and scan rows far apart (an anisotropic
//! sampling).

mod common;

use common::{Rng, assert_clean, genus, used_share};
use glam::Vec3;
use lot::Params;

/// The surface of the cube [0, side]³ sampled on a jittered grid of spacing 1 per face; the
/// edges and corners are sampled once.
fn cube(side: usize, jitter: f32, rng: &mut Rng) -> Vec<[f32; 3]> {
    let s = side as f32;
    let mut out = Vec::new();
    for i in 0..=side {
        for j in 0..=side {
            for k in 0..=side {
                let on_face = [i, j, k].iter().any(|&c| c == 0 || c == side);
                if !on_face {
                    continue;
                }
                // Jitter only along the faces the point lies in, so it stays on the surface.
                let mut p = [i as f32, j as f32, k as f32];
                for (axis, c) in [i, j, k].into_iter().enumerate() {
                    if c != 0 && c != side {
                        p[axis] = (p[axis] + jitter * (rng.next_f32() - 0.5)).clamp(0.0, s);
                    }
                }
                out.push(p);
            }
        }
    }
    out
}

/// Distance from `p` (inside or on the cube [0, s]³) to the cube's surface.
fn to_cube_surface(p: Vec3, s: f32) -> f32 {
    let inside = p.min_element().min(s - p.max_element());
    inside.max(0.0)
}

/// The deepest triangle centroid below the cube's surface.
fn deepest_centroid(points: &[[f32; 3]], mesh: &lot::Triangulation, side: f32) -> f32 {
    mesh.triangles
        .iter()
        .map(|t| {
            let c = t
                .iter()
                .map(|&i| Vec3::from(points[i as usize]))
                .sum::<Vec3>()
                / 3.0;
            to_cube_surface(c, side)
        })
        .fold(0.0f32, f32::max)
}

/// Jittered cubes of several sizes (side in spacings, jitter seed).
const CUBES: [(usize, u64); 10] = [
    (12, 1),
    (16, 9),
    (20, 4),
    (22, 11),
    (25, 7),
    (28, 12),
    (30, 2),
    (30, 3),
    (35, 13),
    (40, 5),
];

#[test]
fn a_cube_with_sharp_edges_comes_out_closed() {
    let (mut loops, mut unused) = (0, 0);
    for (side, seed) in CUBES {
        let points = cube(side, 0.3, &mut Rng(seed));
        let mesh = lot::triangulate(&points, &Params::default()).unwrap();
        let report = assert_clean(&points, &mesh);
        let s = &mesh.summary;
        // One piece across all twelve 90° creases and eight corners (before the crease-aware
        // sector test: 3–6 pieces, one per face or two, with the creases left open).
        assert_eq!(s.components, 1, "side {side}, seed {seed}: {s:?}");
        assert_eq!(report.boundary_loops, s.boundary_loops);
        assert!(s.boundary_loops <= 1, "side {side}, seed {seed}: {s:?}");
        assert!(s.unused_points <= 2, "side {side}, seed {seed}: {s:?}");
        loops += s.boundary_loops;
        unused += s.unused_points;
    }
    // Over the ten cubes (60,000 points): one small hole and no point left out (five with the
    // free-sector test on the covered points' fans, one with the crease pass's 110°).
    // Before collinear edges were told apart by the intersection test, a 3-edge hole along a
    // cube edge stayed open on most large cubes; before the covered points' cavities grew
    // across folds, a corner or edge point a bevel passed under stayed out on most.
    assert!(loops <= 1, "{loops} boundary loops over the cubes");
    assert!(unused <= 2, "{unused} points unused over the cubes");
}

#[test]
fn no_triangle_cuts_a_cube_corner() {
    for (side, seed) in CUBES {
        let points = cube(side, 0.3, &mut Rng(seed));
        let mesh = lot::triangulate(&points, &Params::default()).unwrap();
        // A triangle across an edge has vertices on both faces, a spacing or less from the
        // edge; its centroid then sinks at most ~1/3 spacing below the surface. One that cuts a
        // corner, with a vertex on each of three faces a spacing from the corner, sinks ~2/3
        // spacing (side 20, seed 4 had one until the covered points' cavities grew across
        // folds and put the corner back).
        let deepest = deepest_centroid(&points, &mesh, side as f32);
        assert!(
            deepest < 0.5,
            "side {side}, seed {seed}: a triangle centroid {deepest} inside the cube"
        );
    }
}

/// A cube sampled on an exact grid, as a CAD exporter writes one: every face's points lie in
/// rows on straight lines, the edges' points on the cube's edges. Coplanar triangles with edges
/// on one line are apart unless those edges overlap; the mesh closes.
#[test]
fn a_cube_sampled_on_an_exact_grid_comes_out_closed() {
    for side in [10usize, 25] {
        let points = cube(side, 0.0, &mut Rng(1));
        let mesh = lot::triangulate(&points, &Params::default()).unwrap();
        assert_clean(&points, &mesh);
        let s = &mesh.summary;
        assert_eq!(s.components, 1, "side {side}: {s:?}");
        assert_eq!(s.boundary_loops, 0, "side {side}: {s:?}");
        assert!(used_share(&mesh) >= 0.995, "side {side}: {s:?}");
    }
}

/// A plane whose spacing grows geometrically from `fine` at x = 0 to 10 × `fine` (density
/// 1:100), rows of points at each spacing, jittered.
fn graded_plane(fine: f32, width: f32, rng: &mut Rng) -> Vec<[f32; 3]> {
    let mut out = Vec::new();
    let length = 40.0 * fine * 10.0;
    let mut x = 0.0f32;
    while x <= length {
        let h = fine * 10f32.powf(x / length);
        let mut y = 0.0f32;
        while y <= width {
            out.push([
                x + 0.2 * h * (rng.next_f32() - 0.5),
                y + 0.2 * h * (rng.next_f32() - 0.5),
                0.0,
            ]);
            y += h;
        }
        x += h;
    }
    out
}

#[test]
fn a_density_gradient_of_one_to_a_hundred_meshes_without_holes() {
    let points = graded_plane(0.1, 20.0, &mut Rng(8));
    let mesh = lot::triangulate(&points, &Params::default()).unwrap();
    assert_clean(&points, &mesh);
    assert_eq!(mesh.summary.components, 1, "{:?}", mesh.summary);
    assert_eq!(mesh.summary.boundary_loops, 1, "{:?}", mesh.summary);
    assert!(used_share(&mesh) >= 0.995, "used {}", used_share(&mesh));
    let a = lot::angles::angle_stats(
        &points
            .iter()
            .map(|p| p.map(f64::from))
            .collect::<Vec<[f64; 3]>>(),
        &mesh.triangles,
    );
    assert!(
        a.share_below(0) < 0.01,
        "slivers: {:.2}%",
        100.0 * a.share_below(0)
    );
}

/// A flat strip sampled in scan rows: `rows` rows `gap` apart of 300 points 0.1 apart (every
/// other row shifted by half a step), each point jittered by a fifth of the step along its row,
/// by `across` across it and 2 mm off the plane. The far ground of a terrestrial scan looks
/// so: its rings lie farther apart than their points by a factor that grows with the range.
fn scan_rows(rows: usize, gap: f32, across: f32, rng: &mut Rng) -> Vec<[f32; 3]> {
    let mut out = Vec::new();
    for j in 0..rows {
        let shift = if j % 2 == 1 { 0.05 } else { 0.0 };
        for i in 0..300 {
            out.push([
                i as f32 * 0.1 + shift + 0.02 * (rng.next_f32() - 0.5),
                j as f32 * gap + across * (rng.next_f32() - 0.5),
                0.002 * (rng.next_f32() - 0.5),
            ]);
        }
    }
    out
}

/// Rows jittered across by 40% of their step: harsher than any range scanner's.
const ROUGH_ACROSS: f32 = 0.04;
/// Rows jittered across by 4% of their step: a range scanner's range noise, millimetres
/// against a step of centimetres (the angle encoder's along-row jitter is the fifth above).
const SCANNER_ACROSS: f32 = 0.004;

#[test]
fn scan_rows_eight_times_farther_apart_than_their_points_mesh_as_one_sheet() {
    // Each triangle between two rows stands on a 0.1 edge with its apex 0.8 away: beyond the
    // relaxed pass's former six edge lengths, which left 9 islands and 4% of the points.
    let points = scan_rows(40, 0.8, ROUGH_ACROSS, &mut Rng(3));
    let mesh = lot::triangulate(&points, &Params::default()).unwrap();
    assert_clean(&points, &mesh);
    assert_eq!(mesh.summary.components, 1, "{:?}", mesh.summary);
    assert_eq!(mesh.summary.boundary_loops, 1, "{:?}", mesh.summary);
    assert!(used_share(&mesh) >= 0.99, "used {}", used_share(&mesh));
}

#[test]
fn scan_rows_ten_times_farther_apart_than_their_points_are_seeded_and_meshed() {
    // No seed exists in the paper's band (its third point within three lengths of the first
    // edge): without the stretched seeds not one triangle was made.
    let points = scan_rows(40, 1.0, ROUGH_ACROSS, &mut Rng(3));
    let mesh = lot::triangulate(&points, &Params::default()).unwrap();
    assert_clean(&points, &mesh);
    assert_eq!(mesh.summary.components, 1, "{:?}", mesh.summary);
    assert!(used_share(&mesh) >= 0.98, "used {}", used_share(&mesh));
}

#[test]
fn scan_rows_fifteen_and_thirty_times_farther_apart_than_their_points_mesh_as_one_sheet() {
    // Past about twelve steps apart, a point's 24 nearest all lie on its own row, and no move
    // joined two rows (15×: 40 triangles in 10 islands, 99% of the points unused; 30×: not one
    // triangle).
    // Such rows are rebuilt with the nearest points off their line (`scan_lines`), and the
    // long edges across are expanded to the next point along either row (`Rules::flat_end`).
    // (Rows scattered across by `ROUGH_ACROSS` still leave 9% of their points unused at 15×:
    // a scatter no range scanner has.)
    for gap in [1.5, 3.0] {
        let points = scan_rows(20, gap, SCANNER_ACROSS, &mut Rng(5));
        let mesh = lot::triangulate(&points, &Params::default()).unwrap();
        let report = assert_clean(&points, &mesh);
        assert_eq!(mesh.summary.components, 1, "gap {gap}: {:?}", mesh.summary);
        assert_eq!(
            mesh.summary.boundary_loops, 1,
            "gap {gap}: {:?}",
            mesh.summary
        );
        assert_eq!(genus(&report), 0, "gap {gap}");
        assert!(
            used_share(&mesh) >= 0.995,
            "gap {gap}: used {}",
            used_share(&mesh)
        );
    }
}

#[test]
fn a_cylinder_probed_in_rings_nineteen_steps_apart_comes_out_as_one_tube() {
    // A probe's circular passes round a bore: 13 rings 0.4 apart of 300 points (0.021 apart),
    // jittered by a twentieth of a step. Before the wider rows not one triangle was made.
    let mut rng = Rng(9);
    let mut points = Vec::new();
    for ring in 0..13 {
        for i in 0..300 {
            let a = (i as f32 + 0.05 * (rng.next_f32() - 0.5)) * std::f32::consts::TAU / 300.0;
            let z = ring as f32 * 0.4 + 0.0004 * (rng.next_f32() - 0.5);
            points.push([a.cos(), a.sin(), z]);
        }
    }
    let mesh = lot::triangulate(&points, &Params::default()).unwrap();
    let report = assert_clean(&points, &mesh);
    assert_eq!(mesh.summary.components, 1, "{:?}", mesh.summary);
    // The two rims, and no handle: an open tube.
    assert_eq!(mesh.summary.boundary_loops, 2, "{:?}", mesh.summary);
    assert_eq!(genus(&report), 0);
    assert!(used_share(&mesh) >= 0.995, "used {}", used_share(&mesh));
}

/// The side of a tube `round` points round and `rings` rings long, spacing 1, each point
/// jittered by a tenth of a step: a rod whose ends have no point inside their rims, as in the
/// vertex set of a closed model whose flat caps are single polygons (a hoof's sole).
fn tube_side(round: usize, rings: usize, rng: &mut Rng) -> Vec<[f32; 3]> {
    let radius = round as f32 / std::f32::consts::TAU;
    let mut points = Vec::new();
    for ring in 0..rings {
        for i in 0..round {
            let shift = if ring % 2 == 0 { 0.0 } else { 0.5 };
            let a = (i as f32 + shift + 0.1 * (rng.next_f32() - 0.5)) / radius;
            let z = ring as f32 * 0.87 + 0.1 * (rng.next_f32() - 0.5);
            points.push([radius * a.cos(), radius * a.sin(), z]);
        }
    }
    points
}

#[test]
fn a_thin_rods_flat_ends_are_capped_a_wider_tubes_are_not() {
    let mut rng = Rng(21);
    // Twelve points round (its ends ~2 edges in radius): both ends are capped.
    let rod = tube_side(12, 30, &mut rng);
    let mesh = lot::triangulate(&rod, &Params::default()).unwrap();
    let report = assert_clean(&rod, &mesh);
    assert_eq!(mesh.summary.boundary_loops, 0, "{:?}", mesh.summary);
    assert_eq!(genus(&report), 0);
    // Twenty-two round (~3.5 edges in radius): an opening as wide is left as it is.
    let tube = tube_side(22, 30, &mut rng);
    let mesh = lot::triangulate(&tube, &Params::default()).unwrap();
    let report = assert_clean(&tube, &mesh);
    assert_eq!(mesh.summary.boundary_loops, 2, "{:?}", mesh.summary);
    assert_eq!(genus(&report), 0);
}

/// The lattice points (spacing `h`) on the surface of a union of boxes: in one of them, and
/// not inside the union (some corner of the cell of half-spacing around the point is out).
fn gridded_boxes(boxes: &[([f32; 3], [f32; 3])], h: f32) -> Vec<[f32; 3]> {
    let in_union = |p: [f32; 3]| {
        boxes
            .iter()
            .any(|(lo, hi)| (0..3).all(|i| lo[i] - 1e-4 <= p[i] && p[i] <= hi[i] + 1e-4))
    };
    let top = |i: usize| boxes.iter().map(|b| b.1[i]).fold(0.0f32, f32::max);
    let steps = |i: usize| (top(i) / h).round() as usize;
    let mut out = Vec::new();
    for i in 0..=steps(0) {
        for j in 0..=steps(1) {
            for k in 0..=steps(2) {
                let p = [i as f32 * h, j as f32 * h, k as f32 * h];
                if !in_union(p) {
                    continue;
                }
                let inside = (0..8).all(|c| {
                    let off = |bit: usize| if c >> bit & 1 == 1 { h / 2.0 } else { -h / 2.0 };
                    in_union([p[0] + off(0), p[1] + off(1), p[2] + off(2)])
                });
                if !inside {
                    out.push(p);
                }
            }
        }
    }
    out
}

/// Exactly gridded CAD-like parts: an L-shaped bracket (a concave 90° crease along its inner
/// edge, concave corners where it meets the top and bottom) and a stepped block with a boss on
/// top. They come out closed (genus 0: 2V − 4 triangles), every point used.
#[test]
fn exactly_gridded_parts_with_concave_creases_come_out_closed() {
    let bracket = [
        ([0.0, 0.0, 0.0], [10.0, 4.0, 6.0]),
        ([0.0, 0.0, 0.0], [4.0, 10.0, 6.0]),
    ];
    let stepped = [
        ([0.0, 0.0, 0.0], [12.0, 8.0, 3.0]),
        ([0.0, 0.0, 0.0], [6.0, 8.0, 7.0]),
        ([3.0, 2.0, 7.0], [5.0, 6.0, 9.0]),
    ];
    for (name, boxes) in [("bracket", &bracket[..]), ("stepped", &stepped[..])] {
        for h in [0.5f32, 0.25] {
            let points = gridded_boxes(boxes, h);
            let mesh = lot::triangulate(&points, &Params::default()).unwrap();
            assert_clean(&points, &mesh);
            let s = &mesh.summary;
            assert_eq!(s.components, 1, "{name}, spacing {h}: {s:?}");
            assert_eq!(s.boundary_loops, 0, "{name}, spacing {h}: {s:?}");
            assert_eq!(s.unused_points, 0, "{name}, spacing {h}: {s:?}");
            assert_eq!(
                s.triangles,
                2 * points.len() - 4,
                "{name}, spacing {h}: {s:?}"
            );
        }
    }
}

/// A triangular prism (an equilateral cross-section of side `side`, `height` tall, spacing 1):
/// its three long edges are 60° knife edges (normals 120° apart), its caps meet the sides at
/// 90°. Side faces are sampled on jittered grids, the edges exactly, the caps on a jittered
/// triangular lattice.
fn prism(side: usize, height: usize, rng: &mut Rng) -> Vec<[f32; 3]> {
    let jitter = 0.3f32;
    let s = side as f32;
    let corners = [[0.0f32, 0.0], [s, 0.0], [s / 2.0, s * 3f32.sqrt() / 2.0]];
    let mut out = Vec::new();
    for f in 0..3 {
        let (p, q) = (corners[f], corners[(f + 1) % 3]);
        for i in 0..side {
            for k in 0..=height {
                let mut t = i as f32 / s;
                let mut z = k as f32;
                if i > 0 {
                    t += jitter / s * (rng.next_f32() - 0.5);
                }
                if k > 0 && k < height {
                    z += jitter * (rng.next_f32() - 0.5);
                }
                out.push([p[0] + (q[0] - p[0]) * t, p[1] + (q[1] - p[1]) * t, z]);
            }
        }
    }
    for z in [0.0, height as f32] {
        for i in 1..side {
            for j in 1..side - i {
                let u = (i as f32 + jitter * (rng.next_f32() - 0.5)) / s;
                let v = (j as f32 + jitter * (rng.next_f32() - 0.5)) / s;
                let [a, b, c] = corners;
                out.push([
                    a[0] + (b[0] - a[0]) * u + (c[0] - a[0]) * v,
                    a[1] + (b[1] - a[1]) * u + (c[1] - a[1]) * v,
                    z,
                ]);
            }
        }
    }
    out
}

/// Creases sharper than 90°: a 60° knife edge needs a 120° fold, beyond the crease pass's
/// former 110°, and the growth bevels it with chords that fold 60° against each face (the
/// paper's limit), leaving the edge's points under them until the covered points go in.
#[test]
fn a_prism_with_sixty_degree_edges_comes_out_closed() {
    let (mut loops, mut unused) = (0, 0);
    for seed in [1, 2, 3] {
        let points = prism(16, 20, &mut Rng(seed));
        let mesh = lot::triangulate(&points, &Params::default()).unwrap();
        assert_clean(&points, &mesh);
        let s = &mesh.summary;
        assert_eq!(s.components, 1, "seed {seed}: {s:?}");
        loops += s.boundary_loops;
        unused += s.unused_points;
    }
    // Measured: 1 loop and 4 unused points over the three (3,654 points). The same prisms
    // sampled by another generator kept 15 loops and 47 points out with the crease pass's
    // former 110° and the free-sector test on the covered points' fans.
    assert!(loops <= 1, "{loops} boundary loops over the prisms");
    assert!(unused <= 10, "{unused} points unused over the prisms");
}

/// Two unit squares sharing the edge x = 0 at `dihedral_deg` to each other, `n / 2` uniform
/// random points on each: no point lies on the edge, which falls between the samples as a
/// scanned part's crease does (the jittered parts above sample their edges).
fn random_wedge(dihedral_deg: f32, n: usize, rng: &mut Rng) -> Vec<[f32; 3]> {
    let (sin, cos) = dihedral_deg.to_radians().sin_cos();
    (0..n)
        .map(|i| {
            let (t, y) = (rng.next_f32(), rng.next_f32());
            if i % 2 == 0 {
                [t, y, 0.0]
            } else {
                [t * cos, y, t * sin]
            }
        })
        .collect()
}

/// Randomly sampled creases of 120° and blunter mesh as one sheet with one boundary (its rim)
/// and no handle; at 90° the sheet keeps its one piece and no handle, with a small hole along
/// the crease on some samplings (the crossing band, one to three spacings wide where a face's
/// last points stop short of the edge, closes with a pleat). Sharper creases do worse (README,
/// "Knife edges": at 60° one to three loops over ten seeds, at 45° handles).
#[test]
fn randomly_sampled_blunt_and_right_angle_creases_mesh_as_one_sheet() {
    let mut extra_loops_at_right_angles = 0;
    for (dihedral, seeds) in [(150.0, 1..=5), (120.0, 1..=5), (90.0, 1..=10)] {
        for seed in seeds {
            let points = random_wedge(dihedral, 4000, &mut Rng(seed));
            let mesh = lot::triangulate(&points, &Params::default()).unwrap();
            let report = assert_clean(&points, &mesh);
            let s = &mesh.summary;
            assert_eq!(
                (report.components, genus(&report)),
                (1, 0),
                "{dihedral}° wedge, seed {seed}: {s:?}"
            );
            if dihedral > 90.0 {
                assert_eq!(report.boundary_loops, 1, "{dihedral}° wedge, seed {seed}");
            } else {
                extra_loops_at_right_angles += report.boundary_loops - 1;
            }
            let used = used_share(&mesh);
            assert!(
                used >= 0.995,
                "{dihedral}° wedge, seed {seed}: {used:.4} used"
            );
        }
    }
    // Measured: 3 (seeds 2, 5 and 6 keep one hole each along the crease).
    assert!(
        extra_loops_at_right_angles <= 4,
        "{extra_loops_at_right_angles} holes along ten 90° creases"
    );
}

/// A gently rolling unit square sampled at random with a density that falls 1:`ratio` from
/// x = 1 to x = 0 (exponentially), `n` points.
fn thinning_terrain(n: usize, ratio: f32, rng: &mut Rng) -> Vec<[f32; 3]> {
    let mut out = Vec::with_capacity(n);
    while out.len() < n {
        let (x, y) = (rng.next_f32(), rng.next_f32());
        if rng.next_f32() < ratio.powf(x - 1.0) {
            let z = 0.05 * (6.0 * x).sin() * (5.0 * y).cos();
            out.push([x, y, z]);
        }
    }
    out
}

#[test]
fn a_sheet_whose_density_falls_300_fold_comes_out_in_one_piece_facing_one_way() {
    // Where the density falls too fast for the fronts to follow, the sparse side is seeded on
    // its own, and its seed's orientation is a guess: turned against the dense side, the two
    // fronts could never meet (seed 1 came out in two pieces, two loops side by side along the
    // seam, before the patches were turned to agree).
    for seed in 1..=3 {
        let points = thinning_terrain(80_000, 300.0, &mut Rng(seed));
        let mesh = lot::triangulate(&points, &Params::default()).unwrap();
        assert_clean(&points, &mesh);
        let s = &mesh.summary;
        assert_eq!(s.components, 1, "seed {seed}: {s:?}");
        assert!(s.boundary_loops <= 2, "seed {seed}: {s:?}");
        assert!(
            used_share(&mesh) >= 0.995,
            "seed {seed}: used {}",
            used_share(&mesh)
        );
        let up = mesh
            .triangles
            .iter()
            .filter(|t| {
                let p = t.map(|i| Vec3::from(points[i as usize]));
                (p[1] - p[0]).cross(p[2] - p[0]).z > 0.0
            })
            .count();
        let facing = up.max(mesh.triangles.len() - up);
        assert_eq!(
            facing,
            mesh.triangles.len(),
            "seed {seed}: {up} of {} face up",
            mesh.triangles.len()
        );
    }
}
