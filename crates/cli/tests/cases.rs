//! Every PSLG of `../shared/cases/` through the `refinery` binary, the way a user runs it:
//! the engine checks its own mesh (`-C`), and `shared/tools/check_mesh.py` checks the written
//! `.node`/`.ele` independently (orientation, coverage, conformity, constrained Delaunay).
//! Cases whose input angles are all 60° or more must also complete (Theorem 4).
//!
//! The quality claims are asserted on check_mesh.py's JSON report (`--min-angle`,
//! `--max-area`, `--json`), not on the engine's own checker: no triangle below the bound
//! where the algorithm guarantees it (Ruppert, lenses and Chew on inputs whose angles are
//! all 60° or more; the Terminator away from small input angles), Table 1's bound on the
//! smallest angle for the Terminator, and the area bound always.

mod common;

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

/// What the paper guarantees of a run, asserted on the independent checker's report.
#[derive(Clone, Copy, PartialEq)]
enum Claim {
    /// Ruppert's algorithm (circles, lenses, shells, Chew): no triangle below the requested
    /// angle on inputs without small angles (Theorem 4 and its variants).
    Ruppert,
    /// The Terminator: none below the requested angle away from small input angles, and
    /// Table 1's bound (circles or lenses) on every triangle (Theorem 12).
    Terminator { lenses: bool },
    /// Corner-lopping and other comparison modes: validity and the area bound only.
    Validity,
}

/// The quality switches of a run: `-pq<angle>[a<area>]<rest>`, with the angle and the area
/// kept as numbers for the checker (never parsed back from the string).
#[derive(Clone, Copy)]
struct Sw {
    angle: f64,
    area: Option<f64>,
    rest: &'static str,
}

impl Sw {
    const fn q(angle: f64, rest: &'static str) -> Sw {
        Sw {
            angle,
            area: None,
            rest,
        }
    }
    fn arg(&self) -> String {
        let area = self.area.map(|a| format!("a{a:e}")).unwrap_or_default();
        format!("-pq{}{area}{}", self.angle, self.rest)
    }
}

fn assert_report(c: &Case, json: &str, sw: Sw, claim: Claim, complete: bool) -> Result<(), String> {
    let v: serde_json::Value =
        serde_json::from_str(json).map_err(|e| format!("{}: report: {e}", c.name))?;
    let q = &v["quality"];
    let n = |k: &str| q[k].as_u64().unwrap_or(u64::MAX);
    let (angle, area, switches) = (sw.angle, sw.area, sw.arg());
    let fail = |what: String| Err(format!("{} ({switches}): check_mesh.py: {what}", c.name));
    if area.is_some() && complete && n("n_above_max_area") != 0 {
        return fail(format!(
            "{} triangles above the area bound",
            n("n_above_max_area")
        ));
    }
    match claim {
        Claim::Ruppert if !c.small_angle && complete && n("n_below_requested") != 0 => {
            return fail(format!(
                "{} triangles below {angle}° (min {})",
                n("n_below_requested"),
                q["min_angle_deg"]
            ));
        }
        Claim::Terminator { lenses } if complete => {
            if n("n_below_requested_not_near_small_angle") != 0 {
                return fail(format!(
                    "{} triangles below {angle}° away from small input angles",
                    n("n_below_requested_not_near_small_angle")
                ));
            }
            let t = &q["theorem12"];
            let key = if lenses {
                "n_triangles_below_lens_bound"
            } else {
                "n_triangles_below_circle_bound"
            };
            if let Some(k) = t[key].as_u64() {
                if k != 0 {
                    return fail(format!("{k} triangles below Table 1's bound ({t})"));
                }
            }
        }
        _ => {}
    }
    Ok(())
}

fn run_case(
    dir: &Path,
    c: &Case,
    sw: Sw,
    extra: &[&str],
    converge: bool,
    claim: Claim,
) -> Result<(), String> {
    let poly = dir.join(format!("{}.poly", c.name));
    std::fs::copy(shared().join(format!("cases/{}.poly", c.name)), &poly)
        .map_err(|e| e.to_string())?;
    let out = Command::new(env!("CARGO_BIN_EXE_refinery"))
        .arg(sw.arg())
        .args(extra)
        .arg(&poly)
        .output()
        .map_err(|e| e.to_string())?;
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    if !out.status.success() {
        return Err(format!("{}: refinery failed: {stderr}", c.name));
    }
    let complete = stdout.contains("refinement completed");
    if (converge || !c.small_angle) && !complete {
        return Err(format!("{}: did not complete: {stdout}", c.name));
    }
    let (angle, area) = (sw.angle, sw.area);
    let report = dir.join(format!("{}.report.json", c.name));
    let mut check = Command::new("python3");
    check
        .arg(shared().join("tools/check_mesh.py"))
        .arg(&poly)
        .arg(dir.join(format!("{}.1", c.name)))
        .arg("--min-angle")
        .arg(angle.to_string())
        .arg("--json")
        .arg(&report)
        .arg("--quiet");
    if let Some(a) = area {
        check.arg("--max-area").arg(a.to_string());
    }
    let check = check.output().map_err(|e| format!("python3: {e}"))?;
    if !check.status.success() {
        return Err(format!(
            "{}: check_mesh.py failed: {}{}",
            c.name,
            String::from_utf8_lossy(&check.stdout),
            String::from_utf8_lossy(&check.stderr)
        ));
    }
    let json = std::fs::read_to_string(&report).map_err(|e| format!("{}: {e}", c.name))?;
    assert_report(c, &json, sw, claim, complete)
}

