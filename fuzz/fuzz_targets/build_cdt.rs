//! PSLG validation and the initial CDT on arbitrary PSLGs.
#![no_main]
mod common;
use libfuzzer_sys::fuzz_target;
use refinery_engine::{Params, Refiner};

fuzz_target!(|input: common::FuzzPslg| {
    common::let_caught_panics_be();
    let p = input.pslg();
    let params = Params { min_angle: 0.0, max_steiner: Some(0), ..Params::default() };
    if let Ok(r) = Refiner::new(&p, params) {
        if let Err(e) = r.check() {
            panic!("invalid initial mesh: {e}");
        }
    }
});
