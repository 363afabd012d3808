//! Prediction exercises (issue #19): a widget in `exercise` mode plays until the next event of
//! a chosen kind, stops *before* showing it and asks the student to predict it; the answer is
//! judged against the event the engine is about to report, then the event is shown.
//!
//! The kinds follow the decisions of Appendix A:
//! - [`Kind::NextPoint`] — where the next vertex goes: a bad triangle's circumcenter or
//!   off-center (Fig. A.1 Lines 13–17) or a subsegment's split point, its midpoint, a
//!   concentric shell (§6.2) or a §7.3 length (Fig. A.2 Lines 39–49);
//! - [`Kind::Encroached`] — which subsegment is split next (Lines 36–49): any subsegment the
//!   cascade is about to split is right (the queue of encroached subsegments, and those
//!   encroached upon right now);
//! - [`Kind::AcceptOrReject`] — will this circumcenter be inserted, or rejected because it
//!   encroaches upon a subsegment (Lines 18–25, the Terminator's declines included)?
//!
//! The questions come from the event stream only: the app never decides anything here.

use refinery_engine::trace::SplitKind;
use refinery_engine::{Event, Point, Refiner, VertexId};
use serde::{Deserialize, Serialize};
use std::collections::BTreeSet;

/// A kind of question.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Kind {
    NextPoint,
    Encroached,
    AcceptOrReject,
}

impl Kind {
    pub const ALL: [Kind; 3] = [Kind::NextPoint, Kind::Encroached, Kind::AcceptOrReject];

    /// The name in `data-exercise` and in the state export.
    pub fn name(self) -> &'static str {
        match self {
            Kind::NextPoint => "next-point",
            Kind::Encroached => "encroached",
            Kind::AcceptOrReject => "accept-or-reject",
        }
    }

    /// `all` (or empty), or a comma-separated list of kinds.
    pub fn parse_list(s: &str) -> Result<Vec<Kind>, String> {
        let s = s.trim();
        if s.is_empty() || s == "all" {
            return Ok(Kind::ALL.to_vec());
        }
        let mut out = Vec::new();
        for part in s.split(',').map(str::trim).filter(|p| !p.is_empty()) {
            let k = Kind::ALL
                .into_iter()
                .find(|k| k.name() == part)
                .ok_or_else(|| {
                    format!(
                        "exercise: \"{part}\" (one of all, {})",
                        Kind::ALL.map(Kind::name).join(", ")
                    )
                })?;
            if !out.contains(&k) {
                out.push(k);
            }
        }
        Ok(out)
    }
}

/// A student's answer.
#[derive(Clone, Debug, PartialEq)]
pub enum Answer {
    /// A point in the input's coordinates (`{x, y}`).
    Point(Point),
    /// A subsegment by its two vertex ids (`{segment: [a, b]}`).
    Segment([VertexId; 2]),
    Accept,
    Reject,
}

impl Answer {
    /// `{x, y}`, `{segment: [a, b]}`, `"accept"` or `"reject"`.
    pub fn from_json(v: &serde_json::Value) -> Result<Answer, String> {
        if let Some(s) = v.as_str() {
            return match s.trim() {
                "accept" => Ok(Answer::Accept),
                "reject" => Ok(Answer::Reject),
                x => Err(format!(
                    "answer: \"{x}\" (\"accept\", \"reject\", {{x, y}} or {{segment: [a, b]}})"
                )),
            };
        }
        if let Some(seg) = v.get("segment") {
            let ids: Vec<u32> = seg
                .as_array()
                .map(|a| {
                    a.iter()
                        .filter_map(|x| x.as_u64().and_then(|n| u32::try_from(n).ok()))
                        .collect()
                })
                .unwrap_or_default();
            return match ids[..] {
                [a, b] => Ok(Answer::Segment([VertexId(a), VertexId(b)])),
                _ => Err("answer: segment must be two vertex ids [a, b]".into()),
            };
        }
        match (
            v.get("x").and_then(|x| x.as_f64()),
            v.get("y").and_then(|y| y.as_f64()),
        ) {
            (Some(x), Some(y)) if x.is_finite() && y.is_finite() => {
                Ok(Answer::Point(Point::new(x, y)))
            }
            _ => Err("answer: expected {x, y}, {segment: [a, b]}, \"accept\" or \"reject\"".into()),
        }
    }
}

