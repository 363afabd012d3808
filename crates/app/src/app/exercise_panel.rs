//! Exercise mode (issue #19): the question bar (the question, the score, Inserted / Rejected
//! for accept-or-reject, the last answer judged), canvas clicks as answers, and the question's
//! hint on the canvas. The questions and their judging are [`crate::exercise`]'s; the motion
//! stops before each question in the [`crate::player::Player`].

use super::*;
use crate::exercise::{Answer, Kind, Question};

/// The colour of a question's hint (the triangle asked about, the point in question).
const HINT: Color32 = Color32::from_rgb(0, 140, 160);

impl RefineryApp {
    /// Answers the question waiting: judged, counted, and the event shown.
    pub fn answer(&mut self, a: Answer) {
        match self.player.answer(&a) {
            Ok(_) => self.message = None,
            Err(e) => self.message = Some(e),
        }
    }

    fn awaiting_kind(&self) -> Option<Kind> {
        self.player
            .exercise
            .as_ref()
            .and_then(|x| x.awaiting.as_ref())
            .map(|q| q.kind)
    }

    /// Does a click on the canvas answer the question waiting (a point or a subsegment)?
    pub(super) fn exercise_wants_click(&self) -> bool {
        matches!(
            self.awaiting_kind(),
            Some(Kind::NextPoint | Kind::Encroached)
        )
    }

    /// A click at world point `w` (`r`: the pick radius in world units) as an answer.
    pub(super) fn exercise_click(&mut self, w: Point, r: f64) {
        match self.awaiting_kind() {
            Some(Kind::NextPoint) => self.answer(Answer::Point(w)),
            Some(Kind::Encroached) => {
                let Ok(t) = &self.player.timeline else { return };
                let m = t.current().mesh();
                let nearest = m
                    .subsegments()
                    .map(|e| {
                        let (a, b) = (m.org(e), m.dest(e));
                        (
                            refinery_engine::geometry::segment_distance(m.pt(a), m.pt(b), w),
                            [a, b],
                        )
                    })
                    .min_by(|x, y| x.0.total_cmp(&y.0));
                match nearest {
                    Some((d, ends)) if d <= r => self.answer(Answer::Segment(ends)),
                    _ => {
                        self.message =
                            Some("Click on a subsegment (an edge on the input's segments).".into())
                    }
                }
            }
            _ => {}
        }
    }

    /// The question bar: the question or the last answer judged, the score, and the buttons
    /// of accept-or-reject (keys A and R).
    pub(super) fn exercise_bar(&mut self, ui: &mut egui::Ui) {
        let Some(x) = &self.player.exercise else {
            return;
        };
        let (awaiting, last, score, finished) = (
            x.awaiting.clone(),
            x.last.clone(),
            (x.correct, x.asked, x.max),
            x.finished(),
        );
        let mut choice = None;
        ui.horizontal_wrapped(|ui| {
            let (c, a, max) = score;
            let of = max.map_or(String::new(), |m| format!(" (of {m})"));
            ui.label(RichText::new(format!("Score {c} / {a}{of}")).strong());
            ui.separator();
            if let Some(q) = &awaiting {
                ui.label(RichText::new(&q.prompt).strong().color(HINT));
                if q.kind == Kind::AcceptOrReject {
                    let ins = ui.button("Inserted (A)");
                    self.remember("Inserted", &ins);
                    let rej = ui.button("Rejected (R)");
                    self.remember("Rejected", &rej);
                    let keys = self.engaged() && !ui.ctx().egui_wants_keyboard_input();
                    let (ka, kr) = if keys {
                        ui.input_mut(|i| {
                            (
                                i.consume_key(Modifiers::NONE, Key::A),
                                i.consume_key(Modifiers::NONE, Key::R),
                            )
                        })
                    } else {
                        (false, false)
                    };
                    if ins.clicked() || ka {
                        choice = Some(Answer::Accept);
                    } else if rej.clicked() || kr {
                        choice = Some(Answer::Reject);
                    }
                }
            } else if finished {
                ui.label("All questions answered.");
            } else {
                ui.label("Press Play or Step: the widget stops before the next question.");
            }
            if let Some(o) = &last {
                ui.separator();
                let (mark, color) = if o.correct {
                    ("√", Color32::from_rgb(30, 130, 60))
                } else {
                    ("×", colors::ERROR)
                };
                ui.label(RichText::new(format!("{mark} {}", o.feedback)).color(color));
            }
        });
        if let Some(a) = choice {
            self.answer(a);
        }
    }
}

/// The question's hint: the triangle asked about and, for accept-or-reject, the point whose
/// fate is asked.
pub(super) fn question_shapes(
    r: &Refiner,
    q: &Question,
    rect: Rect,
    view: &View,
) -> Vec<egui::Shape> {
    let m = r.mesh();
    let mut out = Vec::new();
    if let Some(t) = q.triangle {
        if let [Some(a), Some(b), Some(c)] = t.map(|v| m.point(v)) {
            let p: Vec<Pos2> = [a, b, c].iter().map(|&x| view.to_screen(rect, x)).collect();
            out.push(egui::Shape::closed_line(p, Stroke::new(3.0, HINT)));
        }
    }
    if let Some(p) = q.point {
        let s = view.to_screen(rect, p);
        out.push(egui::Shape::circle_stroke(s, 7.0, Stroke::new(2.5, HINT)));
        out.push(egui::Shape::circle_filled(s, 2.5, HINT));
    }
    out
}
