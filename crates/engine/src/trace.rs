//! The event stream of a refinement.
//!
//! Every action of [`crate::Refiner::step`] is one [`Event`]; each names the pseudocode line of
//! Figs. A.1–A.2 it carries out and explains itself in a sentence. [`crate::Timeline`] records
//! them and keeps checkpoints so that stepping back is a restore plus a short replay.

use crate::geometry::Point;
use crate::mesh::VertexId;
use serde::{Deserialize, Serialize};

/// The vertex responsible for another's insertion (§3.3): a mesh vertex or a rejected one.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Parent {
    Vertex(VertexId),
    Rejected(u32),
}

/// A subsegment named by its segment and its two end vertices.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct SubsegRef {
    pub seg: u32,
    pub ends: [VertexId; 2],
}

/// Why a subsegment was split.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum SplitReason {
    /// A mesh vertex lies in its diametral circle (or lens).
    EncroachedByVertex(VertexId),
    /// A rejected circumcenter would have encroached upon it (Fig. A.1 Lines 18–25).
    EncroachedByRejected(u32),
    /// It is longer than any edge of a triangle that meets both the angle and the area
    /// bound, so it would be split anyway; split before the triangles are refined
    /// ([`crate::Params::presplit`]).
    TooLongForArea,
}

/// Where a subsegment was split.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum SplitKind {
    /// At its midpoint (bisection).
    #[default]
    Midpoint,
    /// On a concentric shell around an apex (§6.2, Fig. 25).
    Shell,
    /// Unevenly, so both pieces have legal lengths (§7.3, Fig. 36).
    RangeRestricted,
}

/// Why a subsegment split was declined.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum DeclineWhy {
    /// SPLITPERMITTED (Fig. A.2, Lines 27–35) returned false: `failed` lists the conditions
    /// A–F (§6.3) that were checked and did not hold; `r_min` is the shortest edge the split
    /// of the cluster would create (Line 32) and `d` what it was compared with (Line 19).
    Terminator {
        failed: String,
        r_min: f64,
        d: f64,
        apex: VertexId,
        cluster_angle: f64,
    },
    /// §7.2's second strategy: the new vertex's insertion radius `radius` (from its split
    /// point to the nearer end) would be below the triangle's shortest edge `shortest`.
    InteriorRadius { radius: f64, shortest: f64 },
    /// The subsegment may carry no new vertex ([`crate::Params::no_steiner`], Triangle's
    /// `-Y`/`-YY`): on the boundary (`boundary`) or on a segment (`segments`).
    NoSteiner { ban: crate::SteinerBan },
}

/// A subsegment a rejected circumcenter encroaches upon, left unsplit.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DeclinedSplit {
    pub subsegment: SubsegRef,
    pub why: DeclineWhy,
}

/// Something the engine declined to split because doubles cannot do it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Unsplittable {
    Subsegment(SubsegRef),
    Triangle([VertexId; 3]),
}

/// Why a refinement stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Stop {
    /// Both queues are empty: every triangle meets the bounds.
    Converged,
    /// The Steiner-vertex budget ran out.
    SteinerBudget,
    /// Both queues are empty, but some elements were declined at the limit of precision.
    PrecisionLimit,
    /// The safety limit on steps was reached.
    StepLimit,
}

impl Stop {
    pub fn describe(&self) -> &'static str {
        match self {
            Stop::Converged => "refinement completed: both queues are empty",
            Stop::SteinerBudget => {
                "stopped by the Steiner-vertex budget: refinement did not complete \
                 (raise the budget, or lower the angle bound)"
            }
            Stop::PrecisionLimit => {
                "stopped at the limit of double precision: some elements could not be split"
            }
            Stop::StepLimit => "stopped by the step limit: refinement did not complete",
        }
    }
}

