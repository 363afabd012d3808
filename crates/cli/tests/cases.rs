//! Every PSLG of `../shared/cases/` through the `refinery` binary, the way a user runs it:
//! the engine checks its own mesh (`-C`), and `shared/tools/check_mesh.py` checks the written
//! `.node`/`.ele` independently (orientation, coverage, conformity, constrained Delaunay).
//! Cases whose input angles are all 60° or more must also complete (Theorem 4).

use std::path::{Path, PathBuf};
use std::process::Command;

fn shared() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared")
}

fn tmpdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("refinery-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

struct Case {
    name: String,
    /// The smallest angle between two segments sharing a vertex is below 60°: Ruppert's
    /// algorithm is not guaranteed to terminate (Theorem 4), so only validity is required.
    small_angle: bool,
}

/// Smallest angle between two input segments that share a vertex, in degrees.
fn min_input_angle(name: &str) -> f64 {
    let text = std::fs::read_to_string(shared().join(format!("cases/{name}.poly"))).expect("case");
    let f = refinery_engine::poly::parse_poly(&text, None).expect("cases parse");
    f.pslg.min_input_angle()
}

fn cases() -> Vec<Case> {
    let index = std::fs::read_to_string(shared().join("cases/index.json")).expect("index.json");
    // A tiny reader for the fields we need (no JSON dependency for one file).
    let mut out = Vec::new();
    for chunk in index.split('{').skip(1) {
        let field = |k: &str| -> Option<String> {
            let i = chunk.find(&format!("\"{k}\""))?;
            let rest = &chunk[i + k.len() + 2..];
            let rest = &rest[rest.find('"')? + 1..];
            Some(rest[..rest.find('"')?].to_string())
        };
        if let Some(name) = field("name") {
            let tags = chunk.split("\"tags\"").nth(1).unwrap_or("");
            let tags = &tags[..tags.find(']').unwrap_or(tags.len())];
            let small_angle = tags.contains("\"small_angle\"") || min_input_angle(&name) < 60.0;
            out.push(Case { name, small_angle });
        }
    }
    assert!(
        out.len() >= 50,
        "expected the 52 shared cases, found {}",
        out.len()
    );
    out
}

fn run_case(
    dir: &Path,
    c: &Case,
    switches: &str,
    extra: &[&str],
    converge: bool,
) -> Result<(), String> {
    let poly = dir.join(format!("{}.poly", c.name));
    std::fs::copy(shared().join(format!("cases/{}.poly", c.name)), &poly)
        .map_err(|e| e.to_string())?;
    let out = Command::new(env!("CARGO_BIN_EXE_refinery"))
        .arg(switches)
        .args(extra)
        .arg(&poly)
        .output()
        .map_err(|e| e.to_string())?;
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    if !out.status.success() {
        return Err(format!("{}: refinery failed: {stderr}", c.name));
    }
    if (converge || !c.small_angle) && !stdout.contains("refinement completed") {
        return Err(format!("{}: did not complete: {stdout}", c.name));
    }
    let check = Command::new("python3")
        .arg(shared().join("tools/check_mesh.py"))
        .arg(&poly)
        .arg(dir.join(format!("{}.1", c.name)))
        .arg("--quiet")
        .output()
        .map_err(|e| format!("python3: {e}"))?;
    if !check.status.success() {
        return Err(format!(
            "{}: check_mesh.py failed: {}{}",
            c.name,
            String::from_utf8_lossy(&check.stdout),
            String::from_utf8_lossy(&check.stderr)
        ));
    }
    Ok(())
}

/// Runs every case; with `converge`, every one must end with empty queues (not by the
/// budget), small input angles or not.
fn run_all(tag: &str, switches: &str, extra: &[&str], converge: bool) {
    let dir = tmpdir(tag);
    let all = cases();
    let (tx, rx) = std::sync::mpsc::channel();
    let chunks: Vec<&[Case]> = all.chunks(all.len().div_ceil(2)).collect();
    std::thread::scope(|s| {
        for chunk in chunks {
            let tx = tx.clone();
            let dir = &dir;
            s.spawn(move || {
                for c in chunk {
                    if let Err(e) = run_case(dir, c, switches, extra, converge) {
                        let _ = tx.send(e);
                    }
                }
            });
        }
    });
    drop(tx);
    let failures: Vec<String> = rx.into_iter().collect();
    let _ = std::fs::remove_dir_all(&dir);
    assert!(
        failures.is_empty(),
        "{} case(s) failed:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn all_cases_ruppert_circles_20_7() {
    run_all("circles", "-pq20.7CS150000", &[], false);
}

#[test]
fn all_cases_ruppert_lenses_25() {
    run_all("lenses", "-pq25CS150000", &["--lens"], false);
}

#[test]
fn all_cases_with_concentric_shells_20_7() {
    run_all("shells", "-pq20.7CS150000", &["--shells"], false);
}

#[test]
fn all_cases_terminator_circles_33_converge() {
    run_all("term-circles", "-pq33CS400000", &["--terminator"], true);
}

#[test]
fn all_cases_terminator_lenses_33_converge() {
    run_all(
        "term-lenses",
        "-pq33CS400000",
        &["--terminator", "--lens"],
        true,
    );
}

#[test]
fn all_cases_chew_25() {
    // Chew's rule alone: every case without small input angles must complete. (Chew with
    // the Terminator is the combination §6.4 calls unsatisfactory; on fan_uneven_24 it ends
    // at the precision floor, so it is not required to converge here.)
    run_all("chew", "-pq25CS150000", &["--chew"], false);
}

#[test]
fn all_cases_corner_lopping_20_7_converge() {
    run_all("lop", "-pq20.7CS400000", &["--corner-lop"], true);
}

#[test]
fn all_cases_range_restricted_offcenter_terminator_30_converge() {
    run_all(
        "rr",
        "-pq30CS400000",
        &["--terminator", "--range-restricted", "--offcenter"],
        true,
    );
}

#[test]
fn errors_name_the_file_and_line() {
    let dir = tmpdir("errors");
    let p = dir.join("bad.poly");
    std::fs::write(
        &p,
        "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n3 0\n1 1 2\n2 2 7\n3 3 1\n0\n",
    )
    .expect("write");
    let out = Command::new(env!("CARGO_BIN_EXE_refinery"))
        .arg("-pq")
        .arg(&p)
        .output()
        .expect("runs");
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("bad.poly") && err.contains("line 7"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn writes_every_triangle_format() {
    let dir = tmpdir("formats");
    let p = dir.join("box.1.poly");
    std::fs::copy(shared().join("cases/square_with_square_hole.poly"), &p).expect("copy");
    let svg = dir.join("pic.svg");
    let out = Command::new(env!("CARGO_BIN_EXE_refinery"))
        .arg("-pq28a0.01enCV")
        .arg(format!("--svg={}", svg.display()))
        .arg(format!("--trace={}", dir.join("trace.jsonl").display()))
        .arg(&p)
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("Angle histogram"), "{stdout}");
    // The iteration number goes up: box.1.poly -> box.2.*
    let read = |ext: &str| std::fs::read_to_string(dir.join(format!("box.2.{ext}"))).expect(ext);
    let node = read("node");
    let ele = read("ele");
    let edge = read("edge");
    let neigh = read("neigh");
    let poly = read("poly");
    let nv: usize = node
        .split_whitespace()
        .next()
        .and_then(|s| s.parse().ok())
        .expect("count");
    let nt: usize = ele
        .split_whitespace()
        .next()
        .and_then(|s| s.parse().ok())
        .expect("count");
    let ne: usize = edge
        .split_whitespace()
        .next()
        .and_then(|s| s.parse().ok())
        .expect("count");
    // Euler's formula for a domain with one hole: V - E + T = 0.
    assert_eq!(nv + nt, ne, "V {nv} E {ne} T {nt}");
    assert!(neigh.starts_with(&format!("{nt} 3")));
    // The output .poly reads back with the .node and has the hole.
    let f = refinery_engine::poly::parse_poly(&poly, Some(&node)).expect("output .poly parses");
    assert_eq!(f.pslg.holes.len(), 1);
    assert!(std::fs::read_to_string(&svg)
        .expect("svg")
        .contains("<polygon"));
    let trace = std::fs::read_to_string(dir.join("trace.jsonl")).expect("trace");
    assert!(trace.lines().last().is_some_and(|l| l.contains("Finished")));
    let _ = std::fs::remove_dir_all(&dir);
}
