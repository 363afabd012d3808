//! Random step / step-back / seek sequences: every state is a valid mesh and a seek lands on
//! the state a fresh run reaches.
#![no_main]
mod common;
use libfuzzer_sys::fuzz_target;
use refinery_engine::{Refiner, Timeline};

fuzz_target!(|input: (common::FuzzPslg, common::FuzzParams, Vec<u8>)| {
    common::let_caught_panics_be();
    let p = input.0.pslg();
    let params = input.1.params(500);
    let Ok(r) = Refiner::new(&p, params.clone()) else { return };
    let mut t = Timeline::new(r);
    for &op in input.2.iter().take(64) {
        match op % 4 {
            0 | 1 => {
                for _ in 0..(op / 4) % 16 {
                    t.step();
                }
            }
            2 => t.back(),
            _ => t.seek((op as u64 * 7) % (t.known_steps() + 1)),
        }
        if let Err(e) = t.current().check() {
            panic!("invalid mesh at step {}: {e}", t.position());
        }
    }
    let mut fresh = Refiner::new(&p, params).expect("valid once");
    for _ in 0..t.position() {
        fresh.step();
    }
    assert!(fresh.mesh() == t.current().mesh());
});
