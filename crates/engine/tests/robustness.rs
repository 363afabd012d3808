//! Hostile and degenerate input: every input is answered with a valid mesh or a clear error,
//! never a panic, a hang or a silently wrong mesh. Seeded random PSLGs with random parameters
//! (the same generators as the cargo-fuzz targets in `fuzz/`, with smaller budgets), random
//! step / step-back sequences, the degenerate inputs named in the robustness issue, and
//! malformed `.poly` files.

mod common;
use common::Rng;
use refinery_engine::poly::{parse_node, parse_poly};
use refinery_engine::{
    Encroachment, InteriorBound, Params, Point, Pslg, QueueOrder, RadiusRule, Refiner, SteinerBan,
    Stop, TerminatorOptions, Timeline,
};

/// Refines `p` with `params` under a small budget; the result must be an error with a
/// message, or a mesh that passes the checker and says how it stopped.
fn answer(p: &Pslg, params: Params, what: &str) -> Option<refinery_engine::Summary> {
    match Refiner::new(p, params) {
        Err(e) => {
            assert!(
                !e.to_string().is_empty(),
                "{what}: an error without a message"
            );
            None
        }
        Ok(mut r) => {
            r.check()
                .unwrap_or_else(|e| panic!("{what}: initial mesh invalid: {e}"));
            let s = r.run();
            r.check()
                .unwrap_or_else(|e| panic!("{what}: final mesh invalid: {e}"));
            // The summary's sentence says how it stopped.
            let why = s.stop.describe();
            match s.stop {
                Stop::Converged => assert!(why.contains("completed"), "{what}: {why}"),
                Stop::SteinerBudget => assert!(why.contains("budget"), "{what}: {why}"),
                Stop::PrecisionLimit => assert!(why.contains("precision"), "{what}: {why}"),
                Stop::StepLimit => assert!(why.contains("step limit"), "{what}: {why}"),
            }
            if s.complete {
                assert_eq!(s.stop, Stop::Converged, "{what}");
                assert_eq!(s.bad_remaining, 0, "{what}");
            }
            Some(s)
        }
    }
}

/// A hostile random PSLG: random points (with duplicates, near-duplicates, collinear runs,
/// wild scales), random segments (crossing, overlapping, degenerate), random holes.
pub fn hostile_pslg(rng: &mut Rng) -> Pslg {
    let mut p = Pslg::default();
    let scale = match rng.below(5) {
        0 => 1e-9,
        1 => 1e9,
        2 => 1.0,
        3 => 1e3,
        _ => 1e-3,
    };
    let offset = if rng.below(4) == 0 { 1e9 } else { 0.0 };
    let n = 3 + rng.below(25);
    for _ in 0..n {
        let q = match rng.below(6) {
            // a duplicate
            0 if !p.vertices.is_empty() => p.vertices[rng.below(p.vertices.len())],
            // a near duplicate
            1 if !p.vertices.is_empty() => {
                let v = p.vertices[rng.below(p.vertices.len())];
                Point::new(v.x + scale * 1e-13 * rng.f(), v.y)
            }
            // on a line
            2 => {
                let t = rng.f();
                Point::new(
                    offset + scale * t,
                    offset + scale * (0.5 * t + 1e-12 * rng.f()),
                )
            }
            // on a grid (cocircular and collinear quadruples)
            3 => Point::new(
                offset + scale * rng.below(4) as f64,
                offset + scale * rng.below(4) as f64,
            ),
            _ => Point::new(offset + scale * rng.f(), offset + scale * rng.f()),
        };
        p.vertices.push(q);
    }
    // A box around everything most of the time, so there is a domain.
    if rng.below(4) != 0 {
        let (lo, hi) = p
            .bbox()
            .unwrap_or((Point::new(0.0, 0.0), Point::new(1.0, 1.0)));
        let m = (hi.x - lo.x).max(hi.y - lo.y).max(scale) * 0.1;
        p.add_polygon(&[
            Point::new(lo.x - m, lo.y - m),
            Point::new(hi.x + m, lo.y - m),
            Point::new(hi.x + m, hi.y + m),
            Point::new(lo.x - m, hi.y + m),
        ]);
    }
    let nv = p.vertices.len();
    for _ in 0..rng.below(20) {
        let a = rng.below(nv);
        let b = if rng.below(10) == 0 { a } else { rng.below(nv) };
        p.segments.push([a, b]);
    }
    if rng.below(3) == 0 {
        let v = p.vertices[rng.below(nv)];
        p.holes
            .push(Point::new(v.x + scale * 0.01, v.y + scale * 0.01));
    }
    p
}