/// Statistics of a finished refinement.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// True if refinement converged and no bad triangle remains.
    pub complete: bool,
    pub stop: Stop,
    pub steps: u64,
    pub vertices: usize,
    pub triangles: usize,
    pub steiner: usize,
    pub rejected: usize,
    pub deleted: usize,
    /// Vertices removed by coarsening, free or on segments ([`crate::Params::coarsen`]).
    #[serde(default)]
    pub coarsened: usize,
    pub unsplittable: usize,
    /// Subsegment splits declined by the Terminator or the interior bound (§6.3, §7.2).
    #[serde(default)]
    pub declined: usize,
    pub bad_remaining: usize,
    pub min_angle: f64,
    pub max_angle: f64,
    /// With a size field ([`crate::Params::size`] or a caller's function): the floor below
    /// which it was not followed (so that refinement ends; beyond the paper).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub size_floor: Option<f64>,
}

impl Summary {
    /// One line: how refinement ended and what is left.
    pub fn outcome(&self) -> String {
        let mut s = self.stop.describe().to_string();
        if self.bad_remaining == 0 {
            if self.stop == Stop::Converged {
                s.push_str("; every triangle meets the bounds");
            }
        } else {
            s.push_str(&format!(
                "; {} triangle{} below the bound remain",
                self.bad_remaining,
                if self.bad_remaining == 1 { "" } else { "s" }
            ));
            if self.declined > 0 {
                s.push_str(&format!(
                    " ({} subsegment split{} declined near small input angles)",
                    self.declined,
                    if self.declined == 1 { "" } else { "s" }
                ));
            }
        }
        if let Some(f) = self.size_floor {
            // Four significant digits.
            let digits = (3 - f.abs().log10().floor() as i32).clamp(0, 17) as usize;
            s.push_str(&format!(
                "; the size field is followed down to {f:.digits$} (its floor)"
            ));
        }
        s
    }
}

/// One action of the refinement.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Event {
    /// An encroached subsegment was split at its midpoint (Fig. A.2, Lines 39–49).
    SplitSubsegment {
        subsegment: SubsegRef,
        at: Point,
        vertex: VertexId,
        /// Where on the subsegment: midpoint, concentric shell (§6.2), range-restricted (§7.3).
        #[serde(default)]
        how: SplitKind,
        reason: SplitReason,
        /// Insertion radius of the new vertex.
        radius: f64,
        /// The triangles the new vertex replaced (its Bowyer–Watson cavity).
        cavity: Vec<[VertexId; 3]>,
    },
    /// A bad triangle's circumcenter was inserted (Fig. A.1, Lines 13–17).
    InsertCircumcenter {
        tri: [VertexId; 3],
        at: Point,
        vertex: VertexId,
        ratio: f64,
        too_large_only: bool,
        radius: f64,
        cavity: Vec<[VertexId; 3]>,
        /// The point is Üngör's off-center rather than the circumcenter.
        #[serde(default)]
        offcenter: bool,
    },
    /// A bad triangle's circumcenter encroaches upon subsegments, so it was rejected and those
    /// subsegments queued for splitting (Fig. A.1, Lines 18–25).
    RejectCircumcenter {
        tri: [VertexId; 3],
        at: Point,
        rejected: u32,
        ratio: f64,
        encroached: Vec<SubsegRef>,
        /// Encroached subsegments whose split was declined (the others are queued).
        #[serde(default)]
        declined: Vec<DeclinedSplit>,
    },
    /// A bad triangle's circumcenter encroaches, but every split it asks for was declined
    /// (the Terminator's SPLITPERMITTED, Fig. A.1 Lines 19–24, or §7.2's radius guard): the
    /// circumcenter is rejected, nothing is split, and the triangle is not tried again.
    DeclineSplit {
        tri: [VertexId; 3],
        at: Point,
        rejected: u32,
        ratio: f64,
        declined: Vec<DeclinedSplit>,
    },
    /// Corner-lopping (§6.1, Fig. 22): the lopped corner at input vertex `apex` is filled
    /// with a fan of triangles around it.
    FillCorner {
        apex: VertexId,
        at: Point,
        triangles: usize,
    },
    /// A free vertex in the diametral circle of a subsegment about to be split was deleted
    /// (§4.1, §6.4; Fig. A.2, Line 40).
    DeleteVertex {
        vertex: VertexId,
        at: Point,
        subsegment: SubsegRef,
    },
    /// Coarsening ([`crate::Params::coarsen`], beyond the paper): with both queues empty, a free
    /// vertex, or a vertex refinement put inside a segment (its two subsegments joined), was
    /// removed because every triangle of its re-triangulated star meets the bounds and no
    /// subsegment there becomes encroached. `cavity`: the triangles it had.
    Coarsen {
        vertex: VertexId,
        at: Point,
        cavity: Vec<[VertexId; 3]>,
    },
    /// An element could not be split in double precision; it stays as it is.
    Unsplittable { what: Unsplittable, why: String },
    /// Refinement ended (Fig. A.1, Line 26).
    Finished(Summary),
}

