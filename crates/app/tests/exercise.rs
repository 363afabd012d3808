//! Exercise mode (issue #19) through the player, as the widget uses it: the motion stops
//! before the event a question is about, the answer is judged against that event, the event
//! is shown, and the score survives stepping back. The reference events come from a run
//! without questions.

use refinery_app::exercise::{Answer, Exercise, Kind, Question};
use refinery_app::player::Player;
use refinery_engine::{Event, Params, Point, Timeline, VertexId};

/// The default square with a hole, refined finely enough to reject circumcenters.
fn player(kinds: Vec<Kind>) -> Player {
    let doc = refinery_app::doc::Document::default();
    let params = Params {
        max_area: Some(0.002),
        ..doc.params.clone()
    };
    let mut p = Player::default();
    p.exercise = Some(Exercise::new(kinds, None));
    p.load(Ok(Timeline::new(
        refinery_engine::Refiner::new(&doc.pslg, params).expect("valid"),
    )));
    p
}

fn first(events: &[Event], f: impl Fn(&Event) -> bool) -> usize {
    events.iter().position(f).expect("such an event")
}

fn reference() -> Vec<Event> {
    let mut p = player(vec![]);
    p.exercise = None;
    p.run_to_end();
    while p.is_running() {
        p.advance(0.0, 1.0);
    }
    p.timeline.expect("valid").events().to_vec()
}

fn awaiting(p: &Player) -> Option<Question> {
    p.exercise.as_ref().and_then(|x| x.awaiting.clone())
}

fn position(p: &Player) -> u64 {
    p.timeline.as_ref().map(|t| t.position()).unwrap_or(0)
}

#[test]
fn accept_or_reject_stops_before_the_rejection() {
    let events = reference();
    // The first rejected circumcenter (the questions before it are about insertions).
    let i = first(&events, |e| matches!(e, Event::RejectCircumcenter { .. }));
    let before = events[..i]
        .iter()
        .filter(|e| matches!(e, Event::InsertCircumcenter { .. }))
        .count() as u32;
    for (answer, right) in [(Answer::Reject, true), (Answer::Accept, false)] {
        let mut p = player(vec![Kind::AcceptOrReject]);
        p.play(true);
        let q = loop {
            for _ in 0..10_000 {
                p.advance(0.1, 1.0);
                if awaiting(&p).is_some() {
                    break;
                }
            }
            let q = awaiting(&p).expect("a question");
            if q.step == i as u64 + 1 {
                break q;
            }
            // An insertion before it: answered rightly, and on.
            assert!(matches!(
                events[q.step as usize - 1],
                Event::InsertCircumcenter { .. }
            ));
            let o = p.answer(&Answer::Accept).expect("judged");
            assert!(o.correct, "{}", o.feedback);
            p.play(true);
        };
        assert_eq!(q.kind, Kind::AcceptOrReject);
        assert_eq!(position(&p), i as u64, "stopped before the rejection");
        // Nothing moves forward while the question waits.
        p.step(5);
        p.advance(1.0, 1.0);
        assert_eq!(position(&p), i as u64);
        let o = p.answer(&answer).expect("judged");
        assert_eq!(o.correct, right, "{answer:?}: {}", o.feedback);
        assert_eq!(position(&p), i as u64 + 1, "the event is shown");
        let x = p.exercise.as_ref().expect("exercise");
        assert_eq!(
            (x.asked, x.correct),
            (before + 1, before + u32::from(right))
        );
        assert!(p.answer(&Answer::Accept).is_err(), "nothing to answer now");
    }
}

#[test]
fn a_point_within_the_tolerance_is_right_and_beyond_it_is_not() {
    let events = reference();
    let i = first(&events, |e| {
        matches!(
            e,
            Event::InsertCircumcenter { .. } | Event::SplitSubsegment { .. }
        )
    });
    let (at, local) = match &events[i] {
        Event::InsertCircumcenter { at, tri, .. } => {
            // The tolerance is relative to the bad triangle's shortest edge, computed here.
            let m = reference_refiner_at(i as u64);
            let p = tri.map(|v| m.mesh().pt(v));
            let shortest = p[0].dist(p[1]).min(p[1].dist(p[2])).min(p[2].dist(p[0]));
            (*at, refinery_app::exercise::POINT_TOLERANCE * shortest)
        }
        Event::SplitSubsegment { at, subsegment, .. } => {
            let m = reference_refiner_at(i as u64);
            let [a, b] = subsegment.ends.map(|v| m.mesh().pt(v));
            (
                *at,
                refinery_app::exercise::POINT_TOLERANCE / 2.0 * a.dist(b),
            )
        }
        _ => unreachable!(),
    };
    for (k, right) in [
        (0.0, true),
        (0.5, true),
        (0.95, true),
        (1.5, false),
        (20.0, false),
    ] {
        let mut p = player(vec![Kind::NextPoint]);
        p.step(1_000);
        let q = awaiting(&p).expect("a question");
        assert_eq!(q.step, i as u64 + 1);
        let tol = q.tolerance().expect("a point question");
        assert!(
            (tol - local).abs() <= 1e-12 * local,
            "tolerance {tol}, computed {local}"
        );
        // A wrong form is an error and counts nothing.
        assert!(p.answer(&Answer::Accept).is_err());
        let o = p
            .answer(&Answer::Point(Point::new(at.x + k * tol, at.y)))
            .expect("judged");
        assert_eq!(o.correct, right, "{k} x tolerance: {}", o.feedback);
    }
}

