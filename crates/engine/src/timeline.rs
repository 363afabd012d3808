//! A recorded refinement that steps back: checkpoints of the [`Refiner`] and deterministic
//! replay of its [`Event`] stream.

use crate::refine::Refiner;
use crate::trace::{Event, Summary};

/// A recorded refinement that can move to any step, forward or back.
///
/// Checkpoints are clones of the refiner, kept sorted by step. While stepping (dense
/// recording) one is taken every `interval` steps; when there are more than
/// [`Timeline::MAX_CHECKPOINTS`], those off the doubled interval are dropped, so memory stays
/// bounded while a step back costs one restore and at most `interval` replays. During a long
/// run (sparse recording, [`Timeline::set_sparse`]) checkpoints are taken only at steps
/// `256·2^k`: their clones cost about twice the final mesh in all, where dense ones would cost
/// many times it (a run to the end would spend more time copying than refining). A step back
/// replays from the nearest checkpoint before the target and leaves one within 256 steps of
/// it, so the steps back that follow are short. Replay is exact because refinement is
/// deterministic (no hashing, no clocks).
#[derive(Clone, Debug)]
pub struct Timeline {
    current: Refiner,
    /// Sorted by step; the first is step 0.
    checkpoints: Vec<Refiner>,
    interval: u64,
    events: Vec<Event>,
    sparse: bool,
}

/// The finest spacing of checkpoints, and the first geometric one.
const BASE: u64 = 256;

/// Is `step` one of the geometric checkpoints (256·2^k) that sparse recording keeps?
fn geometric(step: u64) -> bool {
    step >= BASE && step.is_multiple_of(BASE) && (step / BASE).is_power_of_two()
}

impl Timeline {
    pub const MAX_CHECKPOINTS: usize = 32;

    pub fn new(start: Refiner) -> Timeline {
        Timeline {
            checkpoints: vec![start.clone()],
            current: start,
            interval: BASE,
            events: Vec::new(),
            sparse: false,
        }
    }

    /// Sparse recording, for a long run: checkpoints only at steps 256·2^k (see the type's
    /// documentation). Off again for stepping.
    pub fn set_sparse(&mut self, on: bool) {
        self.sparse = on;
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
        // Only the last event can be the end (no step of its own): constant time, for the
        // toolbar and the state export read it every frame.
        let end = matches!(self.events.last(), Some(Event::Finished(_)));
        self.events.len() as u64 - end as u64
    }

    /// The steps the checkpoints were taken at (for tests and the memory report).
    pub fn checkpoint_steps(&self) -> Vec<u64> {
        self.checkpoints.iter().map(|r| r.steps()).collect()
    }

    /// The number of steps between dense checkpoints (it doubles each time they are thinned).
    pub fn checkpoint_interval(&self) -> u64 {
        self.interval
    }

    pub fn step(&mut self) -> Event {
        let ev = self.advance();
        let pos = self.position();
        let due = if self.sparse {
            geometric(pos)
        } else {
            pos.is_multiple_of(self.interval)
        };
        if due {
            self.checkpoint_here(false);
        }
        ev
    }

    /// One step, recorded, without a checkpoint.
    fn advance(&mut self) -> Event {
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
        ev
    }

    /// Keeps a checkpoint of the current state (unless one exists at this step), then thins
    /// (keeping this one too if `keep`).
    fn checkpoint_here(&mut self, keep: bool) {
        let pos = self.position();
        if let Err(i) = self.checkpoints.binary_search_by_key(&pos, |r| r.steps()) {
            self.checkpoints.insert(i, self.current.clone());
            while self.checkpoints.len() > Self::MAX_CHECKPOINTS {
                self.interval *= 2;
                let iv = self.interval;
                let before = self.checkpoints.len();
                self.checkpoints.retain(|r| {
                    let s = r.steps();
                    s == 0 || (keep && s == pos) || s.is_multiple_of(iv) || geometric(s)
                });
                if self.checkpoints.len() == before && iv > pos {
                    break; // only the geometric ones are left: at most log2 of the steps
                }
            }
        }
    }

    /// Moves to step `n` (clamped to the end of the refinement when going forward).
    pub fn seek(&mut self, n: u64) {
        if n < self.position() {
            let k = self
                .checkpoints
                .partition_point(|r| r.steps() <= n)
                .saturating_sub(1);
            self.current = self.checkpoints[k].clone();
            // Replay without checkpoints, but leave one within BASE steps of the target.
            let near = n / BASE * BASE;
            if near > self.position() {
                while self.position() < near && !self.current.is_done() {
                    self.advance();
                }
                self.checkpoint_here(true);
            }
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

    /// The refiner at step `n` (clamped to the end), replayed from the nearest checkpoint on
    /// a copy: the timeline itself does not move.
    pub fn refiner_at(&self, n: u64) -> Refiner {
        let mut r = if self.current.steps() <= n {
            self.current.clone()
        } else {
            let k = self
                .checkpoints
                .partition_point(|r| r.steps() <= n)
                .saturating_sub(1);
            self.checkpoints[k].clone()
        };
        while r.steps() < n && !r.is_done() {
            r.step();
        }
        r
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
