//! The player: owns the timeline and moves along it. Buttons, keys, the debugger and the
//! JavaScript bridge all call its one API (step, back, seek, reset, play, run to the end, run
//! to a breakpoint, step over a cascade, cancel); the long runs advance in time slices, one
//! per frame, so the UI stays responsive and Cancel works.

use crate::exercise::{Answer, Exercise, Outcome};
use refinery_engine::debug::Breakpoint;
use refinery_engine::{Event, Timeline};

/// After an answer, a widget that was playing shows the event this long before it goes on.
pub const HOLD_AFTER_ANSWER: f64 = 2.5;

/// Most steps one command may ask for.
pub const MAX_STEPS: u64 = 10_000_000;

/// What the player does between frames.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum Motion {
    #[default]
    Still,
    /// Steps per second, as the speed says.
    Playing,
    /// Run to the end.
    ToEnd,
    /// Run until an event hits one of these breakpoints (or the end).
    ToBreakpoint(Vec<Breakpoint>),
    /// Run until the subsegment splits that follow the current event are done (Fig. A.2,
    /// Lines 36–49): the queue of encroached subsegments is empty again.
    OverCascade,
}

/// The timeline of the current document and the motion along it.
#[derive(Debug)]
pub struct Player {
    /// The refinement, or why it could not start (the input's error).
    pub timeline: Result<Timeline, String>,
    motion: Motion,
    /// Steps per second while playing.
    pub speed: f64,
    play_acc: f64,
    /// In exercise mode: the questions. Every step forward asks it first (see [`step_gated`]).
    pub exercise: Option<Exercise>,
    /// Playing was stopped by a question: go on after the answer.
    resume: bool,
    /// Seconds left of the pause after an answer.
    hold: f64,
}

/// One step forward through the exercise's gate: the step's event, or `None` when a question
/// stops the timeline before it (or one is waiting). Without an exercise, `t.step()`.
///
/// The event of the step is known from an earlier pass, or found by taking the step; only
/// when a question is asked about it does the timeline go back one step (a replay from the
/// nearest checkpoint), so an exercise costs nothing on the steps it asks nothing about.
fn step_gated(exercise: &mut Option<Exercise>, t: &mut Timeline) -> Option<Event> {
    let Some(x) = exercise else {
        return Some(t.step());
    };
    if x.awaiting.is_some() {
        return None;
    }
    let pos = t.position();
    if x.finished() || t.current().is_done() || x.asked_about(pos + 1) {
        return Some(t.step());
    }
    let (next, taken) = match t.events().get(pos as usize) {
        Some(e) => (e.clone(), false),
        None => (t.step(), true),
    };
    if !x.may_ask(&next) {
        return Some(if taken { next } else { t.step() });
    }
    if taken {
        t.back();
    }
    let prev = pos.checked_sub(1).and_then(|i| t.events().get(i as usize));
    if x.gate(t.current(), prev, &next, pos + 1) {
        Some(t.step())
    } else {
        None
    }
}

impl Default for Player {
    fn default() -> Self {
        Player {
            timeline: Err(String::new()),
            motion: Motion::Still,
            speed: 20.0,
            play_acc: 0.0,
            exercise: None,
            resume: false,
            hold: 0.0,
        }
    }
}

impl Player {
    /// A new timeline (the document changed): the motion stops.
    pub fn load(&mut self, timeline: Result<Timeline, String>) {
        self.timeline = timeline;
        self.motion = Motion::Still;
        // A new refinement: its steps are new questions.
        if let Some(x) = &mut self.exercise {
            *x = Exercise::new(x.kinds.clone(), x.max);
        }
    }

    /// A question waiting leaves when the timeline moves back or jumps (it is asked again
    /// when the student comes forward to it); the score stays.
    fn drop_question(&mut self) {
        if let Some(x) = &mut self.exercise {
            x.awaiting = None;
        }
        self.resume = false;
    }

