//! An independent check of a triangle mesh's topology: what the front guarantees, measured from
//! the triangles alone. The pipeline uses it for the summary; tests, the fuzz targets and the
//! C++ harness compare against it.

/// Topological facts about a triangle list over `n` vertices.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct MeshReport {
    pub triangles: usize,
    /// Triangles with a repeated vertex index.
    pub degenerate_triangles: usize,
    /// Vertices referenced by at least one triangle.
    pub used_vertices: usize,
    pub edges: usize,
    pub boundary_edges: usize,
    /// Edges shared by more than two triangles.
    pub non_manifold_edges: usize,
    /// Edges shared by two triangles that traverse it in the same direction.
    pub inconsistent_edges: usize,
    /// Vertices whose triangles form more than one fan (bowties).
    pub non_manifold_vertices: usize,
    pub boundary_loops: usize,
    /// Edges of the longest boundary loop (0 when closed).
    pub longest_boundary_loop: usize,
    /// Connected components (through shared vertices).
    pub components: usize,
    /// V − E + F over used vertices.
    pub euler_characteristic: i64,
}

impl MeshReport {
    /// Edge- and vertex-manifold and consistently oriented.
    pub fn is_clean(&self) -> bool {
        self.degenerate_triangles == 0
            && self.non_manifold_edges == 0
            && self.inconsistent_edges == 0
            && self.non_manifold_vertices == 0
    }
}

use crate::unionfind::UnionFind;

/// Analyses `triangles` over vertices `0..n` (indices ≥ n are counted as degenerate).
pub fn analyze(n: usize, triangles: &[[u32; 3]]) -> MeshReport {
    let mut r = MeshReport {
        triangles: triangles.len(),
        ..Default::default()
    };
    let good: Vec<usize> = (0..triangles.len())
        .filter(|&t| {
            let [a, b, c] = triangles[t];
            let ok = a != b && b != c && a != c && [a, b, c].iter().all(|&x| (x as usize) < n);
            if !ok {
                r.degenerate_triangles += 1;
            }
            ok
        })
        .collect();
    // Half-edges keyed by undirected edge: (lo, hi, forward?, triangle).
    let mut he: Vec<(u32, u32, bool, u32)> = Vec::with_capacity(good.len() * 3);
    for &t in &good {
        let tri = triangles[t];
        for i in 0..3 {
            let (a, b) = (tri[i], tri[(i + 1) % 3]);
            he.push((a.min(b), a.max(b), a < b, t as u32));
        }
    }
    he.sort_unstable();
    // Corner union-find: corner 3t+i is vertex tri[i] in triangle t; corners of one vertex joined
    // across shared edges form its fans.
    let corner = |t: u32, v: u32| -> u32 {
        let tri = triangles[t as usize];
        3 * t + tri.iter().position(|&x| x == v).unwrap_or(0) as u32
    };
    let mut fans = UnionFind::new(triangles.len() * 3);
    let mut comps = UnionFind::new(n);
    let mut boundary: Vec<(u32, u32)> = Vec::new();
    let mut i = 0;
    while i < he.len() {
        let mut j = i;
        while j < he.len() && he[j].0 == he[i].0 && he[j].1 == he[i].1 {
            j += 1;
        }
        let group = &he[i..j];
        r.edges += 1;
        let (a, b) = (group[0].0, group[0].1);
        comps.union(a, b);
        match group.len() {
            1 => {
                r.boundary_edges += 1;
                // The boundary half-edge runs against the triangle's.
                let (x, y) = if group[0].2 { (b, a) } else { (a, b) };
                boundary.push((x, y));
            }
            2 => {
                if group[0].2 == group[1].2 {
                    r.inconsistent_edges += 1;
                }
            }
            _ => r.non_manifold_edges += 1,
        }
        // Faces on one edge are connected in both endpoint fans (as meshq counts them).
        for w in group.windows(2) {
            for v in [a, b] {
                fans.union(corner(w[0].3, v), corner(w[1].3, v));
            }
        }
        i = j;
    }
    // Fans per vertex.
    let mut root_of_vertex = vec![u32::MAX; n];
    let mut bad = vec![false; n];
    let mut used = vec![false; n];
    for &t in &good {
        for (k, &v) in triangles[t].iter().enumerate() {
            used[v as usize] = true;
            let root = fans.find(3 * t as u32 + k as u32);
            let slot = &mut root_of_vertex[v as usize];
            if *slot == u32::MAX {
                *slot = root;
            } else if *slot != root {
                bad[v as usize] = true;
            }
        }
    }
    r.non_manifold_vertices = bad.iter().filter(|&&x| x).count();
    r.used_vertices = used.iter().filter(|&&x| x).count();
    let mut roots: Vec<u32> = (0..n as u32)
        .filter(|&v| used[v as usize])
        .map(|v| comps.find(v))
        .collect();
    roots.sort_unstable();
    roots.dedup();
    r.components = roots.len();
    r.euler_characteristic = r.used_vertices as i64 - r.edges as i64 + good.len() as i64;
    (r.boundary_loops, r.longest_boundary_loop) = count_loops(&mut boundary);
    r
}