/// Random parameters across the whole algorithm set.
pub fn random_params(rng: &mut Rng, budget: usize) -> Params {
    let encroachment = [
        Encroachment::DiametralCircle,
        Encroachment::DiametralLens,
        Encroachment::Chew,
    ][rng.below(3)];
    // Chew's rule with the Terminator is refused (§6.4, Fig. 31): never drawn together.
    let terminator = if rng.below(2) == 0 && encroachment != Encroachment::Chew {
        let bits = rng.below(64);
        Some(TerminatorOptions {
            a: bits & 1 != 0,
            b: bits & 2 != 0,
            c: bits & 4 != 0,
            d: bits & 8 != 0,
            e: bits & 16 != 0,
            f: bits & 32 != 0,
            radius: if rng.below(2) == 0 {
                RadiusRule::Grandparent
            } else {
                RadiusRule::ShortestEdge
            },
        })
    } else {
        None
    };
    let corner_lop = rng.below(5) == 0;
    // -Y and -YY (never with corner-lopping, which puts vertices on segments).
    let no_steiner = match rng.below(6) {
        _ if corner_lop => SteinerBan::Off,
        0 => SteinerBan::Boundary,
        1 => SteinerBan::Segments,
        _ => SteinerBan::Off,
    };
    Params {
        min_angle: rng.range(0.0, 40.0),
        max_area: if rng.below(3) == 0 {
            Some(10f64.powf(rng.range(-6.0, 1.0)))
        } else {
            None
        },
        encroachment,
        queue: [QueueOrder::Fifo, QueueOrder::Heap, QueueOrder::Buckets][rng.below(3)],
        max_steiner: Some(budget),
        convex_hull: rng.below(5) == 0,
        keep_exterior: false,
        shells: rng.below(3) == 0,
        terminator,
        range_restricted: rng.below(4) == 0,
        interior: [
            None,
            Some(InteriorBound::SegmentFree),
            Some(InteriorBound::RadiusGuarded),
        ][rng.below(3)],
        corner_lop,
        offcenter: rng.below(3) == 0,
        mpw: false,
        local_shells: rng.below(2) == 0,
        presplit: rng.below(2) == 0,
        wide_apices: rng.below(2) == 0,
        coarsen: rng.below(2) == 0,
        no_steiner,
        // A size field now and then (its floor ends refinement wherever it goes to zero).
        size: (rng.below(6) == 0).then(|| "abs(sin(3*x) * cos(2*y)) * 0.2".to_string()),
        size_floor: None,
        holes_auto: rng.below(4) == 0,
    }
}

#[test]
fn hostile_random_pslgs_with_random_parameters() {
    let mut rng = Rng(0xF0CC_ACC1);
    let (mut meshes, mut errors) = (0, 0);
    for i in 0..400 {
        let p = hostile_pslg(&mut rng);
        let params = random_params(&mut rng, 1500);
        // On failure the message carries the PSLG as a .poly, to reproduce the case.
        let what = format!(
            "case {i} {params:?}\n{}",
            refinery_engine::poly::write_poly(&p, 1)
        );
        match answer(&p, params.clone(), &what) {
            Some(_) => meshes += 1,
            None => errors += 1,
        }
    }
    // Both kinds of answer occur: the generator is hostile but not hopeless.
    assert!(
        meshes > 100 && errors > 10,
        "{meshes} meshes, {errors} errors"
    );
}

#[test]
fn random_step_and_step_back_sequences_replay_exactly() {
    let mut rng = Rng(0x57E9);
    for i in 0..40 {
        let p = common::random_pslg(&mut rng, common::KINDS[i % common::KINDS.len()]);
        let params = random_params(&mut rng, 800);
        let Ok(r) = Refiner::new(&p, params.clone()) else {
            continue;
        };
        let mut t = Timeline::new(r);
        for _ in 0..60 {
            match rng.below(4) {
                0 | 1 => {
                    for _ in 0..1 + rng.below(30) {
                        t.step();
                    }
                }
                2 => t.back(),
                _ => {
                    let n = t.known_steps().max(1);
                    t.seek(rng.below(n as usize + 1) as u64);
                }
            }
            t.current()
                .check()
                .unwrap_or_else(|e| panic!("case {i} at {} {params:?}: {e}", t.position()));
        }
        // The state at the current position is what a fresh run reaches in as many steps.
        let mut fresh = Refiner::new(&p, params).expect("valid");
        for _ in 0..t.position() {
            fresh.step();
        }
        assert!(fresh.mesh() == t.current().mesh(), "case {i}");
    }
}

