//! The `.poly` and `.node` parsers on arbitrary text; what parses is meshed and checked.
#![no_main]
use libfuzzer_sys::fuzz_target;
use refinery_engine::{Params, Refiner};

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let _ = refinery_engine::poly::parse_node(&text);
    if let Ok(f) = refinery_engine::poly::parse_poly(&text, None) {
        let params = Params { max_steiner: Some(300), ..Params::default() };
        if let Ok(mut r) = Refiner::new(&f.pslg, params) {
            r.run();
            if let Err(e) = r.check() {
                panic!("invalid mesh: {e}");
            }
        }
    }
});
