//! Statistics of the mesh shown: counts, angles, a histogram, and why the triangles that
//! are still below the bound are there.

use refinery_engine::geometry::{angles_deg, min_angle_deg};
use refinery_engine::{Stop, Timeline};
use serde::Serialize;

/// Width of a histogram bin, in degrees.
pub const BIN: f64 = 5.0;

#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Stats {
    pub vertices: usize,
    pub triangles: usize,
    pub steiner: usize,
    pub rejected: usize,
    pub deleted: usize,
    pub min_angle: f64,
    pub max_angle: f64,
    /// Triangles by smallest angle, bins of [`BIN`] degrees from 0.
    pub histogram: Vec<usize>,
    /// Triangles whose smallest angle is below the bound.
    pub below_bound: usize,
    /// ... because that angle is an input angle between two segments (cannot improve).
    pub input_angle: usize,
    /// ... because the Terminator declined the split that would fix them (§6.3).
    pub declined: usize,
    /// ... because an element could not be split in double precision.
    pub precision: usize,
    /// ... because refinement has not got to them yet (or the budget stopped it).
    pub pending: usize,
    pub done: bool,
    pub stop: Option<String>,
}

impl Stats {
    /// One sentence on the triangles below the bound.
    pub fn why_line(&self) -> String {
        if self.below_bound == 0 {
            return "No triangle is below the angle bound.".into();
        }
        let mut parts = Vec::new();
        if self.input_angle > 0 {
            parts.push(format!("{} bear a small input angle", self.input_angle));
        }
        if self.declined > 0 {
            parts.push(format!(
                "{} were left by declined splits (Terminator)",
                self.declined
            ));
        }
        if self.precision > 0 {
            parts.push(format!("{} are at the limit of precision", self.precision));
        }
        if self.pending > 0 {
            parts.push(if self.done {
                format!("{} were left when the budget ran out", self.pending)
            } else {
                format!("{} are still queued", self.pending)
            });
        }
        format!(
            "{} triangles below the bound: {}.",
            self.below_bound,
            parts.join(", ")
        )
    }
}

/// Computes the statistics of the timeline's current state.
pub fn compute(t: &Timeline) -> Stats {
    let r = t.current();
    let m = r.mesh();
    let bound = r.params().min_angle;
    let mut s = Stats {
        histogram: vec![0; (60.0 / BIN) as usize + 1],
        min_angle: f64::INFINITY,
        ..Default::default()
    };
    let upto = (t.position() as usize).min(t.events().len());
    let events = &t.events()[..upto];
    let diagnoser = refinery_engine::diagnose::Diagnoser::new(events, upto);
    let mut below = refinery_engine::diagnose::BelowBound::default();
    for tr in m.triangles() {
        let [a, b, c] = m.tri_points(tr);
        let ang = angles_deg(a, b, c);
        let mn = min_angle_deg(a, b, c);
        s.min_angle = s.min_angle.min(mn);
        s.max_angle = ang.iter().copied().fold(s.max_angle, f64::max);
        let bin = ((mn / BIN) as usize).min(s.histogram.len() - 1);
        s.histogram[bin] += 1;
        if mn < bound - 1e-9 {
            below.add(&diagnoser.why(r, events, tr));
        }
    }
    s.below_bound = below.below_bound;
    s.input_angle = below.input_angle;
    s.declined = below.declined;
    s.precision = below.precision;
    s.pending = below.pending;
    if !s.min_angle.is_finite() {
        s.min_angle = 0.0;
    }
    s.vertices = m.num_live_vertices();
    s.triangles = m.num_triangles();
    s.steiner = r.steiner_count();
    s.rejected = r.rejected().len();
    s.deleted = r
        .vertex_infos()
        .iter()
        .filter(|v| v.deleted.is_some())
        .count();
    s.done = r.is_done();
    s.stop = r.summary().map(|x| match x.stop {
        Stop::Converged => "converged".to_string(),
        Stop::SteinerBudget => "Steiner budget".to_string(),
        Stop::PrecisionLimit => "precision limit".to_string(),
        Stop::StepLimit => "step limit".to_string(),
    });
    s
}