/// Counts cycles of boundary half-edges, following at each vertex the edges that leave it;
/// returns the count and the length of the longest.
fn count_loops(boundary: &mut [(u32, u32)]) -> (usize, usize) {
    boundary.sort_unstable();
    let mut taken = vec![false; boundary.len()];
    let mut loops = 0;
    let mut longest = 0;
    for s in 0..boundary.len() {
        if taken[s] {
            continue;
        }
        loops += 1;
        let start = boundary[s].0;
        let mut e = s;
        let mut length = 0;
        loop {
            taken[e] = true;
            length += 1;
            let to = boundary[e].1;
            if to == start {
                break;
            }
            let from = boundary.partition_point(|x| x.0 < to);
            match (from..boundary.len())
                .take_while(|&f| boundary[f].0 == to)
                .find(|&f| !taken[f])
            {
                Some(f) => e = f,
                None => break,
            }
        }
        longest = longest.max(length);
    }
    (loops, longest)
}

/// Counts pairs of triangles that intersect other than in the vertices and edges they share
/// (by index), with a uniform grid as broad phase. Meant for tests and reports: it costs about
/// as much as the triangulation itself.
pub fn intersecting_pairs(points: &[[f32; 3]], triangles: &[[u32; 3]]) -> usize {
    intersecting_pair_list(points, triangles).len()
}

/// The intersecting pairs themselves (indices into `triangles`, smaller first), sorted.
pub fn intersecting_pair_list(points: &[[f32; 3]], triangles: &[[u32; 3]]) -> Vec<(u32, u32)> {
    use glam::Vec3;
    use std::collections::HashMap;
    if triangles.is_empty() {
        return Vec::new();
    }
    let p = |i: u32| Vec3::from(points[i as usize]);
    let boxes: Vec<(Vec3, Vec3)> = triangles
        .iter()
        .map(|t| {
            let (a, b, c) = (p(t[0]), p(t[1]), p(t[2]));
            (a.min(b).min(c), a.max(b).max(c))
        })
        .collect();
    let mean = boxes
        .iter()
        .map(|(lo, hi)| (*hi - *lo).max_element())
        .sum::<f32>()
        / boxes.len() as f32;
    let cell = mean.max(f32::MIN_POSITIVE) * 2.0;
    let key = |v: Vec3| {
        let q = (v / cell).floor();
        (q.x as i64, q.y as i64, q.z as i64)
    };
    let mut buckets: HashMap<(i64, i64, i64), Vec<u32>> = HashMap::new();
    for (t, (lo, hi)) in boxes.iter().enumerate() {
        let (a, b) = (key(*lo), key(*hi));
        for x in a.0..=b.0 {
            for y in a.1..=b.1 {
                for z in a.2..=b.2 {
                    buckets.entry((x, y, z)).or_default().push(t as u32);
                }
            }
        }
    }
    let mut pairs = std::collections::HashSet::new();
    for list in buckets.values() {
        for (i, &s) in list.iter().enumerate() {
            for &t in &list[i + 1..] {
                let (bs, bt) = (boxes[s as usize], boxes[t as usize]);
                if bs.0.cmpgt(bt.1).any() || bt.0.cmpgt(bs.1).any() {
                    continue;
                }
                let (ta, tb) = (triangles[s as usize], triangles[t as usize]);
                let shared = crate::geometry::shared_corners(&ta, &tb);
                let pa = ta.map(p);
                let pb = tb.map(p);
                if crate::geometry::triangles_intersect(pa, pb, &shared) {
                    pairs.insert((s.min(t), s.max(t)));
                }
            }
        }
    }
    let mut list: Vec<(u32, u32)> = pairs.into_iter().collect();
    list.sort_unstable();
    list
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tetrahedron_is_closed_and_clean() {
        let t = [[0, 2, 1], [0, 1, 3], [1, 2, 3], [2, 0, 3]];
        let r = analyze(4, &t);
        assert!(r.is_clean(), "{r:?}");
        assert_eq!(
            (r.boundary_loops, r.components, r.euler_characteristic),
            (0, 1, 2)
        );
    }

    #[test]
    fn a_bowtie_and_a_flipped_face_are_found() {
        let bowtie = [[0, 1, 2], [0, 3, 4]];
        let r = analyze(5, &bowtie);
        assert_eq!(r.non_manifold_vertices, 1);
        assert_eq!((r.boundary_loops, r.longest_boundary_loop), (2, 3));
        let flipped = [[0, 1, 2], [0, 1, 3]];
        assert_eq!(analyze(4, &flipped).inconsistent_edges, 1);
        let fin = [[0, 1, 2], [1, 0, 3], [0, 1, 4]];
        assert_eq!(analyze(5, &fin).non_manifold_edges, 1);
    }
}