/// Runs every case; with `converge`, every one must end with empty queues (not by the
/// budget), small input angles or not.
fn run_all(tag: &str, sw: Sw, extra: &[&str], converge: bool, claim: Claim) {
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
                    if let Err(e) = run_case(dir, c, sw, extra, converge, claim) {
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
    run_all(
        "circles",
        Sw::q(20.7, "CS150000"),
        &["--ruppert"],
        false,
        Claim::Ruppert,
    );
}

#[test]
fn all_cases_ruppert_lenses_25() {
    run_all(
        "lenses",
        Sw::q(25.0, "CS150000"),
        &["--ruppert", "--lens"],
        false,
        Claim::Ruppert,
    );
}

#[test]
fn all_cases_with_concentric_shells_20_7() {
    run_all(
        "shells",
        Sw::q(20.7, "CS150000"),
        &["--ruppert", "--shells"],
        false,
        Claim::Ruppert,
    );
}

#[test]
fn all_cases_terminator_circles_33_converge() {
    run_all(
        "term-circles",
        Sw::q(33.0, "CS400000"),
        &["--ruppert", "--terminator"],
        true,
        Claim::Terminator { lenses: false },
    );
}

#[test]
fn all_cases_terminator_lenses_33_converge() {
    run_all(
        "term-lenses",
        Sw::q(33.0, "CS400000"),
        &["--ruppert", "--terminator", "--lens"],
        true,
        Claim::Terminator { lenses: true },
    );
}

#[test]
fn all_cases_chew_25() {
    // Chew's rule alone: every case without small input angles must complete. (Chew with
    // the Terminator is the combination §6.4 calls unsatisfactory; on fan_uneven_24 it ends
    // at the precision floor, so it is not required to converge here.)
    run_all(
        "chew",
        Sw::q(25.0, "CS150000"),
        &["--ruppert", "--chew"],
        false,
        Claim::Ruppert,
    );
}

#[test]
fn all_cases_corner_lopping_20_7_converge() {
    run_all(
        "lop",
        Sw::q(20.7, "CS400000"),
        &["--ruppert", "--corner-lop"],
        true,
        Claim::Validity,
    );
}

#[test]
fn all_cases_range_restricted_offcenter_terminator_30_converge() {
    run_all(
        "rr",
        Sw::q(30.0, "CS400000"),
        &[
            "--ruppert",
            "--terminator",
            "--range-restricted",
            "--offcenter",
        ],
        true,
        Claim::Terminator { lenses: false },
    );
}

#[test]
fn all_cases_default_33_converge() {
    // `refinery -pq33 FILE` with nothing else: the engine's best must finish on every case,
    // and no triangle may stay below the bound away from small input angles.
    run_all(
        "default",
        Sw::q(33.0, "CS400000"),
        &[],
        true,
        Claim::Terminator { lenses: false },
    );
}

#[test]
fn all_cases_default_20_and_25_converge() {
    // The same at the common bounds and between them: Triangle finishes every case there,
    // so must the default (fan_uneven_24's spokes, which all start at one vertex, ended at
    // the precision floor at 20.7° and 24° while a split's fan was judged before its vertex
    // had a segment: 41,557 triangles at 24° against Triangle's 1,535).
    for q in [20.0, 24.0, 25.0] {
        run_all(
            &format!("default{q}"),
            Sw::q(q, "CS400000"),
            &[],
            true,
            Claim::Terminator { lenses: false },
        );
    }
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

#[test]
fn all_cases_area_bound_met_terminator_lenses_30() {
    // An area bound in each input's units: its bounding box over 300.
    let dir = tmpdir("area");
    let mut failures = Vec::new();
    for c in cases() {
        let text =
            std::fs::read_to_string(shared().join(format!("cases/{}.poly", c.name))).expect("case");
        let f = refinery_engine::poly::parse_poly(&text, None).expect("cases parse");
        let Some((lo, hi)) = f.pslg.bbox() else {
            continue;
        };
        let area = (hi.x - lo.x) * (hi.y - lo.y) / 300.0;
        if !(area > 0.0 && area.is_finite()) {
            continue;
        }
        let sw = Sw {
            area: Some(area),
            ..Sw::q(30.0, "CS400000")
        };
        let extra = ["--ruppert", "--terminator", "--lens"];
        if let Err(e) = run_case(
            &dir,
            &c,
            sw,
            &extra,
            true,
            Claim::Terminator { lenses: true },
        ) {
            failures.push(e);
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn switches_not_implemented_are_errors_that_name_them() {
    let dir = tmpdir("switches");
    let p = dir.join("sq.poly");
    std::fs::copy(shared().join("cases/square.poly"), &p).expect("copy");
    for sw in ["-pqF", "-pql", "-pqo", "-pqi"] {
        let out = Command::new(env!("CARGO_BIN_EXE_refinery"))
            .arg(sw)
            .arg(&p)
            .output()
            .expect("runs");
        let err = String::from_utf8_lossy(&out.stderr);
        let letter = &sw[3..4];
        assert!(!out.status.success(), "{sw} was accepted");
        assert!(
            err.contains(&format!("-{letter} is not implemented")),
            "{sw}: {err}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_default_is_the_engines_best_and_ruppert_is_one_switch_away() {
    let dir = tmpdir("default");
    let count = |extra: &[&str]| -> usize {
        let p = dir.join("in.poly");
        std::fs::copy(shared().join("cases/random_smooth_1000.poly"), &p).expect("copy");
        let out = Command::new(env!("CARGO_BIN_EXE_refinery"))
            .arg("-pq33Q")
            .args(extra)
            .arg(&p)
            .output()
            .expect("runs");
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let ele = std::fs::read_to_string(dir.join("in.1.ele")).expect("ele");
        ele.split_whitespace()
            .next()
            .and_then(|s| s.parse().ok())
            .expect("count")
    };
    let best = count(&[]);
    let ruppert = count(&["--ruppert"]);
    let explicit = count(&[
        "--ruppert",
        "--terminator=ABCDE",
        "--bound-lens",
        "--offcenter",
        "--queue=shortest",
        "--coarsen",
    ]);
    assert_eq!(
        best, explicit,
        "the default is the Terminator (Fig. A.2's A–E), bound lenses, off-centers, shortest \
         first, coarsening"
    );
    assert!(
        (best as f64) < 0.8 * ruppert as f64,
        "the default ({best}) is not much smaller than plain Ruppert ({ruppert})"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Triangles below `angle` in `refinery -pq<angle> EXTRA FILE`'s mesh of `poly`, counted by
/// check_mesh.py (not the engine), and the mesh's triangles.
fn below_bound(dir: &Path, tag: &str, poly: &str, angle: f64, extra: &[&str]) -> (u64, u64) {
    let p = dir.join(format!("{tag}.poly"));
    std::fs::write(&p, poly).expect("write");
    let q = format!("-pq{angle}Q");
    let name = format!("{tag}.poly");
    let args: Vec<&str> = [q.as_str()]
        .into_iter()
        .chain(extra.iter().copied())
        .chain([name.as_str()])
        .collect();
    common::ok(&common::refinery(&args, dir));
    let mesh = dir.join(format!("{tag}.1"));
    let v = common::check_mesh(&p, &mesh, &["--min-angle", &angle.to_string()]);
    let below = v["quality"]["n_below_requested"].as_u64();
    let triangles = common::read_mesh(&mesh).triangles.len() as u64;
    (below.expect("n_below_requested"), triangles)
}

#[test]
fn the_default_terminator_is_fig_a2_without_condition_f() {
    // Eight dangling spokes from the origin in a box, gaps of 0.5° to 16° (bench/mesher.py's
    // gen-fan-8-s8). With condition F (§6.3) a rejected circumcenter whose ancestors lie on
    // other spokes may split a cluster's power-of-two subsegment, and the whole fan gets one
    // more shell ring of skinny triangles: 29 below 20° against 20 without F (Triangle
    // leaves 18). The default is Fig. A.2's SPLITPERMITTED, which has no F.
    let fan = "13 2 0 1\n1 -1 -1 0\n2 1 -1 0\n3 1 1 0\n4 -1 1 0\n5 0 0 0\n\
        6 0.29142694334095864 -0.005503174587849567 0\n7 0.4454860380900357 0.002126144844341903 0\n\
        8 0.647329342035907 0.19216623926714127 0\n9 0.45904684117692174 0.14043076031993246 0\n\
        10 0.5940576392998275 0.3450360568372222 0\n11 0.2362844309893331 0.17609939409141123 0\n\
        12 0.52834338377156 0.48559110248535964 0\n13 0.2623709164112298 0.33657148610606974 0\n\
        12 1\n1 1 2 1\n2 2 3 1\n3 3 4 1\n4 4 1 1\n5 5 6 0\n6 5 7 0\n7 5 8 0\n8 5 9 0\n\
        9 5 10 0\n10 5 11 0\n11 5 12 0\n12 5 13 0\n0\n";
    let dir = tmpdir("fig-a2");
    let (default, _) = below_bound(&dir, "default", fan, 20.0, &[]);
    let (with_f, _) = below_bound(&dir, "with-f", fan, 20.0, &["--terminator=ABCDEF"]);
    assert!(
        default < with_f,
        "the default leaves {default} triangles below 20°, with condition F {with_f}"
    );
    assert!(
        default <= 22,
        "{default} triangles below 20° (Triangle leaves 18)"
    );
    // --no-terminator is the vocabulary's terminator=off with shells.
    let none = below_bound(&dir, "none", fan, 20.0, &["--no-terminator"]);
    let off = below_bound(&dir, "off", fan, 20.0, &["--terminator=off", "--shells"]);
    assert_eq!(
        none, off,
        "--no-terminator against --terminator=off --shells"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