/// What the right answer is.
#[derive(Clone, Debug, PartialEq)]
enum Expected {
    /// Within `tol` of `at`.
    Point {
        at: Point,
        tol: f64,
        what: String,
    },
    /// Any of these subsegments (ends sorted).
    Segments(Vec<[VertexId; 2]>),
    Inserted(bool),
}

/// A question about the event of `step`, asked before it is shown.
#[derive(Clone, Debug, PartialEq)]
pub struct Question {
    pub kind: Kind,
    /// The step whose event the question is about.
    pub step: u64,
    pub prompt: String,
    /// Drawn while the question waits: the triangle it is about and the point (for
    /// accept-or-reject, the circumcenter in question).
    pub triangle: Option<[VertexId; 3]>,
    pub point: Option<Point>,
    expected: Expected,
}

impl Question {
    /// The answer's tolerance, for a point question (input units).
    pub fn tolerance(&self) -> Option<f64> {
        match &self.expected {
            Expected::Point { tol, .. } => Some(*tol),
            _ => None,
        }
    }
}

/// How an answer was judged.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Outcome {
    pub kind: Kind,
    pub step: u64,
    pub correct: bool,
    pub feedback: String,
}

/// The tolerance of a point answer, relative to the local edge length.
pub const POINT_TOLERANCE: f64 = 0.2;

fn sorted(e: [VertexId; 2]) -> [VertexId; 2] {
    [e[0].min(e[1]), e[0].max(e[1])]
}

fn shortest_edge(r: &Refiner, t: &[VertexId; 3]) -> f64 {
    let m = r.mesh();
    let p = t.map(|v| m.pt(v));
    p[0].dist(p[1]).min(p[1].dist(p[2])).min(p[2].dist(p[0]))
}

/// The exercise of one widget: its kinds, the score and the question waiting, if any.
#[derive(Clone, Debug, Default)]
pub struct Exercise {
    pub kinds: Vec<Kind>,
    /// At most this many questions (`data-questions`).
    pub max: Option<u32>,
    pub asked: u32,
    pub correct: u32,
    pub awaiting: Option<Question>,
    pub last: Option<Outcome>,
    /// Steps already asked about: never asked twice (so stepping back and forth keeps the
    /// score as it is).
    asked_steps: BTreeSet<u64>,
}

impl Exercise {
    pub fn new(kinds: Vec<Kind>, max: Option<u32>) -> Exercise {
        Exercise {
            kinds,
            max,
            ..Default::default()
        }
    }

    /// No more questions (the cap is reached).
    pub fn finished(&self) -> bool {
        self.max.is_some_and(|m| self.asked >= m)
    }

    /// Was the event of `step` asked about already?
    pub fn asked_about(&self, step: u64) -> bool {
        self.asked_steps.contains(&step)
    }

    /// Could one of the chosen kinds ask about `event` (by its kind alone)?
    pub fn may_ask(&self, event: &Event) -> bool {
        self.kinds.iter().any(|k| match k {
            Kind::NextPoint => matches!(
                event,
                Event::InsertCircumcenter { .. } | Event::SplitSubsegment { .. }
            ),
            Kind::Encroached => matches!(
                event,
                Event::SplitSubsegment { .. } | Event::DeleteVertex { .. }
            ),
            Kind::AcceptOrReject => matches!(
                event,
                Event::InsertCircumcenter { .. }
                    | Event::RejectCircumcenter { .. }
                    | Event::DeclineSplit { .. }
            ),
        })
    }

    /// May the player take step `step` now? If the event of that step calls for a question,
    /// the question is set and the answer is false.
    ///
    /// `r` is the refiner before the step, `prev` the event shown now, `next` the event the
    /// step will report.
    pub fn gate(&mut self, r: &Refiner, prev: Option<&Event>, next: &Event, step: u64) -> bool {
        if self.awaiting.is_some() {
            return false;
        }
        if self.finished() || self.asked_steps.contains(&step) {
            return true;
        }
        match self.question_for(r, prev, next, step) {
            Some(q) => {
                self.awaiting = Some(q);
                false
            }
            None => true,
        }
    }

