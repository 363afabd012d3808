//! Stepping: one action per step, events that explain themselves, queries between steps,
//! step back by deterministic replay, budgets that stop any input.

mod common;
use common::run_checked;
use refinery_engine::trace::{Parent, SplitReason};
use refinery_engine::{Encroachment, Event, Params, Point, Pslg, Refiner, Stop, Timeline};

fn sample_params() -> Params {
    Params {
        min_angle: 28.0,
        max_area: Some(0.004),
        ..Params::default()
    }
}

#[test]
fn every_kind_of_event_is_explained_and_consistent() {
    let mut r = Refiner::new(&Pslg::square_with_hole(), sample_params()).expect("valid");
    let (mut splits, mut inserts, mut rejects) = (0, 0, 0);
    loop {
        let before_tris = r.mesh().num_triangles();
        let ev = r.step();
        // The sentence names what happened, with the ids of the event.
        let text = ev.describe();
        match &ev {
            Event::SplitSubsegment { vertex, .. } => assert!(
                text.starts_with("Subsegment") && text.contains(&format!("new vertex {vertex}")),
                "{text}"
            ),
            Event::InsertCircumcenter { vertex, .. } => assert!(
                text.contains("inserted as vertex") && text.contains(&format!("vertex {vertex}")),
                "{text}"
            ),
            Event::RejectCircumcenter { .. } => assert!(text.contains("rejected"), "{text}"),
            _ => assert!(!text.is_empty()),
        }
        assert!(
            ev.pseudocode_line().starts_with("Fig. A.") || matches!(ev, Event::Unsplittable { .. })
        );
        match &ev {
            Event::SplitSubsegment {
                vertex,
                at,
                cavity,
                reason,
                radius,
                ..
            } => {
                splits += 1;
                assert_eq!(r.mesh().pt(*vertex), *at);
                assert!(!cavity.is_empty());
                assert!(*radius > 0.0);
                let info = r.vertex_info(*vertex);
                match reason {
                    SplitReason::EncroachedByVertex(p) => {
                        assert_eq!(info.parent, Some(Parent::Vertex(*p)))
                    }
                    SplitReason::EncroachedByRejected(q) => {
                        assert_eq!(info.parent, Some(Parent::Rejected(*q)))
                    }
                    SplitReason::TooLongForArea => assert_eq!(info.parent, None),
                }
            }
            Event::InsertCircumcenter {
                vertex,
                cavity,
                radius,
                ..
            } => {
                inserts += 1;
                // Bowyer–Watson: k cavity triangles become k + 2.
                assert_eq!(r.mesh().num_triangles(), before_tris + 2);
                assert!(!cavity.is_empty());
                assert_eq!(r.vertex_info(*vertex).radius, *radius);
            }
            Event::RejectCircumcenter {
                encroached,
                rejected,
                ..
            } => {
                rejects += 1;
                assert!(!encroached.is_empty());
                assert_eq!(
                    r.mesh().num_triangles(),
                    before_tris,
                    "a rejection changes nothing"
                );
                // The encroached subsegments are queued next, with the rejected vertex as parent.
                let q: Vec<_> = r.seg_queue().collect();
                assert!(q.iter().any(|e| e.by == Some(Parent::Rejected(*rejected))));
                assert!(!r.rejected().is_empty());
            }
            Event::Finished(s) => {
                assert!(s.complete);
                break;
            }
            _ => {}
        }
    }
    assert!(
        splits > 0 && inserts > 0 && rejects > 0,
        "{splits} {inserts} {rejects}"
    );
    assert!(r.tri_queue().is_empty());
    assert!(r.encroached_subsegments().is_empty());
}

#[test]
fn step_back_replays_exactly() {
    let r = Refiner::new(&Pslg::square_with_hole(), sample_params()).expect("valid");
    let mut t = Timeline::new(r);
    let s = t.run();
    let n = t.position();
    assert!(n > 50);
    let all: Vec<Event> = t.events().to_vec();
    let final_tris = t.current().mesh().num_triangles();
    assert_eq!(s.triangles, final_tris);
    for target in [n - 1, n / 2, 1, 0, n / 3] {
        t.seek(target);
        assert_eq!(t.position(), target);
        let replay: Vec<Event> = (target..n).map(|_| t.step()).collect();
        assert_eq!(
            &all[target as usize..n as usize],
            &replay[..],
            "from step {target}"
        );
        assert_eq!(t.current().mesh().num_triangles(), final_tris);
    }
    t.back();
    assert_eq!(t.position(), n - 1);
}