    /// Answers the question waiting: judged, counted, and its event shown; a widget that was
    /// playing goes on after [`HOLD_AFTER_ANSWER`].
    pub fn answer(&mut self, a: &Answer) -> Result<Outcome, String> {
        let Ok(t) = &mut self.timeline else {
            return Err("no refinement to answer about".into());
        };
        let x = self
            .exercise
            .as_mut()
            .ok_or("this widget asks no questions (data-mode=\"exercise\")")?;
        let step = x
            .awaiting
            .as_ref()
            .map(|q| q.step)
            .ok_or("no question is waiting")?;
        // The gate took the step to see its event before asking: it is known.
        let why = t
            .events()
            .get(step as usize - 1)
            .map(|e| e.describe())
            .ok_or("the event asked about is not known")?;
        let out = x.answer(a, &why)?;
        if t.position() + 1 == step {
            t.step();
        }
        if std::mem::take(&mut self.resume) {
            self.motion = Motion::Playing;
            self.hold = HOLD_AFTER_ANSWER;
            self.play_acc = 0.0;
        }
        Ok(out)
    }

    pub fn motion(&self) -> &Motion {
        &self.motion
    }
    pub fn is_playing(&self) -> bool {
        self.motion == Motion::Playing
    }
    /// Running to the end, to a breakpoint or over a cascade.
    pub fn is_running(&self) -> bool {
        matches!(
            self.motion,
            Motion::ToEnd | Motion::ToBreakpoint(_) | Motion::OverCascade
        )
    }

    /// `n` steps now (at most [`MAX_STEPS`]); stops at the end.
    pub fn step(&mut self, n: u64) {
        if let Ok(t) = &mut self.timeline {
            for _ in 0..n.min(MAX_STEPS) {
                match step_gated(&mut self.exercise, t) {
                    None | Some(Event::Finished(_)) => break,
                    Some(_) => {}
                }
            }
        }
    }
    /// `n` steps back.
    pub fn back(&mut self, n: u64) {
        if n == 0 {
            return;
        }
        self.drop_question();
        if let Ok(t) = &mut self.timeline {
            let p = t.position().saturating_sub(n);
            t.seek(p);
        }
    }
    /// To step `n` (at most [`MAX_STEPS`]). In exercise mode a jump forward stops at the
    /// first question on the way, as stepping does.
    pub fn seek(&mut self, n: u64) {
        let pos = self.timeline.as_ref().map_or(0, |t| t.position());
        if self.exercise.is_some() && n > pos {
            self.drop_question();
            self.step(n.min(MAX_STEPS).saturating_sub(pos));
            return;
        }
        if self.timeline.as_ref().is_ok_and(|t| t.position() != n) {
            self.drop_question();
        }
        if let Ok(t) = &mut self.timeline {
            t.seek(n.min(MAX_STEPS));
        }
    }
    /// To the start, stopped.
    pub fn reset(&mut self) {
        self.seek(0);
        self.motion = Motion::Still;
    }
    pub fn play(&mut self, on: bool) {
        if on {
            self.motion = Motion::Playing;
            self.play_acc = 0.0;
        } else if self.is_playing() {
            self.motion = Motion::Still;
        }
    }
    pub fn run_to_end(&mut self) {
        // Room for the final mesh once, before the run's first slice.
        if let Ok(t) = &mut self.timeline {
            t.reserve_final();
        }
        self.motion = Motion::ToEnd;
    }
    pub fn run_to_breakpoint(&mut self, breakpoints: Vec<Breakpoint>) {
        self.motion = Motion::ToBreakpoint(breakpoints);
    }
    /// One step, then on until the encroached subsegments it queued are split.
    pub fn step_over_cascade(&mut self) {
        self.step(1);
        self.motion = Motion::OverCascade;
    }
    /// Stops any motion.
    pub fn cancel(&mut self) {
        self.motion = Motion::Still;
    }