fn pts(v: &[(f64, f64)]) -> Vec<Point> {
    v.iter().map(|&(x, y)| Point::new(x, y)).collect()
}

#[test]
fn degenerate_inputs_get_a_mesh_or_a_clear_error() {
    let base = Params {
        min_angle: 25.0,
        max_steiner: Some(20_000),
        ..Params::default()
    };
    // All points collinear: no domain.
    let line = Pslg {
        vertices: pts(&[(0.0, 0.0), (1.0, 1.0), (2.0, 2.0), (3.0, 3.0)]),
        segments: vec![[0, 3]],
        ..Pslg::default()
    };
    let e = Refiner::new(&line, base.clone()).expect_err("collinear");
    assert!(!e.to_string().is_empty());
    // All points cocircular, as the convex hull.
    let circle: Vec<Point> = (0..64)
        .map(|i| {
            let t = i as f64 * std::f64::consts::TAU / 64.0;
            Point::new(t.cos(), t.sin())
        })
        .collect();
    let s = answer(
        &Pslg {
            vertices: circle.clone(),
            ..Pslg::default()
        },
        Params {
            convex_hull: true,
            ..base.clone()
        },
        "cocircular hull",
    )
    .expect("a mesh");
    assert!(s.complete, "{s:?}");
    // Duplicates and near-duplicates (1e-13 apart) on a polygon.
    let mut dup = Pslg::polygon(&pts(&[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]));
    dup.vertices
        .extend(pts(&[(0.5, 0.5), (0.5, 0.5), (0.5 + 1e-13, 0.5)]));
    let s = answer(&dup, base.clone(), "duplicates").expect("a mesh");
    assert_eq!(s.stop, Stop::Converged);
    // Segments crossing at a shallow angle (1e-6 rad).
    let mut shallow = Pslg::polygon(&pts(&[(-1.0, -1.0), (2.0, -1.0), (2.0, 1.0), (-1.0, 1.0)]));
    let k = shallow.vertices.len();
    shallow
        .vertices
        .extend(pts(&[(0.0, 0.0), (1.0, 0.0), (0.0, -5e-7), (1.0, 5e-7)]));
    shallow.segments.extend([[k, k + 1], [k + 2, k + 3]]);
    let s = answer(
        &shallow,
        Params {
            terminator: Some(TerminatorOptions::default()),
            ..base.clone()
        },
        "shallow crossing",
    )
    .expect("a mesh");
    assert_ne!(s.stop, Stop::StepLimit);
    // A nearly collinear chain (1e-12).
    let chain: Vec<Point> = (0..=20)
        .map(|i| Point::new(i as f64 / 20.0, if i % 2 == 0 { 0.0 } else { 1e-12 }))
        .chain([Point::new(1.0, 1.0), Point::new(0.0, 1.0)])
        .collect();
    answer(&Pslg::polygon(&chain), base.clone(), "near-collinear chain").expect("a mesh");
    // Coordinates near 1e9, near 1e-9, and a 1e9 box with a unit feature.
    for (s, o) in [(1.0, 1e9), (1e-9, 0.0), (1e9, 0.0)] {
        let sq = Pslg::polygon(&pts(&[(o, o), (o + s, o), (o + s, o + s), (o, o + s)]));
        let r = answer(&sq, base.clone(), &format!("scale {s} offset {o}")).expect("a mesh");
        assert!(r.complete, "{r:?}");
    }
    let mut mixed = Pslg::polygon(&pts(&[(0.0, 0.0), (1e9, 0.0), (1e9, 1e9), (0.0, 1e9)]));
    mixed.add_polygon(&pts(&[
        (5e8, 5e8),
        (5e8 + 1.0, 5e8),
        (5e8 + 1.0, 5e8 + 1.0),
        (5e8, 5e8 + 1.0),
    ]));
    let r = answer(&mixed, base.clone(), "1e9 box, unit feature").expect("a mesh");
    assert_eq!(r.stop, Stop::Converged, "{r:?}");
    // Angle bounds 0 and above 45°: 0 only respects the area; 50° ends by the budget and says so.
    let sq = Pslg::unit_square();
    let r0 = answer(
        &sq,
        Params {
            min_angle: 0.0,
            max_area: Some(0.01),
            ..base.clone()
        },
        "angle 0",
    )
    .expect("a mesh");
    assert!(r0.complete);
    let r50 = answer(
        &Pslg::square_with_hole(),
        Params {
            min_angle: 50.0,
            max_steiner: Some(3000),
            ..base.clone()
        },
        "angle 50",
    )
    .expect("a mesh");
    assert_eq!(r50.stop, Stop::SteinerBudget, "{r50:?}");
    assert!(!r50.complete);
    assert!(r50.stop.describe().contains("budget"));
    // Area bound 1e-12 on a unit square: the budget ends it.
    let tiny = answer(
        &sq,
        Params {
            max_area: Some(1e-12),
            max_steiner: Some(5000),
            ..base.clone()
        },
        "area 1e-12",
    )
    .expect("a mesh");
    assert_eq!(tiny.stop, Stop::SteinerBudget);
}