#[test]
fn timeline_thins_checkpoints_on_long_runs() {
    let p = Params {
        min_angle: 25.0,
        max_area: Some(2e-5),
        ..Params::default()
    };
    let r = Refiner::new(&Pslg::square_with_hole(), p).expect("valid");
    let mut t = Timeline::new(r.clone());
    t.run();
    assert!(t.position() > 20_000);
    let end = t.position();
    // Thinned: at most MAX_CHECKPOINTS, on an interval that doubled (or at the geometric
    // steps 256·2^k, which are kept), the first at the start, none beyond the end, and more
    // than half the allowance in use.
    let steps = t.checkpoint_steps();
    let k = t.checkpoint_interval();
    assert!(
        steps.len() <= Timeline::MAX_CHECKPOINTS,
        "{} checkpoints",
        steps.len()
    );
    assert!(steps.len() > Timeline::MAX_CHECKPOINTS / 2, "{steps:?}");
    assert!(k > 1 && k.is_power_of_two(), "interval {k}");
    let geometric = |s: u64| s >= 256 && s.is_multiple_of(256) && (s / 256).is_power_of_two();
    assert!(
        steps.iter().all(|&s| s.is_multiple_of(k) || geometric(s)),
        "{steps:?} with interval {k}"
    );
    assert!(steps.windows(2).all(|w| w[0] < w[1]), "sorted: {steps:?}");
    let dense = steps.iter().filter(|&&s| s.is_multiple_of(k)).count() as u64;
    assert_eq!(
        dense,
        end / k + 1,
        "every multiple of {k} up to {end}: {steps:?}"
    );
    assert!(*steps.last().expect("checkpoints") <= end);
    // A checkpoint is the state a fresh replay reaches at its step.
    let probe = steps[steps.len() / 2];
    let mut fresh = Timeline::new(r);
    fresh.seek(probe);
    t.seek(probe);
    assert!(
        fresh.current().mesh() == t.current().mesh(),
        "checkpoint at {probe}"
    );
    t.seek(end - 3);
    t.current().check().expect("restored state is valid");
    t.seek(end);
    assert!(t.current().is_done());
}

/// The square with a hole at 25° and the area bound, run to the end with sparse recording:
/// the refiner at its start and the timeline.
fn sparse_run(area: f64) -> (Refiner, Timeline) {
    let p = Params {
        min_angle: 25.0,
        max_area: Some(area),
        ..Params::default()
    };
    let r = Refiner::new(&Pslg::square_with_hole(), p).expect("valid");
    let mut t = Timeline::new(r.clone());
    t.reserve_final();
    t.set_sparse(true);
    t.run();
    t.set_sparse(false);
    (r, t)
}

#[test]
fn sparse_recording_keeps_geometric_checkpoints_and_steps_back_exactly() {
    let (r, mut t) = sparse_run(2e-5);
    let end = t.position();
    assert!(end > 20_000);
    // Only step 0 and the steps 256·2^k: a number that grows with the log of the run.
    let steps = t.checkpoint_steps();
    let want: Vec<u64> = std::iter::once(0)
        .chain((0..).map(|k| 256u64 << k).take_while(|&s| s <= end))
        .collect();
    assert_eq!(steps, want, "a sparse run's checkpoints");
    // A step back replays from the last of them and leaves one within 256 steps of the target.
    t.back();
    assert_eq!(t.position(), end - 1);
    let near = (end - 1) / 256 * 256;
    assert!(
        t.checkpoint_steps().contains(&near),
        "{:?} has no checkpoint at {near}",
        t.checkpoint_steps()
    );
    // Every state reached is the one a fresh replay reaches.
    for target in [end - 2, near - 1, end / 3] {
        t.seek(target);
        let mut fresh = Timeline::new(r.clone());
        fresh.seek(target);
        assert!(
            fresh.current().mesh() == t.current().mesh(),
            "step {target}"
        );
        assert_eq!(fresh.last_event(), t.last_event(), "step {target}");
    }
    t.seek(end);
    assert!(t.current().is_done());
}