    /// Advances the current motion by one frame: `dt` seconds of playing, or up to `budget`
    /// seconds of running. Returns a message when a run stops at a breakpoint or the end.
    pub fn advance(&mut self, dt: f64, budget: f64) -> Option<String> {
        let Ok(t) = &mut self.timeline else {
            self.motion = Motion::Still;
            return None;
        };
        let mut message = None;
        match &self.motion {
            Motion::Still => {}
            Motion::Playing => {
                if self.hold > 0.0 {
                    self.hold -= dt;
                    return None;
                }
                self.play_acc += dt.min(0.1) * self.speed;
                let n = self.play_acc.floor() as u64;
                self.play_acc -= n as f64;
                for _ in 0..n {
                    match step_gated(&mut self.exercise, t) {
                        None => {
                            self.motion = Motion::Still;
                            self.resume = true;
                            break;
                        }
                        Some(Event::Finished(_)) => {
                            self.motion = Motion::Still;
                            break;
                        }
                        Some(_) => {}
                    }
                }
            }
            Motion::ToEnd | Motion::ToBreakpoint(_) | Motion::OverCascade => {
                // A long run records sparsely: copying the mesh into dense checkpoints would
                // cost more than refining it (see `Timeline`).
                t.set_sparse(true);
                let start = web_time::Instant::now();
                let mut stop = false;
                // At least one batch per frame, however busy the machine.
                let mut first = true;
                while !stop && (first || start.elapsed().as_secs_f64() < budget) {
                    first = false;
                    for _ in 0..64 {
                        let Some(ev) = step_gated(&mut self.exercise, t) else {
                            stop = true;
                            break;
                        };
                        if let Motion::ToBreakpoint(bps) = &self.motion {
                            let r = t.current();
                            if bps.iter().any(|b| b.hit(r, r.steps(), &ev)) {
                                message = Some(format!(
                                    "Breakpoint at step {}: {}",
                                    r.steps(),
                                    ev.describe()
                                ));
                                stop = true;
                                break;
                            }
                        }
                        if let Event::Finished(_) = ev {
                            if matches!(self.motion, Motion::ToBreakpoint(_)) {
                                message = Some("No breakpoint hit before the end.".into());
                            }
                            stop = true;
                            break;
                        }
                        if self.motion == Motion::OverCascade
                            && t.current().seg_queue().next().is_none()
                        {
                            stop = true;
                            break;
                        }
                    }
                }
                t.set_sparse(false);
                if stop {
                    self.motion = Motion::Still;
                }
            }
        }
        message
    }
}

#[cfg(test)]
mod test {
    use super::*;
    use refinery_engine::{Params, Refiner};

    fn player() -> Player {
        let doc = crate::doc::Document::default();
        let mut p = Player::default();
        let params = Params {
            max_area: Some(0.002),
            ..doc.params.clone()
        };
        p.load(
            Refiner::new(&doc.pslg, params)
                .map(Timeline::new)
                .map_err(|e| e.to_string()),
        );
        p
    }

    #[test]
    fn runs_in_slices_and_stops_where_asked() {
        let mut p = player();
        p.run_to_end();
        let mut frames = 0;
        while p.is_running() {
            p.advance(0.016, 0.0); // one batch of 64 steps per frame
            frames += 1;
            assert!(frames < 100_000, "the run never ends");
        }
        let t = p.timeline.as_ref().expect("valid");
        assert!(t.current().is_done());
        let steps = t.position();
        assert!(
            frames > 1 && frames as u64 <= steps / 64 + 2,
            "{frames} frames for {steps} steps"
        );

        // Over a cascade: stops as soon as the subsegment queue is empty.
        p.reset();
        assert_eq!(p.timeline.as_ref().map(|t| t.position()), Ok(0));
        p.step_over_cascade();
        while p.is_running() {
            p.advance(0.016, 0.0);
        }
        let t = p.timeline.as_ref().expect("valid");
        assert!(t.position() >= 1);
        assert!(t.current().seg_queue().next().is_none());
        assert!(!t.current().is_done(), "the cascade ran on to the end");

        // Cancel leaves a consistent timeline where it is.
        p.run_to_end();
        p.advance(0.016, 0.0);
        p.cancel();
        let at = p.timeline.as_ref().map(|t| t.position()).expect("valid");
        p.advance(0.016, 0.0);
        assert_eq!(p.timeline.as_ref().map(|t| t.position()), Ok(at));
        p.timeline
            .as_ref()
            .expect("valid")
            .current()
            .check()
            .expect("consistent");
    }

    #[test]
    fn plays_at_its_speed() {
        let mut p = player();
        p.speed = 30.0;
        p.play(true);
        p.advance(0.1, 0.0);
        assert_eq!(p.timeline.as_ref().map(|t| t.position()), Ok(3));
        p.play(false);
        p.advance(0.1, 0.0);
        assert_eq!(p.timeline.as_ref().map(|t| t.position()), Ok(3));
    }
}
