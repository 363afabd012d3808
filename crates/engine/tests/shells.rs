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

/// Triangle 1.6's rule for where shells apply ([`Params::local_shells`], the mesher's
/// default): at an apex of 60° or more a subsegment is split on a shell only while one
/// triangle spans from it to the other segment there. §6.2's shells at every apex make the
/// uneven pieces in the narrow gaps of a star-shaped outline encroach each other: the mesh of
/// a 1,000-vertex random star is much larger. Checked on the final meshes (triangle counts,
/// and no more triangles below the bound, angles measured here), and on the splits: with the local rule, a shell split
/// at a wide apex (no cluster) happens only where a triangle beside the subsegment has the
/// other segment at that apex.
#[test]
fn local_shells_split_wide_apices_at_midpoints_and_keep_meshes_small() {
    use refinery_engine::mesh::next;
    use refinery_engine::trace::SplitKind;
    let p = case("random_star_1000");
    let base = Params {
        min_angle: 30.0,
        encroachment: refinery_engine::Encroachment::BoundLens,
        terminator: Some(Default::default()),
        offcenter: true,
        queue: refinery_engine::QueueOrder::Shortest,
        ..Params::default()
    };
    let (mut sizes, mut belows) = (Vec::new(), Vec::new());
    for local in [true, false] {
        let mut r = Refiner::new(
            &p,
            Params {
                local_shells: local,
                ..base.clone()
            },
        )
        .expect("valid");
        let mut wide_shells = 0;
        loop {
            let before = if local { Some(r.clone()) } else { None };
            let ev = r.step();
            if let (
                Some(b),
                Event::SplitSubsegment {
                    subsegment,
                    how: SplitKind::Shell,
                    ..
                },
            ) = (&before, &ev)
            {
                // One end must allow it: an input vertex in a cluster there, or one where a
                // triangle beside the subsegment has the other segment at that end.
                let m = b.mesh();
                let [x, y] = subsegment.ends;
                let e = m.find_undirected(x, y).expect("the subsegment");
                let spanned = |v| {
                    [Some(e), m.twin(e)].into_iter().flatten().any(|h| {
                        let (n, pv) = (next(h), refinery_engine::mesh::prev(h));
                        [n, pv]
                            .into_iter()
                            .any(|g| m.is_subsegment(g) && (m.org(g) == v || m.dest(g) == v))
                    })
                };
                let allows = |v, o| {
                    b.vertex_info(v).kind == refinery_engine::VertexKind::Input
                        && (spanned(v)
                            || refinery_engine::cluster::cluster_at(m, v, o)
                                .is_some_and(|c| c.is_cluster()))
                };
                let clustered = |v, o| {
                    refinery_engine::cluster::cluster_at(m, v, o).is_some_and(|c| c.is_cluster())
                };
                if !clustered(x, y) && !clustered(y, x) {
                    wide_shells += 1;
                }
                assert!(
                    allows(x, y) || allows(y, x),
                    "a shell split of {x}-{y}: neither end is in a cluster or spanned"
                );
            }
            if let Event::Finished(s) = ev {
                assert_eq!(s.stop, Stop::Converged, "local={local}");
                break;
            }
        }
        // Triangles below the bound, their angles computed here from the coordinates.
        let m = r.mesh();
        let angle =
            |p: refinery_engine::Point, q: refinery_engine::Point, o: refinery_engine::Point| {
                let (u, v) = (p.sub(o), q.sub(o));
                (u.dot(v) / (u.norm2() * v.norm2()).sqrt())
                    .clamp(-1.0, 1.0)
                    .acos()
                    .to_degrees()
            };
        let below = m
            .triangles()
            .filter(|&t| {
                let [a, b, c] = m.tri_points(t);
                angle(b, c, a).min(angle(c, a, b)).min(angle(a, b, c)) < 30.0 - 1e-9
            })
            .count();
        if local {
            assert!(
                wide_shells > 0,
                "the local rule still uses shells where a triangle spans"
            );
        }
        eprintln!(
            "local={local}: {} triangles, {below} below 30°",
            m.num_triangles()
        );
        sizes.push(m.num_triangles());
        belows.push(below);
    }
    assert!(
        belows[0] <= belows[1],
        "local shells leave {} triangles below the bound, shells at every apex {}",
        belows[0],
        belows[1]
    );
    assert!(
        (sizes[0] as f64) < 0.85 * sizes[1] as f64,
        "local shells {} triangles, shells at every apex {}",
        sizes[0],
        sizes[1]
    );
}
