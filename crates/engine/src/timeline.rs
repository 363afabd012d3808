//! A recorded refinement that steps back: checkpoints of the [`Refiner`] and deterministic
//! replay of its [`Event`] stream.

use crate::refine::Refiner;
use crate::trace::{Event, Summary};

/// A recorded refinement that can move to any step, forward or back.
///
/// Checkpoints are clones of the refiner every `interval` steps. When there are more than
/// [`Timeline::MAX_CHECKPOINTS`], every other one is dropped and the interval doubles, so
/// memory stays bounded while a step back costs at most one restore and `interval` replays.
/// Replay is exact because refinement is deterministic (no hashing, no clocks).
#[derive(Clone, Debug)]
pub struct Timeline {
    current: Refiner,
    checkpoints: Vec<Refiner>,
    interval: u64,
    events: Vec<Event>,
}

impl Timeline {
    pub const MAX_CHECKPOINTS: usize = 32;

    pub fn new(start: Refiner) -> Timeline {
        Timeline {
            checkpoints: vec![start.clone()],
            current: start,
            interval: 256,
            events: Vec::new(),
        }
    }

    pub fn current(&self) -> &Refiner {
        &self.current
    }

    /// The number of steps taken so far.
    pub fn position(&self) -> u64 {
        self.current.steps()
    }

    /// Every event recorded (the furthest point reached, not only up to the position).
    pub fn events(&self) -> &[Event] {
        &self.events
    }

    /// The event that led to the current state, if any.
    pub fn last_event(&self) -> Option<&Event> {
        let p = self.position() as usize;
        if p == 0 {
            None
        } else {
            self.events.get(p - 1)
        }
    }

    /// Total steps known (recorded so far).
    pub fn known_steps(&self) -> u64 {
        self.events
            .iter()
            .filter(|e| !matches!(e, Event::Finished(_)))
            .count() as u64
    }

    /// The steps the checkpoints were taken at (for tests and the memory report).
    pub fn checkpoint_steps(&self) -> Vec<u64> {
        self.checkpoints.iter().map(|r| r.steps()).collect()
    }

    /// The number of steps between checkpoints (it doubles each time they are thinned).
    pub fn checkpoint_interval(&self) -> u64 {
        self.interval
    }

    /// One step forward. Returns the event.
    pub fn step(&mut self) -> Event {
        let p = self.position() as usize;
        let ev = self.current.step();
        if !matches!(ev, Event::Finished(_)) || self.events.len() == p {
            if self.events.len() > p {
                // Replaying a known step: it must repeat exactly.
                debug_assert_eq!(self.events[p], ev);
            } else {
                self.events.push(ev.clone());
            }
        }
        let pos = self.position();
        if pos.is_multiple_of(self.interval) && pos / self.interval == self.checkpoints.len() as u64
        {
            self.checkpoints.push(self.current.clone());
            if self.checkpoints.len() > Self::MAX_CHECKPOINTS {
                let kept: Vec<Refiner> = self.checkpoints.drain(..).step_by(2).collect();
                self.checkpoints = kept;
                self.interval *= 2;
            }
        }
        ev
    }

    /// Moves to step `n` (clamped to the end of the refinement when going forward).
    pub fn seek(&mut self, n: u64) {
        if n < self.position() {
            let k = ((n / self.interval) as usize).min(self.checkpoints.len() - 1);
            self.current = self.checkpoints[k].clone();
        }
        while self.position() < n && !self.current.is_done() {
            self.step();
        }
        // At the last step of a finished run, also take the final event (it is no step of
        // its own), so the state is "done" again.
        let p = self.position() as usize;
        if matches!(self.events.get(p), Some(Event::Finished(_))) && !self.current.is_done() {
            self.step();
        }
    }

    /// One step back.
    pub fn back(&mut self) {
        let p = self.position();
        if p > 0 {
            self.seek(p - 1);
        }
    }

    /// Runs to the end.
    pub fn run(&mut self) -> Summary {
        loop {
            if let Event::Finished(s) = self.step() {
                return s;
            }
        }
    }
}
