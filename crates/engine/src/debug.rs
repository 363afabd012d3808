//! The refinement debugger's questions, answered from the engine's state and event stream:
//! breakpoints, the insertion-radius flow graph (Figs. 13, 17, 35), a vertex's ancestry
//! (Fig. 11), and why a triangle of the mesh is still bad.

use crate::mesh::VertexId;
use crate::refine::{Refiner, VertexKind};
use crate::trace::{Event, Parent};
use serde::{Deserialize, Serialize};

/// A condition to stop at.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Breakpoint {
    /// A circumcenter is rejected (Fig. A.1, Lines 18–25).
    Rejected,
    /// A subsegment is split: any (`None`) or one of segment `Some(s)`.
    Split(Option<u32>),
    /// A free vertex is deleted (Line 40 with lenses and Chew's rule), or a vertex by coarsening.
    Deleted,
    /// The Terminator (or the interior bound) declines a split.
    Declined,
    /// A vertex is inserted with an insertion radius below this value.
    RadiusBelow(f64),
    /// A vertex is inserted with an insertion radius below its parent's.
    RadiusBelowParent,
    /// Step N is reached.
    AtStep(u64),
    /// The event touches the disk of radius `r` around (`x`, `y`): its point (new, rejected or
    /// deleted vertex) lies in it, or a triangle it replaced has a corner in it.
    Near { x: f64, y: f64, r: f64 },
}

impl Breakpoint {
    /// Does the event of step `step` (already applied to `r`) hit this breakpoint?
    pub fn hit(&self, r: &Refiner, step: u64, ev: &Event) -> bool {
        match *self {
            Breakpoint::Rejected => matches!(ev, Event::RejectCircumcenter { .. }),
            Breakpoint::Split(which) => match ev {
                Event::SplitSubsegment { subsegment, .. } => {
                    which.is_none_or(|s| s == subsegment.seg)
                }
                _ => false,
            },
            Breakpoint::Deleted => matches!(ev, Event::DeleteVertex { .. } | Event::Coarsen { .. }),
            Breakpoint::Declined => match ev {
                Event::DeclineSplit { .. } => true,
                Event::RejectCircumcenter { declined, .. } => !declined.is_empty(),
                _ => false,
            },
            Breakpoint::RadiusBelow(x) => inserted_radius(ev).is_some_and(|(_, rv)| rv < x),
            Breakpoint::RadiusBelowParent => inserted_radius(ev)
                .is_some_and(|(v, rv)| parent_radius(r, v).is_some_and(|rp| rv < rp)),
            Breakpoint::AtStep(n) => step >= n,
            Breakpoint::Near { x, y, r: rad } => {
                let c = crate::geometry::Point::new(x, y);
                let inside = |p: crate::geometry::Point| p.dist(c) <= rad;
                let (at, cavity): (Option<crate::geometry::Point>, &[[VertexId; 3]]) = match ev {
                    Event::SplitSubsegment { at, cavity, .. }
                    | Event::InsertCircumcenter { at, cavity, .. } => (Some(*at), cavity),
                    Event::RejectCircumcenter { at, .. }
                    | Event::DeclineSplit { at, .. }
                    | Event::DeleteVertex { at, .. }
                    | Event::FillCorner { at, .. } => (Some(*at), &[]),
                    Event::Coarsen { at, cavity, .. } => (Some(*at), cavity),
                    _ => (None, &[]),
                };
                at.is_some_and(inside)
                    || cavity
                        .iter()
                        .flatten()
                        .any(|&v| r.mesh().points.get(v.index()).is_some_and(|&p| inside(p)))
            }
        }
    }
}

/// The vertex an event inserted and its insertion radius.
pub fn inserted_radius(ev: &Event) -> Option<(VertexId, f64)> {
    match ev {
        Event::SplitSubsegment { vertex, radius, .. }
        | Event::InsertCircumcenter { vertex, radius, .. } => Some((*vertex, *radius)),
        _ => None,
    }
}

/// The insertion radius of `v`'s parent (a mesh vertex or a rejected circumcenter).
pub fn parent_radius(r: &Refiner, v: VertexId) -> Option<f64> {
    match r.vertex_infos().get(v.index())?.parent? {
        Parent::Vertex(p) => r.vertex_infos().get(p.index()).map(|i| i.radius),
        Parent::Rejected(q) => r.rejected().get(q as usize).map(|x| x.radius),
    }
}

/// The kind of a parent: a rejected circumcenter counts as a free vertex (it was one, in
/// waiting), as in the flow graphs of §3.3.
pub fn parent_kind(r: &Refiner, p: Parent) -> Option<VertexKind> {
    match p {
        Parent::Vertex(v) => r.vertex_infos().get(v.index()).map(|i| i.kind),
        Parent::Rejected(_) => Some(VertexKind::Free),
    }
}

/// One arrow of the flow graph: parents of one kind siring children of another.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Arrow {
    pub count: usize,
    /// Smallest and median of r_child / r_parent.
    pub min_ratio: f64,
    pub median_ratio: f64,
}

/// The insertion-radius flow graph observed so far: `arrows[parent][child]` with the kinds
/// indexed Input = 0, Segment = 1, Free = 2.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct FlowGraph {
    pub arrows: [[Arrow; 3]; 3],
    /// Cycles (as kind sequences) whose product of smallest ratios is below one: the
    /// diminishing spirals of §6.2 happening.
    pub diminishing: Vec<Vec<usize>>,
}

