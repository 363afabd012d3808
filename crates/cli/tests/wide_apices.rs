//! Wide apices (#32): at bounds above the Terminator's proven range, a wedge whose apex is at
//! least as wide as the bound meshes with no triangle below it (as Triangle's does), judged by
//! check_mesh.py; `--no-wide-apices` (the paper's rule at every apex) still leaves some, so
//! the test guards the change.

mod common;
use common::*;

/// A wedge of `deg` degrees at the origin: legs of length 1, the far side an arc of 8 chords.
fn wedge(deg: f64) -> String {
    let mut pts = vec![(0.0, 0.0)];
    for k in 0..9 {
        let t = deg.to_radians() * k as f64 / 8.0;
        pts.push((t.cos(), t.sin()));
    }
    let n = pts.len();
    let mut s = format!("{n} 2 0 0\n");
    for (i, (x, y)) in pts.iter().enumerate() {
        s.push_str(&format!("{} {x:?} {y:?}\n", i + 1));
    }
    s.push_str(&format!("{n} 0\n"));
    for i in 0..n {
        s.push_str(&format!("{} {} {}\n", i + 1, i + 1, (i + 1) % n + 1));
    }
    s.push_str("0\n");
    s
}

fn below(dir: &std::path::Path, name: &str, q: &str, extra: &[&str]) -> u64 {
    let mut args = vec!["-Q", q];
    args.extend_from_slice(extra);
    let file = format!("{name}.poly");
    args.push(&file);
    ok(&refinery(&args, dir));
    let stem = dir.join(format!("{name}.1"));
    let angle = &q[3..];
    let r = check_mesh(&dir.join(&file), &stem, &["--min-angle", angle]);
    r["quality"]["n_below_requested"].as_u64().expect("count")
}

#[test]
fn wedges_at_least_as_wide_as_the_bound_leave_no_triangle_below_it() {
    let dir = tmpdir("wide-apices");
    let mut paper_left = 0;
    for deg in [45.0, 50.0, 55.0] {
        let name = format!("wedge{deg}");
        std::fs::write(dir.join(format!("{name}.poly")), wedge(deg)).expect("write");
        for q in ["-pq30", "-pq33", "-pq34"] {
            assert_eq!(below(&dir, &name, q, &[]), 0, "{name} at {q}");
            paper_left += below(&dir, &name, q, &["--no-wide-apices"]);
        }
    }
    assert!(
        paper_left > 0,
        "the paper's rule at every apex leaves some below the bound"
    );
}