/// A long sparse run keeps one more checkpoint, trailing it by less than `TRAIL` steps, so
/// the first step back after the run replays at most that many; the step back's own near
/// checkpoint then replaces it (no extra copy of the mesh is kept).
#[test]
fn a_long_sparse_run_keeps_a_trailing_checkpoint() {
    use refinery_engine::timeline::TRAIL;
    // 121,510 steps, the trail at 98,304: too far behind the end to replay it there (more
    // than an eighth of the run), so the first step back replays from it.
    let (r, mut t) = sparse_run(6e-6);
    let end = t.position();
    let trail = end / TRAIL * TRAIL;
    assert!(
        end > 3 * TRAIL && (end - trail) * 8 > end,
        "a run of {end} steps"
    );
    let geometric: Vec<u64> = std::iter::once(0)
        .chain((0..).map(|k| 256u64 << k).take_while(|&s| s <= end))
        .collect();
    let mut want = geometric.clone();
    want.push(trail);
    want.sort_unstable();
    assert_eq!(t.checkpoint_steps(), want, "{end} steps");
    t.back();
    assert_eq!(t.position(), end - 1);
    let near = (end - 1) / 256 * 256;
    let mut after = geometric.clone();
    after.push(near);
    after.sort_unstable();
    assert_eq!(
        t.checkpoint_steps(),
        after,
        "the near checkpoint replaces the trailing one"
    );
    let mut fresh = Timeline::new(r);
    fresh.seek(end - 1);
    assert!(fresh.current().mesh() == t.current().mesh());
    assert_eq!(fresh.last_event(), t.last_event());
}

#[test]
fn a_long_run_ends_with_its_trailing_checkpoint_replayed_near_the_end() {
    use refinery_engine::timeline::TRAIL;
    // 180,446 steps, the trail at 163,840: replaying it to the end costs under an eighth of
    // the run, so the run ends with it within 256 steps of the last step.
    let (r, mut t) = sparse_run(4e-6);
    let end = t.position();
    let trail = end / TRAIL * TRAIL;
    assert!(
        end > 5 * TRAIL && (end - trail) * 8 <= end,
        "a run of {end} steps"
    );
    let near = (end - 1) / 256 * 256;
    assert!(near > trail);
    let mut want: Vec<u64> = std::iter::once(0)
        .chain((0..).map(|k| 256u64 << k).take_while(|&s| s <= end))
        .collect();
    want.push(near);
    assert_eq!(t.checkpoint_steps(), want, "{end} steps");
    // The checkpoint replayed in place is the state a fresh replay reaches.
    let mut fresh = Timeline::new(r.clone());
    fresh.seek(near);
    assert!(fresh.current().mesh() == t.refiner_at(near).mesh());
    // The step back starts from it (and keeps it): the checkpoints do not change.
    t.back();
    assert_eq!(t.position(), end - 1);
    assert_eq!(t.checkpoint_steps(), want);
    let mut fresh = Timeline::new(r);
    fresh.seek(end - 1);
    assert!(fresh.current().mesh() == t.current().mesh());
    assert_eq!(fresh.last_event(), t.last_event());
}

#[test]
fn budget_stops_a_run_that_cannot_finish_and_says_so() {
    // A 1° wedge with Ruppert's algorithm at 30°: the subsegments at the apex encroach upon
    // each other without end (§6.2, Fig. 24); only a budget or precision stops it.
    let p = Pslg::polygon(&[
        Point::new(0.0, 0.0),
        Point::new(1.0, 0.0),
        Point::new(1f64.to_radians().cos(), 1f64.to_radians().sin()),
    ]);
    let params = Params {
        min_angle: 30.0,
        max_steiner: Some(300),
        ..Params::default()
    };
    let (r, s) = run_checked(&p, params);
    assert!(!s.complete);
    assert_eq!(s.stop, Stop::SteinerBudget);
    assert_eq!(r.steiner_count(), 300);
    assert!(s.stop.describe().contains("budget"));
}

#[test]
fn lenses_delete_free_vertices_and_say_so() {
    let p = Pslg::polygon(&[
        Point::new(0.0, 0.0),
        Point::new(3.0, 0.0),
        Point::new(3.0, 0.4),
        Point::new(1.6, 0.4),
        Point::new(1.5, 2.0),
        Point::new(1.4, 0.4),
        Point::new(0.0, 0.4),
    ]);
    let params = Params {
        min_angle: 30.0,
        max_area: Some(0.01),
        encroachment: Encroachment::DiametralLens,
        ..Params::default()
    };
    let mut r = Refiner::new(&p, params).expect("valid");
    let mut deletions = 0;
    loop {
        let ev = r.step();
        r.check().expect("valid after each step");
        if let Event::DeleteVertex { vertex, .. } = ev {
            deletions += 1;
            assert!(r.vertex_info(vertex).deleted.is_some());
            assert!(!r.mesh().is_live_vertex(vertex));
        }
        if let Event::Finished(s) = ev {
            assert_eq!(s.deleted, deletions);
            break;
        }
    }
    assert!(deletions > 0, "this input makes lenses delete vertices");
}

