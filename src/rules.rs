//! The paper's candidate rules for expanding a front edge, and the "local optimum" among the
//! candidates that pass them.
//!
//! For a front edge u→v whose mesh triangle has unit normal `n_old`, a candidate point c forms
//! the triangle (u, v, c), which continues the orientation. It is *valid* when
//! 1. its normal is within `max_normal_angle` of `n_old` (constraint 1: no sharp fold);
//! 2. its distance to the edge is within [k1, k2] × the edge length (constraint 2: no needle,
//!    no far reach);
//! 3. both base angles at u and v are acute, so c projects inside the edge (constraint 3);
//! 4. the topology allows it (constraint 4, checked by `Mesh::check_patch`: at most two
//!    triangles per edge, no interior point, and in our version no bowtie vertex).
//!
//! The local optimum. Among valid candidates we take the one with the largest angle at c, less
//! half the fold angle: `score = ∠ucv − ½·angle(n, n_old)`. The largest ∠ucv is the Delaunay
//! choice of a planar advancing front (the point whose circle through u and v holds no other
//! candidate on that side), so the mesh approaches the Delaunay triangulation of the surface
//! where the surface is flat; the fold term is the paper's preference for the smoother of two
//! good triangles (its Fig. 2a) and breaks the ties of regular grids towards the flatter one.
//!
//! The rules gate the optimum rather than filter the list: the builder scores candidates under
//! the relaxed rules and, in its first pass, leaves an edge for later when the best one breaks
//! the paper's (see `Builder::grow_all_passes`), so every first-pass triangle keeps the paper's
//! constraints and none is a second choice forced by them.

use crate::geometry::angle_at;
use glam::Vec3;

/// Weight of the fold angle against the apex angle in the score (radians per radian).
pub(crate) const FOLD_WEIGHT: f32 = 0.5;

/// Rounding slack on rule 3, in units of the edge length: a right angle stays a right angle.
const RIGHT_ANGLE_SLACK: f32 = 1e-5;
/// Rule 3 of the relaxed pass: the candidate may project up to half the edge's length beyond
/// either end (a base angle up to 120° at the height of an equilateral apex). A random
/// sampling's Delaunay triangles have an obtuse angle about half the time; refused, the front
/// must take a worse candidate there or leave the edge open.
const RELAXED_OVERHANG: f32 = 0.5;

#[derive(Debug, Clone, Copy)]
pub(crate) struct Rules {
    pub cos_max_normal: f32,
    pub min_height: f32,
    pub max_height: f32,
    /// Smallest angle the new triangle may have (radians; 0 in the paper's rules).
    pub min_angle: f32,
    /// How far beyond the edge's ends the candidate may project, in units of the edge length
    /// (rule 3; the paper allows none, beyond rounding).
    pub overhang: f32,
    /// Height (in edge lengths) beyond which a candidate is a stretched move, which may fold by
    /// no more than `cos_stretched_fold` (infinite: no stretched moves).
    pub stretch_from: f32,
    pub cos_stretched_fold: f32,
}

/// Largest fold of the crease pass (degrees): a 90° CAD edge meshed with one triangle on each
/// face folds by 90°, a 45° knife edge by 135°; two sheets of a thin part fold by ~180° and
/// stay apart. (At 110°, a 60° prism edge or a pyramid's base stayed open, and so did the
/// crumpled, undersampled spots of scans: Beethoven 19 false holes → 9 at 135°, the bunny 1 →
/// 0, igea 134k 3 → 1, the raw scans 5593 → 4308; 150° gained little more and cut 4 of 10
/// jittered cubes' corners.)
pub(crate) const CREASE_FOLD_DEG: f32 = 135.0;
/// Smallest angle of a triangle accepted across a crease (degrees).
pub(crate) const CREASE_MIN_ANGLE_DEG: f32 = 25.0;

/// Largest fold (degrees) of the two late repairs that no candidate choice stands behind: a
/// hole's last try (`holes::fold_across_a_ridge`) and the fan of a point left under the mesh
/// (`covered`). Past the crease pass's 135°, to a ridge of 20°: where the loops and points
/// they take are, the surface turns sharper than the crease pass (an ear's tip, a knife edge)
/// or the noise of overlapping scans crumples it, and each fill folds by 135–160° against
/// some triangle beside it. Two sheets of a thin part face 180° apart and stay apart.
pub(crate) const RIDGE_FOLD_DEG: f32 = 160.0;

/// Largest fold (degrees) of a stretched move: a candidate of the relaxed pass farther from the
/// edge than twice the paper's k2 edge lengths. Such a move stands on an edge far shorter than
/// the spacing around it, as between the rows of an anisotropic sampling, which lie flat on
/// the surface (the rings on a scan's ground fold by a fraction of a degree); across a thin
/// plate two spacings thick a short edge on one face reaches the other face's points at folds
/// of 45° and more (over nine such plates, stretched moves without this bound or the row
/// condition of `Builder::edge_on_a_row` bridged them with 191 triangles, 165 without any).
const STRETCHED_FOLD_DEG: f32 = 20.0;

