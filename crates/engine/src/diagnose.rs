//! One diagnosis of a mesh as it stands, for the Inspect tool, the statistics and the tests:
//! why a triangle is still below the angle bound (an input angle, a declined split, the
//! precision floor, the budget, or not reached yet), and the counts of each over the mesh.
//! The engine's [`crate::Summary`] counts the triangles `Refiner::assess` still calls bad.

use crate::mesh::{TriId, VertexId};
use crate::refine::Refiner;
use crate::trace::{Event, Stop, Unsplittable};
use serde::Serialize;
use std::collections::BTreeMap;

/// Why a triangle of the mesh is (still) below the bound.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum WhyBad {
    /// It meets the bounds.
    NotBad,
    /// Its small angle is an input angle between two segments: it cannot be improved (§6.2,
    /// Fig. A.1 Line 8).
    InputAngle,
    /// The Terminator declined the split its circumcenter asked for, at this step, because
    /// of these failed conditions (§6.3).
    Declined { step: u64, detail: String },
    /// It could not be split in double precision, at this step.
    Precision { step: u64 },
    /// The Steiner budget ended refinement first.
    Budget,
    /// Refinement has not reached it yet.
    Queued,
}

impl WhyBad {
    /// One sentence.
    pub fn describe(&self) -> String {
        match self {
            WhyBad::NotBad => "This triangle meets the bounds.".into(),
            WhyBad::InputAngle => "Its small angle is an input angle between two segments; no \
                                   refinement can improve it (§6.2)."
                .into(),
            WhyBad::Declined { step, detail } => {
                format!("The Terminator declined to split it at step {step}: {detail}")
            }
            WhyBad::Precision { step } => {
                format!("At step {step} it could not be split in double precision.")
            }
            WhyBad::Budget => "The Steiner budget ended refinement before it was split.".into(),
            WhyBad::Queued => "It is still in the queue: refinement has not reached it yet.".into(),
        }
    }
}

/// The events of a run up to a step, indexed for [`Diagnoser::why`].
#[derive(Clone, Debug, Default)]
pub struct Diagnoser {
    /// Triangles (sorted vertices) whose splits were all declined: the last such step.
    declined: BTreeMap<[VertexId; 3], (u64, usize)>,
    /// Triangles that could not be split in double precision: the last such step.
    precision: BTreeMap<[VertexId; 3], u64>,
}

fn sorted(mut t: [VertexId; 3]) -> [VertexId; 3] {
    t.sort_unstable();
    t
}

impl Diagnoser {
    /// Indexes `events[..upto]` (the steps taken so far).
    pub fn new(events: &[Event], upto: usize) -> Diagnoser {
        let mut d = Diagnoser::default();
        for (i, ev) in events[..upto.min(events.len())].iter().enumerate() {
            let step = i as u64 + 1;
            match ev {
                Event::DeclineSplit { tri, .. } => {
                    d.declined.insert(sorted(*tri), (step, i));
                }
                Event::Unsplittable {
                    what: Unsplittable::Triangle(tri),
                    ..
                } => {
                    d.precision.insert(sorted(*tri), step);
                }
                _ => {}
            }
        }
        d
    }

    /// Why triangle `t` of `r`'s mesh is bad (`events` are those indexed).
    pub fn why(&self, r: &Refiner, events: &[Event], t: TriId) -> WhyBad {
        let m = r.mesh();
        if !m.is_alive(t) {
            return WhyBad::NotBad;
        }
        let [a, b, c] = m.tri_points(t);
        let below = crate::geometry::min_angle_deg(a, b, c) < r.params().min_angle - 1e-9;
        let bad = r.assess(t).filter(|b| !b.soft);
        if !below && bad.is_none() {
            return WhyBad::NotBad;
        }
        // Below the angle bound yet not skinny by the engine's measure: its small angle is one
        // refinement leaves alone, an input angle (Fig. A.1 Line 8; §6.2).
        if below && bad.is_none_or(|b| b.too_large_only) {
            return WhyBad::InputAngle;
        }
        let key = sorted(m.triangle(t));
        if let Some(&(step, i)) = self.declined.get(&key) {
            return WhyBad::Declined {
                step,
                detail: events.get(i).map(|e| e.describe()).unwrap_or_default(),
            };
        }
        if let Some(&step) = self.precision.get(&key) {
            return WhyBad::Precision { step };
        }
        match r.summary().map(|s| s.stop) {
            Some(Stop::SteinerBudget) | Some(Stop::StepLimit) => WhyBad::Budget,
            _ => WhyBad::Queued,
        }
    }
}

/// Why triangle `t` of the current mesh is bad, from the events up to the current step.
pub fn why_bad(r: &Refiner, events: &[Event], t: TriId) -> WhyBad {
    let upto = (r.steps() as usize).min(events.len());
    Diagnoser::new(events, upto).why(r, &events[..upto], t)
}

/// The triangles below the angle bound, by cause.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize)]
pub struct BelowBound {
    pub below_bound: usize,
    pub input_angle: usize,
    pub declined: usize,
    pub precision: usize,
    /// Not reached yet, or left when the budget ran out.
    pub pending: usize,
}

impl BelowBound {
    /// Counts triangle `t` (call for every triangle below the bound).
    pub fn add(&mut self, why: &WhyBad) {
        self.below_bound += 1;
        match why {
            WhyBad::InputAngle => self.input_angle += 1,
            WhyBad::Declined { .. } => self.declined += 1,
            WhyBad::Precision { .. } => self.precision += 1,
            WhyBad::Budget | WhyBad::Queued | WhyBad::NotBad => self.pending += 1,
        }
    }
}
