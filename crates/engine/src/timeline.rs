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
/// many times it (a run to the end would spend more time copying than refining). One more
/// trails the run: taken every [`TRAIL`] steps, it replaces the previous one, so a step back
/// from wherever the run ends replays at most that many steps (one clone of the mesh every
/// `TRAIL` steps; at 1e6 triangles eight full copies in all), and at the end of a long run it
/// is replayed up to the last step (see `Timeline::settle_trail`). A step back replays from the
/// nearest checkpoint before the target and leaves one within 256 steps of it, so the steps
/// back that follow are short. Replay is exact because refinement is
/// deterministic (no hashing, no clocks).
#[derive(Clone, Debug)]
pub struct Timeline {
    current: Refiner,
    /// Sorted by step; the first is step 0.
    checkpoints: Vec<Refiner>,
    interval: u64,
    events: Vec<Event>,
    sparse: bool,
    /// The step of the trailing checkpoint of a sparse run, while it is kept.
    trail: Option<u64>,
}

/// The finest spacing of checkpoints, and the first geometric one.
const BASE: u64 = 256;

/// The spacing of a sparse run's trailing checkpoint: the most a first step back after the
/// run replays. Measured at 1e6 triangles (the square with a hole, q30): that step back took
/// ~0.1 s natively and ~0.2 s in the app (0.4 and 0.6 s from the last geometric checkpoint);
/// half the spacing halved the replay but doubled the copies (+15–25% on the run natively).
pub const TRAIL: u64 = 1 << 15;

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
            trail: None,
        }
    }

    /// Sparse recording, for a long run: checkpoints only at steps 256·2^k (see the type's
    /// documentation). Off again for stepping.
    pub fn set_sparse(&mut self, on: bool) {
        self.sparse = on;
    }

    /// Makes room for the final mesh where its size can be estimated
    /// ([`Refiner::estimated_vertices`]), before a run to the end: its arrays are then
    /// allocated once, before the checkpoints, instead of doubling among them.
    pub fn reserve_final(&mut self) {
        if let Some(n) = self.current.estimated_vertices() {
            self.current.reserve(n);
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
        if self.sparse && matches!(ev, Event::Finished(_)) {
            self.settle_trail();
            return ev;
        }
        if self.sparse && pos.is_multiple_of(TRAIL) && !geometric(pos) {
            // The trailing checkpoint moves up. While it is the last checkpoint and behind
            // this step (a run again after a seek back finds it ahead, and moving it there
            // would unsort the list) it becomes a copy of the current state in its own
            // arrays, grown by an eighth when short: dropping it and cloning anew left a hole
            // a little too small for the next clone each time, and wasm memory never shrinks.
            if let Some(cp) = self
                .checkpoints
                .last_mut()
                .filter(|c| Some(c.steps()) == self.trail && c.steps() < pos)
            {
                cp.reserve_like(&self.current, true);
                cp.assign_from(&self.current);
                self.trail = Some(pos);
                return ev;
            }
            self.drop_trail();
            self.trail = Some(pos);
            self.checkpoint_here(false);
            return ev;
        }
        if self.sparse && pos.is_multiple_of(TRAIL) {
            // A geometric checkpoint where the trail would be: it is the trail's successor,
            // and the previous trailing one, further back, would only hold a copy.
            self.drop_trail();
        }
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

    /// At the end of a sparse run, moves the trailing checkpoint up to the last multiple of
    /// `BASE` before the final step, by replaying it in place (no copy): the first step back
    /// then costs one copy of the mesh and fewer than `BASE` replayed steps instead of up to
    /// `TRAIL` (at 1e6 triangles ~32,000 steps, ~80 ms in wasm). Only when the replay costs at
    /// most an eighth of the run (always from `8 · TRAIL` steps on; a shorter run's first step
    /// back replays little enough already), and only while the trail is the last checkpoint
    /// (sorted order).
    fn settle_trail(&mut self) {
        let end = self.position();
        let Some(t) = self.trail else { return };
        let target = end.saturating_sub(1) / BASE * BASE;
        if target <= t || (end - t) * 8 > end {
            return;
        }
        let Some(cp) = self.checkpoints.last_mut() else {
            return;
        };
        if cp.steps() != t {
            return;
        }
        // The current state is the larger: without the room, the arrays would double.
        cp.reserve_like(&self.current, false);
        while cp.steps() < target && !cp.is_done() {
            let ev = cp.step();
            debug_assert_eq!(self.events.get(cp.steps() as usize - 1), Some(&ev));
        }
        self.trail = Some(cp.steps());
    }

    /// Drops the trailing checkpoint (never a geometric one: it is taken only off them).
    fn drop_trail(&mut self) {
        if let Some(s) = self.trail.take() {
            self.checkpoints.retain(|r| r.steps() != s);
        }
    }

    /// Moves to step `n` (clamped to the end of the refinement when going forward).
    pub fn seek(&mut self, n: u64) {
        if n < self.position() {
            let k = self
                .checkpoints
                .partition_point(|r| r.steps() <= n)
                .saturating_sub(1);
            // Replay without checkpoints, but leave one within BASE steps of the target.
            let near = n / BASE * BASE;
            let from = self.checkpoints[k].steps();
            if self.trail == Some(from) && near > from {
                // The trailing checkpoint is replaced by the one left near the target: it
                // becomes the current state itself (no copy, and no third mesh in memory).
                self.trail = None;
                let mut c = self.checkpoints.remove(k);
                // Room to replay up to the state it replaces (no array doubles on the way).
                c.reserve_like(&self.current, false);
                self.current = c;
            } else {
                self.current.assign_from(&self.checkpoints[k]);
            }
            if near > self.position() {
                while self.position() < near && !self.current.is_done() {
                    self.advance();
                }
                self.checkpoint_here(true);
                // The new checkpoint is nearer the target than the trailing one: keeping both
                // would hold one more copy of the mesh.
                if self.trail.is_some_and(|s| s < near) {
                    self.drop_trail();
                }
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