    /// The question the event `next` of `step` calls for, if any of the chosen kinds fits.
    /// With several kinds that fit, they take turns.
    pub fn question_for(
        &self,
        r: &Refiner,
        prev: Option<&Event>,
        next: &Event,
        step: u64,
    ) -> Option<Question> {
        let fits: Vec<Kind> = self
            .kinds
            .iter()
            .copied()
            .filter(|k| self.make(*k, r, prev, next, step).is_some())
            .collect();
        if fits.is_empty() {
            return None;
        }
        let k = fits[self.asked as usize % fits.len()];
        self.make(k, r, prev, next, step)
    }

    fn make(
        &self,
        kind: Kind,
        r: &Refiner,
        prev: Option<&Event>,
        next: &Event,
        step: u64,
    ) -> Option<Question> {
        let q = |prompt: String, triangle, point, expected| Question {
            kind,
            step,
            prompt,
            triangle,
            point,
            expected,
        };
        match (kind, next) {
            (
                Kind::NextPoint,
                Event::InsertCircumcenter {
                    tri, at, offcenter, ..
                },
            ) => {
                let what = if *offcenter {
                    "the off-center (Üngör)"
                } else {
                    "the circumcenter"
                };
                Some(q(
                    "Click where the next vertex will be inserted (this triangle is bad).".into(),
                    Some(*tri),
                    None,
                    Expected::Point {
                        at: *at,
                        tol: POINT_TOLERANCE * shortest_edge(r, tri),
                        what: what.into(),
                    },
                ))
            }
            (
                Kind::NextPoint,
                Event::SplitSubsegment {
                    subsegment,
                    at,
                    how,
                    ..
                },
            ) if !matches!(prev, Some(Event::DeleteVertex { .. })) => {
                let m = r.mesh();
                let len = m.pt(subsegment.ends[0]).dist(m.pt(subsegment.ends[1]));
                let what = match how {
                    SplitKind::Midpoint => "the midpoint of an encroached subsegment",
                    SplitKind::Shell => {
                        "a concentric-shell split point of an encroached subsegment (§6.2)"
                    }
                    SplitKind::RangeRestricted => {
                        "the split point of an encroached subsegment (§7.3)"
                    }
                };
                Some(q(
                    "Click where the next vertex will be inserted.".into(),
                    None,
                    None,
                    Expected::Point {
                        at: *at,
                        tol: POINT_TOLERANCE / 2.0 * len,
                        what: what.into(),
                    },
                ))
            }
            (Kind::Encroached, Event::SplitSubsegment { subsegment, .. })
            | (Kind::Encroached, Event::DeleteVertex { subsegment, .. })
                if !matches!(prev, Some(Event::DeleteVertex { .. })) =>
            {
                let mut right: Vec<[VertexId; 2]> = vec![sorted(subsegment.ends)];
                right.extend(r.seg_queue().map(|s| sorted(s.ends)));
                right.extend(r.encroached_subsegments().iter().map(|s| sorted(s.ends)));
                right.sort_unstable();
                right.dedup();
                Some(q(
                    "Which subsegment will be split next? Click it.".into(),
                    None,
                    None,
                    Expected::Segments(right),
                ))
            }
            (Kind::AcceptOrReject, Event::InsertCircumcenter { tri, at, .. })
            | (Kind::AcceptOrReject, Event::RejectCircumcenter { tri, at, .. })
            | (Kind::AcceptOrReject, Event::DeclineSplit { tri, at, .. }) => Some(q(
                "Will this triangle's new vertex be inserted, or rejected because it encroaches \
                 upon a subsegment?"
                    .into(),
                Some(*tri),
                Some(*at),
                Expected::Inserted(matches!(next, Event::InsertCircumcenter { .. })),
            )),
            _ => None,
        }
    }

