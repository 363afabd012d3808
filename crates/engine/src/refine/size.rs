//! The size field's place in the refiner (beyond the paper): [`Params::size`] as parsed, or a
//! function of the caller's (the JavaScript API's callback), and the floor it stops at.

use super::*;
use crate::field::SizeField;

impl Refiner {
    /// A thousandth of the domain's bounding-box diagonal, or [`Params::size_floor`].
    pub(super) fn default_size_floor(&self) -> f64 {
        if let Some(f) = self.params.size_floor {
            return f;
        }
        let (mut lo, mut hi) = (
            Point::new(f64::INFINITY, f64::INFINITY),
            Point::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
        );
        for v in self.mesh.live_vertices() {
            let p = self.mesh.pt(v);
            lo = Point::new(lo.x.min(p.x), lo.y.min(p.y));
            hi = Point::new(hi.x.max(p.x), hi.y.max(p.y));
        }
        let d = (hi.x - lo.x).hypot(hi.y - lo.y);
        (d * 1e-3).max(self.floor * 4.0)
    }

    /// Sets the size field to `f(x, y)` (replacing [`Params::size`]'s), never followed below
    /// `floor` (`None`: [`Params::size_floor`] or a thousandth of the domain's diagonal). Call
    /// before the first step.
    pub fn set_size_field(&mut self, f: std::sync::Arc<crate::field::SizeFn>, floor: Option<f64>) {
        let floor = floor.unwrap_or_else(|| self.default_size_floor());
        self.size_field = Some(SizeField::new(f, floor));
    }

    /// The size field in use and its floor.
    pub fn size_field(&self) -> Option<&SizeField> {
        self.size_field.as_ref()
    }
}