/// Step back and forward again reproduces the same events for every algorithm variant
/// (refinement is deterministic), and the state after a seek is the state of a fresh run.
#[test]
fn every_variant_replays_exactly() {
    use refinery_engine::{InteriorBound, TerminatorOptions};
    let text =
        std::fs::read_to_string(common::cases_dir().join("star_random_20.poly")).expect("case");
    let pslg = refinery_engine::poly::parse_poly(&text, None)
        .expect("parse")
        .pslg;
    let base = Params {
        min_angle: 28.0,
        ..Params::default()
    };
    let variants = [
        Params {
            encroachment: Encroachment::Chew,
            ..base.clone()
        },
        Params {
            terminator: Some(TerminatorOptions::default()),
            encroachment: Encroachment::DiametralLens,
            ..base.clone()
        },
        Params {
            terminator: Some(TerminatorOptions::default()),
            range_restricted: true,
            offcenter: true,
            ..base.clone()
        },
        Params {
            interior: Some(InteriorBound::RadiusGuarded),
            terminator: Some(TerminatorOptions::default()),
            ..base.clone()
        },
        Params {
            corner_lop: true,
            ..base.clone()
        },
    ];
    for p in variants {
        let mut t = Timeline::new(Refiner::new(&pslg, p.clone()).expect("valid"));
        let s = t.run();
        let n = t.position();
        assert!(n > 10, "{p:?}");
        let all: Vec<Event> = t.events().to_vec();
        t.seek(n / 2);
        assert_eq!(t.position(), n / 2);
        t.current().check().expect("valid after seek");
        let mut fresh = Refiner::new(&pslg, p.clone()).expect("valid");
        for _ in 0..n / 2 {
            fresh.step();
        }
        assert!(fresh.mesh() == t.current().mesh(), "{p:?}");
        let s2 = t.run();
        assert_eq!(s, s2);
        assert_eq!(all, t.events());
    }
}

/// Between two geometric checkpoints the trailing one moves up in place (a copy of the
/// current state into its own arrays): each checkpoint a long sparse run keeps, the trailing
/// one included, is the state a plain run reaches at its step.
#[test]
fn a_trailing_checkpoint_moved_in_place_is_the_state_at_its_step() {
    use refinery_engine::timeline::TRAIL;
    // 246,976 steps: the trail is taken at 5·TRAIL (after the geometric 4·TRAIL), moved in
    // place to 6·TRAIL and 7·TRAIL, and at the end replayed to within 256 steps of the last.
    let (r, t) = sparse_run(2.9e-6);
    let end = t.position();
    assert!(end > 7 * TRAIL && end < 8 * TRAIL, "a run of {end} steps");
    let steps = t.checkpoint_steps();
    let near = (end - 1) / 256 * 256;
    let mut want: Vec<u64> = std::iter::once(0)
        .chain((0..).map(|k| 256u64 << k).take_while(|&s| s <= end))
        .collect();
    want.push(near);
    assert_eq!(
        steps, want,
        "{end} steps: the geometric checkpoints and the trail"
    );
    let mut plain = r;
    for &s in &steps {
        while plain.steps() < s {
            plain.step();
        }
        let cp = t.refiner_at(s);
        assert!(plain.mesh() == cp.mesh(), "the checkpoint at {s}");
        assert_eq!(plain.steiner_count(), cp.steiner_count(), "at {s}");
    }
}

/// A run again after seeks back finds the trailing checkpoint ahead of it: the checkpoints
/// stay sorted, without duplicates, and a step back from there is still exact.
#[test]
fn a_run_after_seeking_back_keeps_the_checkpoints_sorted() {
    use refinery_engine::timeline::TRAIL;
    let (r, mut t) = sparse_run(2.9e-6);
    // Seeks leave checkpoints near 6.5·TRAIL and 5.9·TRAIL; the trail stays near the end.
    t.seek(6 * TRAIL + TRAIL / 2);
    t.seek(6 * TRAIL - TRAIL / 10);
    // A run (sparse, as the app's run to a breakpoint) past 6·TRAIL, stopped there.
    t.set_sparse(true);
    while t.position() < 6 * TRAIL + 10 {
        t.step();
    }
    t.set_sparse(false);
    let steps = t.checkpoint_steps();
    assert!(
        steps.windows(2).all(|w| w[0] < w[1]),
        "checkpoints out of order or repeated: {steps:?}"
    );
    t.back();
    let mut plain = r;
    while plain.steps() < t.position() {
        plain.step();
    }
    assert!(plain.mesh() == t.current().mesh());
}