/// A candidate that passed the geometric rules.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Scored {
    pub score: f32,
    /// Whether the candidate stands farther from the edge than `Rules::stretch_from`, or
    /// makes such a triangle from a short edge of its own (`flat_at`).
    pub stretched: bool,
    /// For a candidate by one end of a long edge (see `Rules::flat_end`): true when by u,
    /// false when by v; the triangle's short edge joins that end to the candidate.
    pub flat_at: Option<bool>,
}

impl Rules {
    pub(crate) fn from_params(p: &crate::Params) -> Rules {
        Rules {
            cos_max_normal: p.max_normal_angle_deg.to_radians().cos(),
            min_height: p.min_edge_distance_ratio,
            max_height: p.max_edge_distance_ratio,
            min_angle: 0.0,
            overhang: RIGHT_ANGLE_SLACK,
            stretch_from: f32::INFINITY,
            cos_stretched_fold: -1.0,
        }
    }

    /// The rules of the crease pass, over edges both earlier passes left open: folds up to
    /// `CREASE_FOLD_DEG` (the paper's 60° stops the front at every sharp edge of a CAD part),
    /// paid for with the paper's distance band and a minimum angle, so only a well-shaped
    /// triangle crosses a crease.
    pub(crate) fn crease(self) -> Rules {
        Rules {
            cos_max_normal: self.cos_max_normal.min(CREASE_FOLD_DEG.to_radians().cos()),
            min_angle: CREASE_MIN_ANGLE_DEG.to_radians(),
            ..self
        }
    }

    /// The rules of the second pass over edges the strict pass left open: the distance band
    /// widened to [k1/4, 2·k2] (the paper's 1/3..3 cannot mesh a sampling whose spacing is
    /// anisotropic by more than 3:1, like the rings near the poles of a latitude–longitude grid,
    /// where the fan around the pole has height/edge ratios of 0.3 and 3.2) and projections
    /// allowed `RELAXED_OVERHANG` beyond the edge; folds still refused. The builder also keeps
    /// every new edge between k-nearest neighbours, which stops the wider band from reaching
    /// across an opening. Beyond 2·k2 a candidate is a *stretched* move: no farther than the
    /// k-nearest radius (that bound again), folding by at most `STRETCHED_FOLD_DEG`, and taken
    /// by the builder only from an edge along a row of points (`Builder::edge_on_a_row`): the
    /// rows of a terrestrial scan's far ground lie ten times farther apart than their points
    /// and more, and every triangle between two of them stands on a short edge with its apex
    /// a row away.
    pub(crate) fn relaxed(self) -> Rules {
        Rules {
            min_height: self.min_height * 0.25,
            max_height: f32::INFINITY,
            stretch_from: self.max_height * 2.0,
            cos_stretched_fold: STRETCHED_FOLD_DEG.to_radians().cos(),
            overhang: RELAXED_OVERHANG,
            ..self
        }
    }

    /// Applies rules 1–3 to the triangle (u, v, c) across an edge whose triangle has `n_old`.
    pub(crate) fn evaluate(&self, u: Vec3, v: Vec3, c: Vec3, n_old: Vec3) -> Option<Scored> {
        let e = v - u;
        let len2 = e.length_squared();
        if len2 <= 0.0 {
            return None;
        }
        let cu = c - u;
        let t = cu.dot(e) / len2;
        // Rule 3: no obtuse base angle (the paper removes candidates whose dot product is
        // negative; a right angle, as on a square grid, is kept).
        if !(-self.overhang..=1.0 + self.overhang).contains(&t) {
            return None;
        }
        // Rule 2: distance to the edge (its height, since the projection is inside).
        let h2 = (cu - e * t).length_squared();
        let flat_at = if h2 < self.min_height * self.min_height * len2 {
            Some(self.flat_end(u, v, c)?)
        } else if h2 > self.max_height * self.max_height * len2 {
            return None;
        } else {
            None
        };
        // Rule 1: normal angle.
        let normal = e.cross(cu).normalize_or_zero();
        let cos = normal.dot(n_old);
        if normal == Vec3::ZERO || cos < self.cos_max_normal {
            return None;
        }
        let stretched = flat_at.is_some() || h2 > self.stretch_from * self.stretch_from * len2;
        if stretched && cos < self.cos_stretched_fold {
            return None;
        }
        if self.min_angle > 0.0 && crate::geometry::min_max_angle(u, v, c).0 < self.min_angle {
            return None;
        }
        let fold = crate::geometry::acos_approx(cos);
        Some(Scored {
            score: angle_at(c, u, v) - FOLD_WEIGHT * fold,
            stretched,
            flat_at,
        })
    }