    /// Judges `a` against the question waiting; the score counts it and the question is
    /// cleared (the caller then shows the event). An answer of the wrong form is an error and
    /// counts for nothing.
    pub fn answer(&mut self, a: &Answer, why: &str) -> Result<Outcome, String> {
        let q = self
            .awaiting
            .as_ref()
            .ok_or("no question is waiting for an answer")?;
        let (correct, feedback) = match (&q.expected, a) {
            (Expected::Point { at, tol, what }, Answer::Point(p)) => {
                let d = p.dist(*at);
                if d <= *tol {
                    (
                        true,
                        format!("Right: {what}, at ({:.4}, {:.4}).", at.x, at.y),
                    )
                } else {
                    (
                        false,
                        format!(
                            "Not there: {what} is at ({:.4}, {:.4}), {d:.3} from your point.",
                            at.x, at.y
                        ),
                    )
                }
            }
            (Expected::Segments(right), Answer::Segment(s)) => {
                let s = sorted(*s);
                if right.contains(&s) {
                    (
                        true,
                        format!("Right: subsegment {}–{} is encroached.", s[0], s[1]),
                    )
                } else {
                    let names: Vec<String> =
                        right.iter().map(|r| format!("{}–{}", r[0], r[1])).collect();
                    (
                        false,
                        format!(
                            "Not that one: {}–{} is not encroached; {} {}.",
                            s[0],
                            s[1],
                            if names.len() == 1 {
                                "the answer is"
                            } else {
                                "any of these:"
                            },
                            names.join(", ")
                        ),
                    )
                }
            }
            (Expected::Inserted(inserted), Answer::Accept | Answer::Reject) => {
                let said = *a == Answer::Accept;
                let verdict = if *inserted { "inserted" } else { "rejected" };
                (
                    said == *inserted,
                    format!(
                        "{}: it is {verdict}. {why}",
                        if said == *inserted { "Right" } else { "No" }
                    ),
                )
            }
            (Expected::Point { .. }, _) => {
                return Err("this question wants a point: {x, y} (click the canvas)".into())
            }
            (Expected::Segments(_), _) => {
                return Err("this question wants a subsegment: {segment: [a, b]}".into())
            }
            (Expected::Inserted(_), _) => {
                return Err("this question wants \"accept\" or \"reject\"".into())
            }
        };
        let out = Outcome {
            kind: q.kind,
            step: q.step,
            correct,
            feedback,
        };
        self.asked += 1;
        if correct {
            self.correct += 1;
        }
        self.asked_steps.insert(q.step);
        self.awaiting = None;
        self.last = Some(out.clone());
        Ok(out)
    }
}

/// What the state export says of an exercise.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct ExerciseSnapshot {
    /// The kind of the question waiting (or of the last one answered).
    pub kind: Option<Kind>,
    pub awaiting: bool,
    pub asked: u32,
    pub correct: u32,
    pub max: Option<u32>,
    pub prompt: Option<String>,
    /// The step whose event the waiting question is about.
    pub step: Option<u64>,
    pub last: Option<Outcome>,
}

/// An exercise's score as a widget parked off screen keeps it (#31): what was asked, what
/// was right, which steps were asked about, the last answer.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Score {
    pub asked: u32,
    pub correct: u32,
    pub steps: Vec<u64>,
    pub last: Option<Outcome>,
}

impl Exercise {
    pub fn score(&self) -> Score {
        Score {
            asked: self.asked,
            correct: self.correct,
            steps: self.asked_steps.iter().copied().collect(),
            last: self.last.clone(),
        }
    }

    /// The score of [`Self::score`] back (the question waiting, if any, is asked again).
    pub fn restore(&mut self, s: &Score) {
        self.asked = s.asked;
        self.correct = s.correct;
        self.asked_steps = s.steps.iter().copied().collect();
        self.last = s.last.clone();
        self.awaiting = None;
    }

    pub fn snapshot(&self) -> ExerciseSnapshot {
        ExerciseSnapshot {
            kind: self
                .awaiting
                .as_ref()
                .map(|q| q.kind)
                .or(self.last.as_ref().map(|o| o.kind)),
            awaiting: self.awaiting.is_some(),
            asked: self.asked,
            correct: self.correct,
            max: self.max,
            prompt: self.awaiting.as_ref().map(|q| q.prompt.clone()),
            step: self.awaiting.as_ref().map(|q| q.step),
            last: self.last.clone(),
        }
    }
}
