//! The Terminator (§6.3–6.4) on every PSLG of `../shared/cases/`: termination at 20.7°, 25°,
//! 30° and 33°, with diametral circles and with lenses, not by the Steiner budget; the
//! invariant checker on every final mesh; Table 1's bounds on the smallest angle
//! (Theorem 12 and its lens variant); every triangle left below the bound has a circumcenter
//! that encroaches upon a subsegment cluster; with circles no subsegment stays encroached.

use refinery_engine::cluster::smallest_domain_angle;
use refinery_engine::geometry::{circumcenter, encroaches, min_angle_deg, tri_shape};
use refinery_engine::poly::parse_poly;
use refinery_engine::trace::SubsegRef;
use refinery_engine::{Encroachment, Params, Pslg, Refiner, Stop, TerminatorOptions};
use std::path::{Path, PathBuf};

fn cases_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/cases")
}

fn cases() -> Vec<(String, Pslg)> {
    let mut out = Vec::new();
    let mut names: Vec<PathBuf> = std::fs::read_dir(cases_dir())
        .expect("../shared/cases beside the checkout")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "poly"))
        .collect();
    names.sort();
    for p in names {
        let text = std::fs::read_to_string(&p).expect("read");
        let parsed = parse_poly(&text, None).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        let name = p.file_stem().expect("ok").to_string_lossy().into_owned();
        out.push((name, parsed.pslg));
    }
    assert_eq!(out.len(), 52, "the 52 shared cases");
    out
}

/// Table 1: the smallest angle the Terminator guarantees for smallest input angle φ ≤ 60°.
fn table1_bound(phi: f64, rule: Encroachment) -> f64 {
    let h = (phi.min(60.0) / 2.0).to_radians().sin();
    match rule {
        Encroachment::DiametralLens => ((3f64.sqrt() / 2.0) * h).asin().to_degrees(),
        _ => (h / 2f64.sqrt()).asin().to_degrees(),
    }
}

/// Does `p` encroach upon a subsegment that belongs to a subsegment cluster?
fn encroaches_cluster(r: &Refiner, rule: Encroachment, p: refinery_engine::Point) -> bool {
    let m = r.mesh();
    for t in m.triangles() {
        for k in 0..3 {
            let e = t.edge(k);
            if !m.is_subsegment(e) {
                continue;
            }
            let (x, y) = (m.pt(m.org(e)), m.pt(m.dest(e)));
            if !encroaches(rule, x, y, p) {
                continue;
            }
            let s = SubsegRef {
                seg: m.segment_of(e).unwrap_or(u32::MAX),
                ends: [m.org(e), m.dest(e)],
            };
            if r.clusters_of(&s).iter().any(|c| c.is_some()) {
                return true;
            }
        }
    }
    false
}

fn run_case(name: &str, pslg: &Pslg, angle: f64, rule: Encroachment) -> usize {
    let params = Params {
        min_angle: angle,
        encroachment: rule,
        terminator: Some(TerminatorOptions::default()),
        max_steiner: Some(400_000),
        ..Params::default()
    };
    let mut r = Refiner::new(pslg, params).unwrap_or_else(|e| panic!("{name}: {e}"));
    let phi = smallest_domain_angle(r.mesh());
    let s = r.run();
    let what = format!("{name} at {angle}° with {rule:?}");
    assert_eq!(s.stop, Stop::Converged, "{what}: {s:?}");
    r.check().unwrap_or_else(|e| panic!("{what}: {e}"));
    // Table 1 (Theorem 12; §6.4 for lenses).
    let bound = table1_bound(phi, rule).min(angle);
    assert!(
        s.min_angle >= bound - 1e-9,
        "{what}: smallest angle {} below Table 1's {bound} (φ = {phi})",
        s.min_angle
    );
    // Every triangle left with a non-input angle below θ encroaches upon a cluster.
    let m = r.mesh();
    let b = r.ratio_bound();
    let mut left = 0;
    for t in m.triangles() {
        let [p, q, w] = m.tri_points(t);
        let shape = tri_shape(p, q, w);
        if r.non_input_ratio(t, &shape) <= b {
            continue;
        }
        left += 1;
        let cc = circumcenter(p, q, w).expect("nondegenerate");
        assert!(
            encroaches_cluster(&r, rule, cc),
            "{what}: triangle {:?} (min angle {:.3}°) is below the bound but its circumcenter \
             encroaches upon no subsegment cluster",
            m.triangle(t),
            min_angle_deg(p, q, w)
        );
    }
    assert_eq!(left, s.bad_remaining, "{what}");
    // With circles the final mesh has no encroached subsegment (§6.3), so it is Delaunay.
    if rule == Encroachment::DiametralCircle {
        assert!(
            r.encroached_subsegments().is_empty(),
            "{what}: {:?}",
            r.encroached_subsegments().first()
        );
    }
    s.triangles
}

