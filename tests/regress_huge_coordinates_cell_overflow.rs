//! Found by the `triangulate` fuzz target: coordinates near f32::MAX beside tiny ones put a
//! point in a cell whose integer coordinate saturates, and the shell search overflowed
//! adding its offsets. The search now saturates; the run ends in a mesh or a clean error.

#[test]
fn coordinates_near_the_float_limit_do_not_overflow_the_cell_search() {
    let mut pts: Vec<[f32; 3]> = (0..40)
        .map(|i| [(i % 7) as f32 * 1e-30, (i / 7) as f32 * 1e-30, 0.0])
        .collect();
    pts.push([3.0e38, -3.0e38, 3.0e38]);
    pts.push([-3.0e38, 3.0e38, -3.0e38]);
    match lot::triangulate(&pts, &lot::Params::default()) {
        Ok(mesh) => assert!(lot::topology::analyze(pts.len(), &mesh.triangles).is_clean()),
        Err(e) => assert!(!matches!(e, lot::Error::Internal(_)), "{e}"),
    }
}
