//! Concentric circular shells (§6.2, Fig. 25): with them, Ruppert's algorithm stops splitting
//! the subsegments at a small input angle in an endless mutual encroachment (Fig. 24), and
//! skinny triangles whose small angle is an input angle are left alone.

mod common;
use common::run_checked;
use refinery_engine::poly::parse_poly;
use refinery_engine::{Event, Params, Pslg, Refiner, Stop};

fn case(name: &str) -> Pslg {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(format!("../../../shared/cases/{name}.poly"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    parse_poly(&text, None).expect("case parses").pslg
}

#[test]
fn shells_end_the_cascade_at_small_input_angles() {
    for name in [
        "wedge_5",
        "wedge_10",
        "wedge_30",
        "fan_36",
        "fan_12",
        "interior_angle_10",
    ] {
        let p = case(name);
        let params = Params {
            min_angle: 20.7,
            shells: true,
            ..Params::default()
        };
        let (r, s) = run_checked(&p, params.clone());
        assert_eq!(s.stop, Stop::Converged, "{name}: {s:?}");
        assert!(s.complete, "{name}: {s:?}");
        r.check_quality().unwrap_or_else(|e| panic!("{name}: {e}"));
        // Without shells the same input runs into the precision floor.
        let (_, plain) = run_checked(
            &p,
            Params {
                shells: false,
                ..params
            },
        );
        if name.starts_with("wedge_5") || name.starts_with("fan_36") {
            assert_ne!(plain.stop, Stop::Converged, "{name}: {plain:?}");
            assert!(
                plain.steiner > s.steiner,
                "{name}: shells should need fewer vertices"
            );
        }
    }
}

#[test]
fn shell_splits_sit_at_powers_of_two_from_the_apex() {
    let p = case("wedge_5");
    let mut r = Refiner::new(
        &p,
        Params {
            min_angle: 20.7,
            max_area: Some(0.002),
            shells: true,
            ..Params::default()
        },
    )
    .expect("valid");
    let mut shells = 0;
    loop {
        let ev = r.step();
        if let Event::SplitSubsegment {
            subsegment,
            at,
            how: refinery_engine::trace::SplitKind::Shell,
            ..
        } = &ev
        {
            shells += 1;
            // One end is the apex; the distance from it is a power of two.
            let d = subsegment
                .ends
                .iter()
                .map(|&v| r.mesh().pt(v).dist(*at))
                .fold(f64::INFINITY, f64::min);
            let dmax = subsegment
                .ends
                .iter()
                .map(|&v| r.mesh().pt(v).dist(*at))
                .fold(0.0, f64::max);
            let k = d.log2().round();
            let k2 = dmax.log2().round();
            let pow = |k: f64| 2f64.powf(k);
            assert!(
                ((d - pow(k)).abs() <= 1e-12 * d) || ((dmax - pow(k2)).abs() <= 1e-12 * dmax),
                "split at {d} / {dmax} from the ends"
            );
            assert!(ev.describe().contains("concentric shell"));
        }
        if matches!(ev, Event::Finished(_)) {
            break;
        }
    }
    assert!(shells > 0);
    let s = r.summary().expect("finished");
    assert!(s.complete, "{s:?}");
    r.check().expect("valid mesh");
}
