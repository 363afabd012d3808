//! Refinement with random parameters (angle 0–40°, circles/lenses/Chew, the Terminator's
//! conditions, area bounds, the other options), checked at the end.
#![no_main]
mod common;
use libfuzzer_sys::fuzz_target;
use refinery_engine::Refiner;

fuzz_target!(|input: (common::FuzzPslg, common::FuzzParams)| {
    common::let_caught_panics_be();
    let p = input.0.pslg();
    if let Ok(mut r) = Refiner::new(&p, input.1.params(2000)) {
        let s = r.run();
        if let Err(e) = r.check() {
            panic!("invalid mesh after {s:?}: {e}");
        }
    }
});