    /// For a candidate c too near the edge u→v for rule 2: the end of the edge c stands by
    /// (true for u) when the triangle is a stretched move seen from its short edge, the edge
    /// from that end to c: the other end stands farther from it than `stretch_from` × its
    /// length, and projects onto it within the overhang. Between two scan lines far apart,
    /// the growth's stretched moves from the short edges along each line leave long edges
    /// across, and the next point along either line is too near such an edge for rule 2; these
    /// are the moves that mesh the band between two lines from the long edges.
    fn flat_end(&self, u: Vec3, v: Vec3, c: Vec3) -> Option<bool> {
        // The paper's rules make no stretched moves, hence no flat ones.
        if !self.stretch_from.is_finite() {
            return None;
        }
        let at_u = c.distance_squared(u) <= c.distance_squared(v);
        let (near, far) = if at_u { (u, v) } else { (v, u) };
        let short = c - near;
        let len2 = short.length_squared();
        if len2 <= 0.0 {
            return None;
        }
        let reach = far - near;
        let t = reach.dot(short) / len2;
        let h2 = (reach - short * t).length_squared();
        ((-self.overhang..=1.0 + self.overhang).contains(&t)
            && h2 > self.stretch_from * self.stretch_from * len2)
            .then_some(at_u)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rules() -> Rules {
        Rules::from_params(&crate::Params::default())
    }
    const U: Vec3 = Vec3::new(0.0, 0.0, 0.0);
    const V: Vec3 = Vec3::new(1.0, 0.0, 0.0);
    const UP: Vec3 = Vec3::new(0.0, 0.0, 1.0);

    #[test]
    fn a_well_shaped_flat_candidate_passes() {
        assert!(
            rules()
                .evaluate(U, V, Vec3::new(0.5, 0.8, 0.0), UP)
                .is_some()
        );
    }

    #[test]
    fn rule1_rejects_a_fold_beyond_sixty_degrees() {
        // 0.8 out of plane and 0.4 up: the new triangle's normal tilts ~63°.
        assert!(
            rules()
                .evaluate(U, V, Vec3::new(0.5, 0.4, 0.8), UP)
                .is_none()
        );
        assert!(
            rules()
                .evaluate(U, V, Vec3::new(0.5, 0.8, 0.4), UP)
                .is_some()
        );
    }

    #[test]
    fn rule2_rejects_too_close_and_too_far() {
        assert!(
            rules()
                .evaluate(U, V, Vec3::new(0.5, 0.3, 0.0), UP)
                .is_none()
        );
        assert!(
            rules()
                .evaluate(U, V, Vec3::new(0.5, 0.34, 0.0), UP)
                .is_some()
        );
        assert!(
            rules()
                .evaluate(U, V, Vec3::new(0.5, 3.1, 0.0), UP)
                .is_none()
        );
    }

    #[test]
    fn rule3_rejects_a_projection_beyond_the_edge() {
        assert!(
            rules()
                .evaluate(U, V, Vec3::new(-0.1, 0.8, 0.0), UP)
                .is_none()
        );
        assert!(
            rules()
                .evaluate(U, V, Vec3::new(1.1, 0.8, 0.0), UP)
                .is_none()
        );
        // A right angle (square grids) is not obtuse.
        assert!(
            rules()
                .evaluate(U, V, Vec3::new(0.0, 0.8, 0.0), UP)
                .is_some()
        );
    }

    #[test]
    fn a_candidate_by_an_end_of_a_long_edge_is_a_flat_move_only_under_the_relaxed_rules() {
        // A long edge across two scan lines 20 steps apart; the candidate is the next point
        // along the line from u: 0.05 edge lengths from the edge, under rule 2's bound.
        let (u, v) = (Vec3::ZERO, Vec3::new(0.0, 2.0, 0.0));
        let next = Vec3::new(-0.1, 0.0, 0.0);
        assert!(rules().evaluate(u, v, next, UP).is_none());
        let s = rules().relaxed().evaluate(u, v, next, UP).unwrap();
        assert_eq!(s.flat_at, Some(true));
        assert!(s.stretched);
        // By v, the same.
        let by_v = Vec3::new(-0.1, 2.0, 0.0);
        assert_eq!(
            rules().relaxed().evaluate(u, v, by_v, UP).unwrap().flat_at,
            Some(false)
        );
        // A point near the edge's middle is no flat move: its short edges are no shorter than
        // the other end's distance.
        assert!(
            rules()
                .relaxed()
                .evaluate(u, v, Vec3::new(-0.05, 1.0, 0.0), UP)
                .is_none()
        );
        // Nor one that folds past the stretched moves' bound.
        let lifted = Vec3::new(-0.1, 0.0, 0.05);
        assert!(rules().relaxed().evaluate(u, v, lifted, UP).is_none());
    }

    #[test]
    fn the_optimum_prefers_the_delaunay_point_then_the_flatter_one() {
        let r = rules();
        let near = r.evaluate(U, V, Vec3::new(0.5, 0.6, 0.0), UP).unwrap();
        let far = r.evaluate(U, V, Vec3::new(0.5, 1.5, 0.0), UP).unwrap();
        assert!(near.score > far.score);
        let flat = r.evaluate(U, V, Vec3::new(0.5, 0.8, 0.0), UP).unwrap();
        let tilted = r
            .evaluate(U, V, Vec3::new(0.5, 0.8 * 0.8, 0.8 * 0.6), UP)
            .unwrap();
        assert!(flat.score > tilted.score);
    }
}
