//! What recording a run costs: `cargo run --release -p refinery-engine --example
//! timeline_cost [AREA]` refines the square with a hole at 30° with the area bound (default
//! 8e-6, ~1.8e5 triangles) three ways and prints the best of 3 of each: the refiner alone,
//! the refiner while its events are kept, and the `Timeline` (events and checkpoints), with
//! the checkpoints' count and one step back from the end.
use refinery_engine::{Params, Pslg, Refiner, Timeline};
use std::time::Instant;

fn main() {
    let area: f64 = std::env::args()
        .nth(1)
        .map(|a| a.parse().expect("AREA: a number"))
        .unwrap_or(8e-6);
    let params = Params {
        min_angle: 30.0,
        max_area: Some(area),
        ..Params::default()
    };
    let pslg = Pslg::square_with_hole();
    let best = |f: &mut dyn FnMut() -> usize| {
        let mut b = f64::INFINITY;
        let mut n = 0;
        for _ in 0..3 {
            let t = Instant::now();
            n = f();
            b = b.min(t.elapsed().as_secs_f64() * 1e3);
        }
        (b, n)
    };
    let (alone, tris) = best(&mut || {
        let mut r = Refiner::new(&pslg, params.clone()).expect("valid input");
        r.run();
        r.mesh().num_triangles()
    });
    let (events, _) = best(&mut || {
        let mut r = Refiner::new(&pslg, params.clone()).expect("valid input");
        let mut evs = Vec::new();
        loop {
            let e = r.step();
            let done = matches!(e, refinery_engine::Event::Finished(_));
            evs.push(e);
            if done {
                break;
            }
        }
        evs.len()
    });
    println!("area {area}: {tris} triangles");
    println!("refiner alone                 {alone:8.1} ms");
    println!(
        "refiner + events              {events:8.1} ms  ({:.2}x)",
        events / alone
    );
    for sparse in [false, true] {
        let mut last = None;
        let (timeline, _) = best(&mut || {
            let mut t = Timeline::new(Refiner::new(&pslg, params.clone()).expect("valid input"));
            if sparse {
                t.reserve_final(); // as the app's Run to end does
            }
            t.set_sparse(sparse);
            t.run();
            t.set_sparse(false);
            let n = t.checkpoint_steps().len();
            last = Some(t);
            n
        });
        let mut t = last.expect("ran");
        let mut backs = Vec::new();
        for _ in 0..3 {
            let b = Instant::now();
            t.back();
            backs.push(b.elapsed().as_secs_f64() * 1e3);
        }
        let bytes: usize = t.checkpoint_steps().len(); // count only; sizes grow with the step
        println!(
            "timeline, {} recording {timeline:8.1} ms  ({:.2}x), {bytes} checkpoints at {:?}",
            if sparse { "sparse" } else { "dense " },
            timeline / alone,
            t.checkpoint_steps()
                .iter()
                .rev()
                .take(4)
                .collect::<Vec<_>>()
        );
        println!(
            "  steps back at the end: {:.1} ms, then {:.1} ms, {:.1} ms",
            backs[0], backs[1], backs[2]
        );
    }
}
