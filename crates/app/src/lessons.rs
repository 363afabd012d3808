//! Guided lessons: the paper's process figures as live states. Each is an example PSLG,
//! settings, a step range found from the event stream (e.g. "just before the first rejected
//! circumcenter"), and a few sentences with the paper's section.

use crate::doc::Document;
use refinery_engine::{
    Encroachment, Event, Params, QueueOrder, Refiner, TerminatorOptions, Timeline,
};

/// Where a lesson starts or ends.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum At {
    Step(u64),
    /// The step before the first event of this kind (`Event::kind`), so Step shows it.
    Before(&'static str),
    /// That many steps after the start.
    After(u64),
    End,
}

use crate::exercise::Kind;

pub struct Lesson {
    pub name: &'static str,
    pub section: &'static str,
    pub text: &'static str,
    pub example: &'static str,
    pub params: fn(Params) -> Params,
    pub start: At,
    pub end: At,
    /// The kinds of question of the lesson's exercise variant (`data-mode="exercise"`):
    /// what the lesson is about.
    pub exercise: &'static [crate::exercise::Kind],
}

fn same(p: Params) -> Params {
    p
}

pub fn lessons() -> Vec<Lesson> {
    vec![
        Lesson {
            name: "Ruppert from start to finish",
            section: "§3, Fig. 7",
            text: "Every skinny triangle's circumcenter is inserted, unless it would encroach on \
                   a subsegment; then the subsegment is split instead. Play it to the end.",
            example: "Polygon with holes",
            params: same,
            start: At::Step(0),
            end: At::End,
            exercise: &[Kind::NextPoint, Kind::AcceptOrReject],
        },
        Lesson {
            name: "A rejected circumcenter",
            section: "§3.1, Figs. 8 and 12b",
            text: "The circumcenter of the orange triangle falls in the diametral circle of a \
                   subsegment: it is rejected (open circle) and the subsegment is split at its \
                   midpoint instead; the triangle is tried again afterwards.",
            example: "Narrow slot",
            params: same,
            start: At::Before("reject"),
            end: At::After(3),
            exercise: &[Kind::AcceptOrReject],
        },
        Lesson {
            name: "Chew's deletion",
            section: "§4.1, Fig. 14",
            text: "In Chew's algorithm a subsegment is split only when a skinny triangle's \
                   circumcenter lies beyond it; first the free vertices in its diametral \
                   circle are deleted, then its midpoint is inserted.",
            example: "Comb of long close segments",
            params: |p| Params {
                encroachment: Encroachment::Chew,
                ..p
            },
            start: At::Before("delete"),
            end: At::After(4),
            exercise: &[Kind::Encroached],
        },
        Lesson {
            name: "Mutual encroachment and concentric shells",
            section: "§6.2, Figs. 24 and 25",
            text: "Two segments of unmatched lengths at a small angle: each midpoint encroaches \
                   on the other. Splitting on power-of-two shells makes the lengths match and \
                   the cycle stops.",
            example: "Mutual encroachment (Fig. 24)",
            params: same,
            start: At::Step(0),
            end: At::End,
            exercise: &[Kind::NextPoint],
        },
        Lesson {
            name: "A subsegment cluster split as a unit",
            section: "§6.3, Fig. 29",
            text: "The segments of a fan closer than 60° form a cluster; with power-of-two \
                   lengths they encroach on each other, so splitting one splits them all.",
            example: "Fan of segments",
            params: same,
            start: At::Before("split"),
            end: At::After(12),
            exercise: &[Kind::Encroached],
        },
        Lesson {
            name: "The Terminator declines a split",
            section: "§6.3, Fig. 30",
            text: "Splitting this subsegment would create an edge shorter than the existing \
                   ones at the 1° angle: SPLITPERMITTED fails and the triangle stays, with a \
                   bounded angle (Theorem 12).",
            example: "Three segments (Fig. 20)",
            params: same,
            start: At::Before("decline"),
            end: At::After(1),
            exercise: &[Kind::AcceptOrReject],
        },
        Lesson {
            name: "Circles against lenses",
            section: "§6.4, Fig. 32",
            text: "Diametral lenses are narrower than circles: fewer subsegments are encroached \
                   and split. Compare the count at the end with the circles (switch in \
                   Parameters).",
            example: "Comb of long close segments",
            params: same,
            start: At::Step(0),
            end: At::End,
            exercise: &[Kind::AcceptOrReject, Kind::Encroached],
        },
        Lesson {
            name: "Exterior triangles removed first",
            section: "§7.1, Fig. 34, Fig. A.3",
            text: "Triangles outside the domain are removed before refinement, so features of \
                   the convex hull cannot force small triangles inside.",
            example: "Guitar (Fig. A.3)",
            params: same,
            start: At::Step(0),
            end: At::End,
            exercise: &[Kind::NextPoint],
        },
        Lesson {
            name: "A quality-ordered queue at 33°",
            section: "Appendix A, Fig. A.5",
            text: "Splitting the worst triangle first makes fewer triangles than a FIFO queue \
                   at strong bounds. Switch the queue order and compare the counts.",
            example: "Polygon with holes",
            params: |p| Params {
                min_angle: 33.0,
                queue: QueueOrder::Heap,
                terminator: Some(TerminatorOptions::default()),
                ..p
            },
            start: At::Step(0),
            end: At::End,
            exercise: &[Kind::NextPoint],
        },
    ]
}