/// The refiner of the reference run (no questions) before step `n + 1`.
fn reference_refiner_at(n: u64) -> refinery_engine::Refiner {
    let doc = refinery_app::doc::Document::default();
    let params = Params {
        max_area: Some(0.002),
        ..doc.params.clone()
    };
    let mut r = refinery_engine::Refiner::new(&doc.pslg, params).expect("valid");
    for _ in 0..n {
        r.step();
    }
    r
}

#[test]
fn the_score_survives_stepping_back_and_no_step_is_asked_twice() {
    let mut p = player(Kind::ALL.to_vec());
    let mut answered = 0;
    for _ in 0..6 {
        p.step(1_000);
        if awaiting(&p).is_none() {
            break;
        }
        let q = awaiting(&p).expect("question");
        let a = match q.kind {
            Kind::AcceptOrReject => Answer::Accept,
            Kind::NextPoint => Answer::Point(Point::new(0.5, 0.5)),
            Kind::Encroached => Answer::Segment([VertexId(0), VertexId(1)]),
        };
        p.answer(&a).expect("judged");
        answered += 1;
    }
    assert!(answered >= 3, "{answered} questions");
    let score = |p: &Player| {
        let x = p.exercise.as_ref().expect("exercise");
        (x.asked, x.correct)
    };
    let before = score(&p);
    let at = position(&p);
    p.back(at);
    assert_eq!(position(&p), 0);
    assert_eq!(score(&p), before, "stepping back keeps the score");
    p.step(at);
    assert_eq!(
        position(&p),
        at,
        "questions already answered are not asked again"
    );
    assert_eq!(score(&p), before);
}

#[test]
fn encroached_accepts_the_subsegment_split() {
    let events = reference();
    let i = first(&events, |e| matches!(e, Event::SplitSubsegment { .. }));
    let Event::SplitSubsegment { subsegment, .. } = &events[i] else {
        unreachable!()
    };
    let mut p = player(vec![Kind::Encroached]);
    p.step(1_000);
    assert_eq!(awaiting(&p).expect("question").step, i as u64 + 1);
    let [a, b] = subsegment.ends;
    let o = p.answer(&Answer::Segment([b, a])).expect("judged");
    assert!(o.correct, "{}", o.feedback);
}

#[test]
fn answers_and_kinds_parse() {
    let v = |s: &str| serde_json::from_str::<serde_json::Value>(s).expect("json");
    assert_eq!(
        Answer::from_json(&v(r#"{"x": 1, "y": 2.5}"#)),
        Ok(Answer::Point(Point::new(1.0, 2.5)))
    );
    assert_eq!(
        Answer::from_json(&v(r#"{"segment": [3, 4]}"#)),
        Ok(Answer::Segment([VertexId(3), VertexId(4)]))
    );
    assert_eq!(Answer::from_json(&v(r#""reject""#)), Ok(Answer::Reject));
    assert!(Answer::from_json(&v(r#""maybe""#)).is_err());
    assert!(Answer::from_json(&v(r#"{"segment": [3]}"#)).is_err());
    assert_eq!(Kind::parse_list("all"), Ok(Kind::ALL.to_vec()));
    assert_eq!(
        Kind::parse_list("encroached, next-point"),
        Ok(vec![Kind::Encroached, Kind::NextPoint])
    );
    let e = Kind::parse_list("guess").expect_err("unknown");
    assert!(e.contains("accept-or-reject"), "{e}");
}

#[test]
fn a_jump_forward_stops_at_the_first_question_and_a_cap_ends_the_questions() {
    let events = reference();
    let i = first(&events, |e| matches!(e, Event::RejectCircumcenter { .. }));
    let mut p = player(vec![Kind::AcceptOrReject]);
    // The timeline slider or the JS API's seek: it stops where stepping would.
    p.seek(events.len() as u64);
    let q = awaiting(&p).expect("a question on the way");
    assert_eq!(position(&p) + 1, q.step);
    assert!(q.step <= i as u64 + 1);
    // With at most two questions, a run to the end asks two and then runs through.
    let mut p = player(vec![Kind::AcceptOrReject]);
    p.exercise = Some(Exercise::new(vec![Kind::AcceptOrReject], Some(2)));
    for _ in 0..3 {
        p.run_to_end();
        while p.is_running() {
            p.advance(0.0, 1.0);
        }
        if awaiting(&p).is_some() {
            p.answer(&Answer::Accept).expect("judged");
        }
    }
    let x = p.exercise.as_ref().expect("exercise");
    assert_eq!(x.asked, 2);
    assert!(x.finished());
    let t = p.timeline.as_ref().expect("valid");
    assert!(
        t.current().is_done(),
        "the run went on to the end after the cap"
    );
    assert_eq!(
        t.events().len(),
        events.len(),
        "the same refinement as without questions"
    );
}