#[test]
fn a_hundred_thousand_input_vertices() {
    let p = Pslg::smooth_polygon(100_000);
    let s = answer(
        &p,
        Params {
            min_angle: 20.0,
            max_steiner: Some(50_000),
            ..Params::default()
        },
        "1e5-gon",
    )
    .expect("a mesh");
    assert!(s.triangles >= 99_998);
}

#[test]
fn malformed_poly_files_are_errors_with_a_line() {
    let cases: &[(&str, &str)] = &[
        ("", "empty"),
        ("4 2 0 0\n1 0 0\n2 1 0\n", "missing vertices"),
        (
            "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n2 0\n1 1 2\n",
            "missing segments",
        ),
        (
            "3 2 0 0\n1 0 0\n2 1 zero\n3 0 1\n0 0\n0\n",
            "a word for a number",
        ),
        (
            "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n1 0\n1 1 -4\n0\n",
            "negative index",
        ),
        (
            "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n1 0\n1 1 99\n0\n",
            "index out of range",
        ),
        (
            "3 2 0 0\n1 0 0\n2 1e999 0\n3 0 1\n0 0\n0\n",
            "infinite coordinate",
        ),
        ("-3 2 0 0\n", "negative count"),
        ("99999999999999999999 2 0 0\n", "huge count"),
        ("3 2 0 0\n1 0\n2 1 0\n3 0 1\n0 0\n0\n", "a missing field"),
    ];
    for (text, what) in cases {
        match parse_poly(text, None) {
            Err(e) => {
                let m = e.to_string();
                assert!(m.contains("line") || text.is_empty(), "{what}: {m}");
            }
            Ok(f) => {
                // Parsed (the parser reads structure, not meaning): then the engine must
                // refuse it, with an error that names the culprit. Malformed input is never
                // meshed silently.
                let e = Refiner::new(&f.pslg, Params::default())
                    .err()
                    .unwrap_or_else(|| panic!("{what}: a malformed file was meshed"));
                let m = e.to_string();
                assert!(
                    m.contains("segment") || m.contains("vertex") || m.contains("vertices"),
                    "{what}: {m}"
                );
            }
        }
    }
    // Comments, CRLF, extra fields and huge (but finite) numbers are fine.
    let ok = "# a comment\r\n4 2 1 1 # attributes and markers\r\n1 0 0 7.5 1\r\n2 1e300 0 0 1\r\n\
              3 1e300 1e300 0 1\r\n4 0 1e300 0 1\r\n4 1\r\n1 1 2 5\r\n2 2 3 5\r\n3 3 4 5\r\n\
              4 4 1 5\r\n0\r\n";
    let f = parse_poly(ok, None).expect("valid");
    assert_eq!(f.pslg.vertices.len(), 4);
    // Coordinates of 1e300 are refused with a clear error (their products overflow).
    let e = Refiner::new(&f.pslg, Params::default()).expect_err("1e300 coordinates");
    assert!(e.to_string().contains("coordinates"), "{e}");
    assert!(parse_node("2 2 0 0\n1 0 0\n2 1 1\n",).is_ok());
}

#[test]
fn garbage_bytes_never_panic_the_parser() {
    let mut rng = Rng(0xBAD);
    let alphabet = b"0123456789 .-+eE#\n\r\t abcxyzNaninf";
    for _ in 0..3000 {
        let n = rng.below(200);
        let s: String = (0..n)
            .map(|_| alphabet[rng.below(alphabet.len())] as char)
            .collect();
        if let Ok(f) = parse_poly(&s, None) {
            answer(
                &f.pslg,
                Params {
                    max_steiner: Some(500),
                    ..Params::default()
                },
                &format!("{s:?}"),
            );
        }
        let _ = parse_node(&s);
    }
}