fn tri_name(t: &[VertexId; 3]) -> String {
    format!("{}–{}–{}", t[0], t[1], t[2])
}

fn seg_name(s: &SubsegRef) -> String {
    format!("{}–{}", s.ends[0], s.ends[1])
}

impl Event {
    /// The line of the pseudocode (Figs. A.1–A.2) this event carries out.
    pub fn pseudocode_line(&self) -> &'static str {
        match self {
            Event::SplitSubsegment { .. } => "Fig. A.2, lines 39–49",
            Event::InsertCircumcenter { .. } => "Fig. A.1, lines 13–17",
            Event::RejectCircumcenter { .. } => "Fig. A.1, lines 18–25",
            Event::DeleteVertex { .. } => "Fig. A.2, line 40",
            Event::DeclineSplit { .. } => {
                "Fig. A.1, lines 19–22 (SPLITPERMITTED, Fig. A.2 lines 27–35)"
            }
            Event::FillCorner { .. } => "§6.1 (corner-lopping; not in the pseudocode)",
            Event::Coarsen { .. } => "(coarsening, after Fig. A.1's loop; not in the pseudocode)",
            Event::Unsplittable { .. } => "(precision limit; not in the pseudocode)",
            Event::Finished(_) => "Fig. A.1, line 26",
        }
    }

    /// A short name of the kind of event.
    pub fn kind(&self) -> &'static str {
        match self {
            Event::SplitSubsegment { .. } => "split",
            Event::InsertCircumcenter { .. } => "insert",
            Event::RejectCircumcenter { .. } => "reject",
            Event::DeleteVertex { .. } => "delete",
            Event::DeclineSplit { .. } => "decline",
            Event::FillCorner { .. } => "fill",
            Event::Coarsen { .. } => "coarsen",
            Event::Unsplittable { .. } => "unsplittable",
            Event::Finished(_) => "finished",
        }
    }

    /// One sentence explaining the event.
    pub fn describe(&self) -> String {
        match self {
            Event::SplitSubsegment {
                subsegment,
                vertex,
                reason,
                how,
                ..
            } => {
                let place = match how {
                    SplitKind::Shell => "on a concentric shell around its apex",
                    SplitKind::RangeRestricted => "unevenly, to keep both lengths legal (§7.3)",
                    SplitKind::Midpoint => "at its midpoint",
                };
                let why = match reason {
                    SplitReason::EncroachedByVertex(v) => {
                        format!("vertex {v} encroaches upon it")
                    }
                    SplitReason::EncroachedByRejected(r) => {
                        format!("rejected circumcenter r{r} would encroach upon it")
                    }
                    SplitReason::TooLongForArea => {
                        "it is longer than a triangle meeting the angle and area bounds can \
                         have beside it"
                            .to_string()
                    }
                };
                format!(
                    "Subsegment {} split {place} (new vertex {vertex}): {why}.",
                    seg_name(subsegment)
                )
            }
            Event::InsertCircumcenter {
                tri,
                vertex,
                ratio,
                too_large_only,
                cavity,
                ..
            } => {
                let why = if *too_large_only {
                    "it is too large".to_string()
                } else {
                    format!("its radius-edge ratio is {ratio:.3}")
                };
                format!(
                    "Circumcenter of triangle {} inserted as vertex {vertex} ({why}); \
                     its cavity had {} triangles.",
                    tri_name(tri),
                    cavity.len()
                )
            }
            Event::RejectCircumcenter {
                tri,
                encroached,
                declined,
                ..
            } => {
                let split: Vec<String> = encroached
                    .iter()
                    .filter(|s| !declined.iter().any(|d| d.subsegment == **s))
                    .map(seg_name)
                    .collect();
                let mut text = format!(
                    "Circumcenter of triangle {} rejected: it encroaches upon subsegment{} {}, \
                     which {} split instead.",
                    tri_name(tri),
                    if split.len() == 1 { "" } else { "s" },
                    split.join(", "),
                    if split.len() == 1 { "is" } else { "are" }
                );
                for d in declined {
                    text.push(' ');
                    text.push_str(&describe_decline(d));
                }
                text
            }
            Event::DeclineSplit { tri, declined, .. } => {
                let mut text = format!(
                    "Circumcenter of triangle {} rejected, and the split it asks for declined; \
                     the triangle is not tried again.",
                    tri_name(tri)
                );
                for d in declined {
                    text.push(' ');
                    text.push_str(&describe_decline(d));
                }
                text
            }
            Event::FillCorner {
                apex, triangles, ..
            } => format!(
                "Lopped corner at input vertex {apex} filled with a fan of {triangles} triangles (§6.1)."
            ),
            Event::DeleteVertex {
                vertex, subsegment, ..
            } => format!(
                "Free vertex {vertex} deleted: it lies in the diametral circle of subsegment {}, \
                 which is about to be split.",
                seg_name(subsegment)
            ),
            Event::Coarsen { vertex, cavity, .. } => {
                // A star open on the domain's boundary (a corner of the star in one of its
                // triangles only, besides the vertex) loses one triangle, a closed one two.
                let mut seen: Vec<(VertexId, u32)> = Vec::with_capacity(2 * cavity.len());
                for &w in cavity.iter().flatten().filter(|&&w| w != *vertex) {
                    match seen.iter_mut().find(|(x, _)| *x == w) {
                        Some((_, c)) => *c += 1,
                        None => seen.push((w, 1)),
                    }
                }
                let open = seen.iter().any(|&(_, c)| c == 1);
                format!(
                    "Vertex {vertex} removed (coarsening): its star of {} triangles, \
                     re-triangulated without it, has {} that all meet the bounds.",
                    cavity.len(),
                    cavity.len().saturating_sub(if open { 1 } else { 2 })
                )
            }
            Event::Unsplittable { what, why } => match what {
                Unsplittable::Subsegment(s) => {
                    format!("Subsegment {} left unsplit: {why}.", seg_name(s))
                }
                Unsplittable::Triangle(t) => {
                    format!("Triangle {} left unsplit: {why}.", tri_name(t))
                }
            },
            Event::Finished(s) => format!(
                "Finished after {} steps: {} triangles, {} Steiner vertices, angles {:.2}°–{:.2}°; {}.",
                s.steps,
                s.triangles,
                s.steiner,
                s.min_angle,
                s.max_angle,
                s.outcome()
            ),
        }
    }
}

fn describe_decline(d: &DeclinedSplit) -> String {
    match &d.why {
        DeclineWhy::Terminator {
            failed,
            r_min,
            d: dd,
            apex,
            cluster_angle,
        } => format!(
            "Subsegment {} not split: it is in the cluster at vertex {apex} (smallest angle \
             {cluster_angle:.2}°), splitting it would make an edge of {r_min:.4} < d = {dd:.4}, \
             and conditions {} fail (SPLITPERMITTED).",
            seg_name(&d.subsegment),
            failed
                .chars()
                .map(String::from)
                .collect::<Vec<_>>()
                .join(", ")
        ),
        DeclineWhy::InteriorRadius { radius, shortest } => format!(
            "Subsegment {} not split: the new vertex's insertion radius {radius:.4} would be \
             below the triangle's shortest edge {shortest:.4} (§7.2).",
            seg_name(&d.subsegment)
        ),
        DeclineWhy::NoSteiner { ban } => format!(
            "Subsegment {} not split: no Steiner vertex may go on {} (no-steiner={ban}).",
            seg_name(&d.subsegment),
            match ban {
                crate::SteinerBan::Boundary => "the boundary",
                _ => "a segment",
            }
        ),
    }
}
