//! The statistics of a mesh as it stands ([`Summary`]): counts, angles and how it stopped.

use super::*;

impl Refiner {
    /// Statistics of the mesh as it stands.
    pub(crate) fn compute_summary(&self, stop: Stop) -> Summary {
        // The smallest angle from the largest radius-edge ratio (sin θ = 1 / (2 ratio)) and the
        // largest from the smallest cosine (law of cosines at the longest edge): one
        // trigonometric call at the end instead of three per triangle (atan2 is a software
        // routine in wasm).
        let mut max_ratio: f64 = 0.0;
        let mut min_cos: f64 = 1.0;
        let mut any = false;
        let mut bad = 0;
        // `assess`'s ratio (never above the shape's) against its bound (never below this).
        let lowest_bound = match self.params.interior {
            Some(InteriorBound::SegmentFree) => self.ratio_bound.min(1.0),
            _ => self.ratio_bound,
        };
        for t in self.mesh.triangles() {
            let [a, b, c] = self.mesh.tri_points(t);
            any = true;
            let s = tri_shape(a, b, c);
            max_ratio = max_ratio.max(s.ratio);
            let mut l = crate::geometry::edge_lengths2(a, b, c);
            l.sort_by(f64::total_cmp);
            let denom = 2.0 * (l[0] * l[1]).sqrt();
            if denom > 0.0 {
                min_cos = min_cos.min(((l[0] + l[1] - l[2]) / denom).clamp(-1.0, 1.0));
            } else {
                min_cos = -1.0;
            }
            // A triangle within the lowest ratio bound any rule applies (and its area bound)
            // is not bad: only the rest are assessed in full. (A relative margin: `assess`
            // computes its ratio otherwise and may round it up.)
            let may_be_bad = s.ratio * (1.0 + 1e-12) > lowest_bound
                || self.area_limit(t).is_some_and(|m| s.area > m)
                || self.exceeds_size(t);
            if may_be_bad && self.assess(t).is_some_and(|b| !b.soft) {
                bad += 1;
            }
        }
        let min_angle = if !any {
            0.0
        } else if max_ratio.is_finite() && max_ratio > 0.0 {
            (1.0 / (2.0 * max_ratio)).min(1.0).asin().to_degrees()
        } else {
            0.0
        };
        let max_angle = if any {
            min_cos.acos().to_degrees()
        } else {
            0.0
        };
        let vertices = self
            .mesh
            .vert_edge
            .iter()
            .filter(|&&e| e != EdgeId::NONE)
            .count();
        Summary {
            complete: matches!(stop, Stop::Converged) && bad == 0,
            stop,
            steps: self.steps,
            vertices,
            triangles: self.mesh.num_triangles(),
            steiner: self.steiner,
            rejected: self.rejected.len(),
            deleted: self.deleted,
            coarsened: self.coarsened,
            unsplittable: self.unsplittable,
            declined: self.declined_splits,
            bad_remaining: bad,
            min_angle,
            max_angle,
            size_floor: self.size_field.as_ref().map(|f| f.floor),
        }
    }
}