#[test]
fn terminator_terminates_on_every_case_with_table1_bounds() {
    let mut total = 0;
    for (name, pslg) in cases() {
        for angle in [20.7, 25.0, 30.0, 33.0] {
            for rule in [Encroachment::DiametralCircle, Encroachment::DiametralLens] {
                total += run_case(&name, &pslg, angle, rule);
            }
        }
    }
    assert!(total > 100_000, "{total}");
}

#[test]
fn declined_splits_are_reported_and_not_retried() {
    // Fig. 20's configuration: a 1° angle next to a 179° one.
    let text =
        std::fs::read_to_string(cases_dir().join("three_seg_phi1_next179.poly")).expect("ok");
    let pslg = parse_poly(&text, None).expect("parse").pslg;
    let params = Params {
        min_angle: 25.0,
        terminator: Some(TerminatorOptions::default()),
        ..Params::default()
    };
    let mut r = Refiner::new(&pslg, params).expect("ok");
    let mut declines = Vec::new();
    let mut declined_subsegments = 0;
    loop {
        let ev = r.step();
        match &ev {
            refinery_engine::Event::DeclineSplit { tri, declined, .. } => {
                assert!(!declined.is_empty());
                declined_subsegments += declined.len();
                for d in declined {
                    match &d.why {
                        refinery_engine::trace::DeclineWhy::Terminator {
                            failed, r_min, d, ..
                        } => {
                            // A failed: r_min < d.
                            assert!(failed.contains('A') && r_min < d, "{failed} {r_min} {d}");
                        }
                        other => panic!("{other:?}"),
                    }
                }
                assert!(
                    ev.describe().contains("SPLITPERMITTED"),
                    "{}",
                    ev.describe()
                );
                declines.push(*tri);
            }
            refinery_engine::Event::RejectCircumcenter { declined, .. } => {
                declined_subsegments += declined.len();
            }
            refinery_engine::Event::Finished(s) => {
                // Every declined subsegment is counted, in both kinds of event.
                assert_eq!(s.declined, declined_subsegments);
                break;
            }
            _ => {}
        }
    }
    assert!(
        !declines.is_empty(),
        "the 1° angle makes the Terminator decline"
    );
    // A triangle whose splits were declined is never taken again (Appendix A).
    let mut sorted = declines.clone();
    sorted.sort_unstable();
    sorted.dedup();
    assert_eq!(
        sorted.len(),
        declines.len(),
        "a declined triangle was retried"
    );
}

/// §6.4: with lenses, a declined split deletes no vertices — every deletion is followed by
/// the split of the subsegment it was made for.
#[test]
fn lens_deletions_happen_only_before_a_split() {
    let (mut total_deletions, mut total_declines) = (0, 0);
    for name in ["star_random_200", "fan_uneven_24", "interior_angle_1"] {
        let text = std::fs::read_to_string(cases_dir().join(format!("{name}.poly"))).expect("case");
        let pslg = parse_poly(&text, None).expect("parse").pslg;
        let params = Params {
            min_angle: 30.0,
            encroachment: Encroachment::DiametralLens,
            terminator: Some(TerminatorOptions::default()),
            ..Params::default()
        };
        let mut r = Refiner::new(&pslg, params).expect("valid");
        let mut pending: Option<[refinery_engine::mesh::VertexId; 2]> = None;
        let (mut deletions, mut declines) = (0, 0);
        loop {
            let ev = r.step();
            match &ev {
                refinery_engine::Event::DeleteVertex { subsegment, .. } => {
                    let mut ends = subsegment.ends;
                    ends.sort_unstable();
                    if let Some(p) = pending {
                        assert_eq!(p, ends, "{name}: deletions for two subsegments");
                    }
                    pending = Some(ends);
                    deletions += 1;
                }
                refinery_engine::Event::RejectCircumcenter { declined, .. }
                    if pending.is_none() =>
                {
                    declines += declined.len();
                }
                refinery_engine::Event::SplitSubsegment { subsegment, .. } => {
                    let mut ends = subsegment.ends;
                    ends.sort_unstable();
                    if let Some(p) = pending.take() {
                        assert_eq!(p, ends, "{name}: split of another subsegment");
                    }
                }
                refinery_engine::Event::Finished(s) => {
                    assert_eq!(s.stop, Stop::Converged, "{name}");
                    assert!(pending.is_none(), "{name}: a deletion without its split");
                    break;
                }
                other => {
                    if matches!(other, refinery_engine::Event::DeclineSplit { .. }) {
                        declines += 1;
                    }
                    assert!(
                        pending.is_none(),
                        "{name}: {} after a deletion",
                        other.kind()
                    );
                }
            }
        }
        total_deletions += deletions;
        total_declines += declines;
        r.check().expect("valid mesh");
    }
    assert!(
        total_deletions > 0 && total_declines > 0,
        "{total_deletions} deletions, {total_declines} declines"
    );
}
