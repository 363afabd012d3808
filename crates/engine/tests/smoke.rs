use refinery_engine::*;

fn run_checked(p: &Pslg, params: Params) -> Summary {
    let mut r = Refiner::new(p, params).expect("valid input");
    r.check().expect("initial mesh valid");
    loop {
        let ev = r.step();
        if let Err(e) = r.check() {
            panic!("after step {} ({}): {e}", r.steps(), ev.describe());
        }
        if let Event::Finished(s) = ev {
            return s;
        }
    }
}

#[test]
fn square_with_hole_refines() {
    let p = Pslg::square_with_hole();
    for enc in [Encroachment::DiametralCircle, Encroachment::DiametralLens] {
        let s = run_checked(
            &p,
            Params {
                min_angle: 30.0,
                max_area: Some(0.01),
                encroachment: enc,
                ..Default::default()
            },
        );
        println!("{s:?}");
        assert!(s.complete);
    }
}
