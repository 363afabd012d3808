//! Subsegment clusters in closed stars (§6.3): every gap at the apex below 60°, so all the
//! subsegments at the apex form one cluster, and every declined split at the apex must report
//! that cluster's smallest angle φ_min — the smallest gap, computed here from the input
//! coordinates — wherever around the apex the smallest gap lies (just clockwise of a
//! subsegment included). Condition A's r_min = |s| sin(φ_min / 2) rests on it.

mod common;

use common::Rng;
use refinery_engine::trace::DeclineWhy;
use refinery_engine::{Event, Params, Point, Pslg, Refiner, TerminatorOptions};

/// A star of `k` spokes from the origin with uneven gaps (all below 60°), the spokes' ends
/// joined into a polygon. Returns the PSLG and its smallest gap in degrees.
fn closed_star(rng: &mut Rng, k: usize) -> (Pslg, f64) {
    // Gaps: random weights, scaled to 360°, redrawn until every gap is below 58°.
    let gaps = loop {
        let mut w: Vec<f64> = (0..k).map(|_| rng.range(0.05, 1.0)).collect();
        // One much smaller gap at a random place.
        let i = rng.below(k);
        w[i] *= rng.range(0.01, 0.2);
        let sum: f64 = w.iter().sum();
        let g: Vec<f64> = w.iter().map(|x| x * 360.0 / sum).collect();
        if g.iter().all(|&x| x < 58.0) {
            break g;
        }
    };
    let start = rng.range(0.0, 360.0);
    let mut vertices = vec![Point::new(0.0, 0.0)];
    let mut a = start;
    for (j, g) in gaps.iter().enumerate() {
        let r = rng.range(0.6, 1.4);
        vertices.push(Point::new(
            r * a.to_radians().cos(),
            r * a.to_radians().sin(),
        ));
        a += g;
        let _ = j;
    }
    let mut segments = Vec::new();
    for j in 1..=k {
        segments.push([0, j]);
        segments.push([j, if j == k { 1 } else { j + 1 }]);
    }
    // The smallest gap from the coordinates themselves.
    let ang = |p: Point| p.y.atan2(p.x).to_degrees().rem_euclid(360.0);
    let mut dirs: Vec<f64> = vertices[1..].iter().map(|&p| ang(p)).collect();
    dirs.sort_by(f64::total_cmp);
    let mut min_gap = 360.0 - dirs[k - 1] + dirs[0];
    for w in dirs.windows(2) {
        min_gap = min_gap.min(w[1] - w[0]);
    }
    (
        Pslg {
            vertices,
            segments,
            ..Pslg::default()
        },
        min_gap,
    )
}

#[test]
fn every_decline_at_a_closed_star_reports_its_smallest_gap() {
    let mut rng = Rng(0x5EED_57A2);
    let mut declines = 0;
    for case in 0..40 {
        let k = 7 + rng.below(12);
        let (p, min_gap) = closed_star(&mut rng, k);
        let params = Params {
            min_angle: 30.0,
            terminator: Some(TerminatorOptions::default()),
            max_steiner: Some(20_000),
            ..Params::default()
        };
        let mut r = Refiner::new(&p, params).expect("a valid star");
        let apex = r.input_map()[0];
        loop {
            let ev = r.step();
            let declined = match &ev {
                Event::DeclineSplit { declined, .. } => declined.clone(),
                Event::RejectCircumcenter { declined, .. } => declined.clone(),
                Event::Finished(_) => break,
                _ => continue,
            };
            for d in declined {
                if let DeclineWhy::Terminator {
                    apex: a,
                    cluster_angle,
                    ..
                } = d.why
                {
                    if a != apex {
                        continue;
                    }
                    declines += 1;
                    assert!(
                        (cluster_angle - min_gap).abs() < 1e-7,
                        "star {case} ({k} spokes): a decline reports φ_min = {cluster_angle}°, \
                         the smallest gap is {min_gap}°"
                    );
                }
            }
        }
    }
    assert!(
        declines > 20,
        "only {declines} declines at the apices: the test saw too little"
    );
}