impl Lesson {
    /// The lesson's document.
    pub fn document(&self) -> Option<Document> {
        let ex = crate::gallery::examples()
            .into_iter()
            .find(|e| e.name == self.example)?;
        Some(Document {
            pslg: ex.pslg,
            params: (self.params)(ex.params),
        })
    }

    /// The step range, found by running the refinement (deterministic).
    pub fn range(&self) -> Option<(u64, u64)> {
        let doc = self.document()?;
        let mut t = Timeline::new(Refiner::new(&doc.pslg, doc.params).ok()?);
        t.run();
        let total = t.known_steps();
        let events = t.events();
        let find = |kind: &str| {
            events
                .iter()
                .position(|e| e.kind() == kind && !matches!(e, Event::Finished(_)))
                .map(|i| i as u64)
        };
        let start = match self.start {
            At::Step(n) => n.min(total),
            At::Before(kind) => find(kind)?,
            At::After(n) => n.min(total),
            At::End => total,
        };
        let end = match self.end {
            At::Step(n) => n.min(total),
            At::After(n) => (start + n).min(total),
            At::Before(kind) => find(kind)?,
            At::End => total,
        };
        Some((start, end.max(start)))
    }
}

/// A lesson's name as used in embeds: `A rejected circumcenter` → `a-rejected-circumcenter`.
pub fn find(slug: &str) -> Option<Lesson> {
    lessons()
        .into_iter()
        .find(|l| crate::gallery::slug(l.name) == crate::gallery::slug(slug))
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn every_lesson_loads_and_reaches_its_final_step() {
        for l in lessons() {
            let doc = l
                .document()
                .unwrap_or_else(|| panic!("{}: no example", l.name));
            let (start, end) = l.range().unwrap_or_else(|| panic!("{}: no range", l.name));
            assert!(end > start || end > 0, "{}: empty range", l.name);
            let mut t = Timeline::new(Refiner::new(&doc.pslg, doc.params).expect("valid"));
            t.seek(start);
            assert_eq!(t.position(), start, "{}", l.name);
            t.seek(end);
            assert_eq!(t.position(), end, "{}", l.name);
            t.current()
                .check()
                .unwrap_or_else(|e| panic!("{}: {e}", l.name));
            if let At::Before(kind) = l.start {
                // The first step of the lesson is the event it is about.
                assert_eq!(t.events()[start as usize].kind(), kind, "{}", l.name);
            }
        }
    }
}