pub fn kind_index(k: VertexKind) -> usize {
    match k {
        VertexKind::Input => 0,
        VertexKind::Segment => 1,
        VertexKind::Free => 2,
    }
}

/// The paper's worst-case multiplier for an arrow (Figs. 13, 17): any → free ×B (Lemma 3);
/// free → segment ×1/√2 (circles, Lemma 3; ×√3/2 with lenses, §6.4; ×cos θ for Chew,
/// Lemma 5, and for the bound lens with θ capped at 45°); segment → segment ×1/(2 cos α) for α ≥ 45° or ×sin α for α ≤ 45° (Lemma 3, α
/// the angle between the segments); input → segment: r ≥ lfs (Lemma 3's first case).
pub fn paper_multiplier(parent: usize, child: usize, r: &Refiner) -> Option<String> {
    use crate::geometry::Encroachment;
    match (parent, child) {
        (2, 2) | (1, 2) | (0, 2) => Some(format!("×B = {:.3}", r.ratio_bound())),
        (2, 1) => Some(match r.params().encroachment {
            Encroachment::DiametralCircle | Encroachment::OpenCircle => "×1/√2".to_string(),
            Encroachment::DiametralLens => "×√3/2".to_string(),
            // The lens of 180° − 2θ': a midpoint's radius is at least cos θ' of its free
            // parent's (θ' = θ up to 45°, where the lens is the diametral circle: ×1/√2).
            Encroachment::BoundLens => {
                let t = crate::geometry::lens_theta(r.params().min_angle);
                format!("×cos θ = {:.3}", t.to_radians().cos())
            }
            Encroachment::Chew => "×cos θ".to_string(),
        }),
        (1, 1) => Some("×1/(2 cos α) (α ≥ 45°), ×sin α (α ≤ 45°)".to_string()),
        (0, 1) => Some("r ≥ lfs".to_string()),
        _ => None,
    }
}

/// The flow graph of every vertex inserted so far.
pub fn flow_graph(r: &Refiner) -> FlowGraph {
    let mut ratios: [[Vec<f64>; 3]; 3] = Default::default();
    for (v, info) in r.vertex_infos().iter().enumerate() {
        let Some(p) = info.parent else { continue };
        let (Some(pk), Some(rp)) = (parent_kind(r, p), parent_radius(r, VertexId::from_index(v)))
        else {
            continue;
        };
        if rp > 0.0 && rp.is_finite() && info.radius.is_finite() {
            ratios[kind_index(pk)][kind_index(info.kind)].push(info.radius / rp);
        }
    }
    let mut g = FlowGraph::default();
    for (i, row) in ratios.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            if v.is_empty() {
                continue;
            }
            v.sort_by(f64::total_cmp);
            g.arrows[i][j] = Arrow {
                count: v.len(),
                min_ratio: v[0],
                median_ratio: v[v.len() / 2],
            };
        }
    }
    // Cycles of length one and two among segment (1) and free (2) vertices.
    let a = |i: usize, j: usize| &g.arrows[i][j];
    let mut dim = Vec::new();
    for i in [1usize, 2] {
        if a(i, i).count > 0 && a(i, i).min_ratio < 1.0 {
            dim.push(vec![i, i]);
        }
    }
    if a(1, 2).count > 0 && a(2, 1).count > 0 && a(1, 2).min_ratio * a(2, 1).min_ratio < 1.0 {
        dim.push(vec![1, 2, 1]);
    }
    g.diminishing = dim;
    g
}

/// The chain of parents of `v` back to an input vertex (Fig. 11), nearest first. Rejected
/// circumcenters appear as `Parent::Rejected`.
pub fn ancestry(r: &Refiner, v: VertexId) -> Vec<Parent> {
    let mut out = Vec::new();
    let mut cur = r.vertex_infos().get(v.index()).and_then(|i| i.parent);
    let limit = r.vertex_infos().len() + r.rejected().len() + 1;
    while let Some(p) = cur {
        if out.len() > limit {
            break;
        }
        out.push(p);
        cur = match p {
            Parent::Vertex(q) => r.vertex_infos().get(q.index()).and_then(|i| i.parent),
            Parent::Rejected(q) => r.rejected().get(q as usize).and_then(|x| x.parent),
        };
    }
    out
}

pub use crate::diagnose::{why_bad, WhyBad};

#[cfg(test)]
mod multiplier_test {
    use super::*;
    use crate::geometry::Encroachment;
    use crate::{Params, Refiner};

    #[test]
    fn the_bound_lens_multiplier_is_cos_of_the_capped_angle() {
        let p = crate::pslg::Pslg::unit_square();
        for (theta, want) in [
            (30.0, "×cos θ = 0.866"),
            (40.0, "×cos θ = 0.766"),
            (50.0, "×cos θ = 0.707"),
        ] {
            let r = Refiner::new(
                &p,
                Params {
                    min_angle: theta,
                    encroachment: Encroachment::BoundLens,
                    ..Params::default()
                },
            )
            .expect("valid");
            assert_eq!(
                paper_multiplier(2, 1, &r).as_deref(),
                Some(want),
                "θ = {theta}"
            );
        }
    }
}
