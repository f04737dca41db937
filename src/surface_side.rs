//! Which side of the local surface a new triangle faces: a guard against a front that turns
//! over along a sharp crease.
//!
//! At a 90° crease sampled at random, some points lie a small fraction of the spacing from the
//! crease line. A triangle with a corner there and its other corners on the two faces close to
//! it (a fin standing across the crease) has a normal set by offsets far below the spacing, and
//! the triangles grown from it can turn, each within the paper's 60° of the last, until the
//! front runs on over a face upside down. No fold limit sees the turn: a face triangle folds by
//! 90° against the other face in either orientation. The front that comes round the other way
//! then meets it with the opposite orientation, and the two can never be glued: a slit of two
//! long loops side by side (a bracket of 40,000 random points: 4789 triangles facing into the
//! part, loops of 198 and 200 edges).
//!
//! The test compares the triangle with the least-squares plane of its neighbourhood, turned to
//! face the way the mesh around it faces (its corners' and its neighbourhood's vertex normals):
//! a triangle that faces the other way turns the front over. The plane is trusted only where
//! it is one: on a surface smooth at the scale of the neighbourhood, and at a crease of 60° and
//! wider, where its normal is the bisector of the two faces' and each face's triangles face
//! its side. Where the neighbourhood
//! is as thick as it is wide (a thin tube, a crumpled spot of a noisy scan) or the mesh faces
//! across the plane (a knife edge, whose plane is one face's), nothing is refused.

use crate::surface_fit::plane_and_spreads;
use glam::{DVec3, Vec3};

/// The least spread of the neighbourhood must be at most this share of the middle one for its
/// plane to count: a 90° crease whose neighbourhood straddles it evenly gives 0.25, a tube two
/// spacings round ~0.7.
const MAX_FLATNESS: f64 = 0.35;

/// Cosine below which the plane's normal is too far from the mesh's (or the triangle's) to say
/// which side it faces (cos 72.5°).
const MIN_SIDE_COS: f32 = 0.3;

/// Whether a triangle of normal `normal` faces the other side of the surface through
/// `neighbourhood` than the mesh around it (mean vertex normal `mesh_side`) does. `scratch` holds
/// the neighbourhood between calls.
pub(crate) fn turns_over(
    neighbourhood: impl Iterator<Item = Vec3>,
    normal: Vec3,
    mesh_side: Vec3,
    scratch: &mut Vec<DVec3>,
) -> bool {
    scratch.clear();
    scratch.extend(neighbourhood.map(|p| p.as_dvec3()));
    let Some((plane, spreads)) = plane_and_spreads(scratch) else {
        return false;
    };
    if spreads[0] > MAX_FLATNESS * spreads[1] {
        return false;
    }
    let plane = plane.as_vec3();
    let side = mesh_side.dot(plane);
    side.abs() >= MIN_SIDE_COS && normal.dot(plane) * side.signum() <= -MIN_SIDE_COS
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Points on the two faces of a 90° crease along y: the bottom z = 0 (x < 0) and the end
    /// x = 0 (z > 0), whose outward normals are -z and +x; as long along the crease as across
    /// it, as a k-NN neighbourhood is (spreads 0.04, 0.165, 0.267).
    fn crease() -> Vec<Vec3> {
        let mut pts = Vec::new();
        for i in 0..5 {
            for j in -4..=4 {
                let (s, y) = (0.1 + 0.2 * i as f32, 0.2 * j as f32);
                pts.push(Vec3::new(-s, y, 0.0));
                pts.push(Vec3::new(0.0, y, s));
            }
        }
        pts
    }

    #[test]
    fn a_face_triangle_of_either_face_faces_the_meshs_side() {
        let mut scratch = Vec::new();
        let mesh_side = Vec3::new(1.0, 0.0, -1.0).normalize();
        for face in [Vec3::X, Vec3::NEG_Z] {
            assert!(!turns_over(
                crease().into_iter(),
                face,
                mesh_side,
                &mut scratch
            ));
        }
    }

    #[test]
    fn a_face_triangle_upside_down_turns_over() {
        let mut scratch = Vec::new();
        let mesh_side = Vec3::X;
        assert!(turns_over(
            crease().into_iter(),
            Vec3::Z,
            mesh_side,
            &mut scratch
        ));
        assert!(turns_over(
            crease().into_iter(),
            Vec3::NEG_X,
            mesh_side,
            &mut scratch
        ));
    }

    #[test]
    fn a_tube_as_thick_as_it_is_wide_refuses_nothing() {
        // Three rings of a flattened tube 1.2 apart: spreads 0.32 (y), 0.5 (x), 0.96 (z). The
        // least axis is y and the triangle faces against the mesh along it, but a neighbourhood
        // that thick has no plane to face.
        let mut scratch = Vec::new();
        let rings = (0..24).map(|i| {
            let a = i as f32 * std::f32::consts::TAU / 8.0;
            Vec3::new(a.cos(), 0.8 * a.sin(), 1.2 * (i / 8) as f32)
        });
        assert!(!turns_over(rings, Vec3::NEG_Y, Vec3::Y, &mut scratch));
    }

    #[test]
    fn a_mesh_facing_across_the_plane_decides_nothing() {
        let mut scratch = Vec::new();
        let mesh_side = Vec3::new(1.0, 0.0, 1.0).normalize();
        assert!(!turns_over(
            crease().into_iter(),
            Vec3::Z,
            mesh_side,
            &mut scratch
        ));
    }
}
