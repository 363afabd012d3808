//! Helpers of the CLI tests: run the binary in a temporary directory and read the Triangle
//! files it writes back, with geometry computed here (not by the engine).
#![allow(dead_code)]

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

pub fn tmpdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("refinery-sw-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

pub fn refinery(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_refinery"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("runs")
}

pub fn ok(out: &Output) {
    assert!(
        out.status.success(),
        "exit {:?}: {}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The data lines of a Triangle file (comments and blank lines dropped), as numbers.
pub fn rows(path: &Path) -> Vec<Vec<f64>> {
    std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .lines()
        .map(|l| l.split('#').next().unwrap_or(""))
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            l.split_whitespace()
                .map(|t| t.parse::<f64>().expect("a number"))
                .collect()
        })
        .collect()
}

/// A mesh read back: vertices by their number, triangles (numbers) with their attributes.
pub struct Mesh {
    pub first: usize,
    pub points: BTreeMap<usize, (f64, f64)>,
    pub triangles: Vec<[usize; 3]>,
    pub attributes: Vec<Vec<f64>>,
}

/// `stem` plus `.ext` (a stem such as `box.1` has a dot of its own).
pub fn with(stem: &Path, ext: &str) -> PathBuf {
    PathBuf::from(format!("{}.{ext}", stem.display()))
}

pub fn read_mesh(stem: &Path) -> Mesh {
    let node = rows(&with(stem, "node"));
    let n = node[0][0] as usize;
    let points: BTreeMap<usize, (f64, f64)> = node[1..=n]
        .iter()
        .map(|r| (r[0] as usize, (r[1], r[2])))
        .collect();
    let first = node[1][0] as usize;
    let ele = rows(&with(stem, "ele"));
    let (nt, na) = (ele[0][0] as usize, ele[0][2] as usize);
    let triangles = ele[1..=nt]
        .iter()
        .map(|r| [r[1] as usize, r[2] as usize, r[3] as usize])
        .collect();
    let attributes = ele[1..=nt].iter().map(|r| r[4..4 + na].to_vec()).collect();
    Mesh {
        first,
        points,
        triangles,
        attributes,
    }
}

pub fn area(m: &Mesh, t: &[usize; 3]) -> f64 {
    let (a, b, c) = (m.points[&t[0]], m.points[&t[1]], m.points[&t[2]]);
    ((b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0)) / 2.0
}

pub fn centroid(m: &Mesh, t: &[usize; 3]) -> (f64, f64) {
    let p: Vec<(f64, f64)> = t.iter().map(|v| m.points[v]).collect();
    (
        (p[0].0 + p[1].0 + p[2].0) / 3.0,
        (p[0].1 + p[1].1 + p[2].1) / 3.0,
    )
}

pub fn total_area(m: &Mesh) -> f64 {
    m.triangles.iter().map(|t| area(m, t)).sum()
}

/// The shared cases directory (`../shared/cases` beside the checkout).
pub fn cases_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/cases")
}

/// Runs `shared/tools/check_mesh.py POLY MESH ARGS --json` and returns its report (the
/// independent checker: exit 0 means every check passed).
pub fn check_mesh(poly: &Path, mesh: &Path, args: &[&str]) -> serde_json::Value {
    let (passed, report) = check_mesh_report(poly, mesh, args);
    assert!(
        passed,
        "check_mesh.py {} {}: {}",
        poly.display(),
        mesh.display(),
        report["failures"]
    );
    report
}

/// `check_mesh.py`'s JSON report and whether every check passed (exit 0). A failed check is
/// in the report; files it cannot read (exit 2) fail the test here.
pub fn check_mesh_report(poly: &Path, mesh: &Path, args: &[&str]) -> (bool, serde_json::Value) {
    let report = with(mesh, "report.json");
    let tool = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/tools/check_mesh.py");
    let out = Command::new("python3")
        .arg(tool)
        .arg(poly)
        .arg(mesh)
        .args(args)
        .arg("--json")
        .arg(&report)
        .arg("--quiet")
        .output()
        .expect("python3 runs");
    assert!(
        out.status.code().is_some_and(|c| c <= 1),
        "check_mesh.py {} {}: {}{}",
        poly.display(),
        mesh.display(),
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    let r = serde_json::from_str(&std::fs::read_to_string(&report).expect("report")).expect("JSON");
    (out.status.success(), r)
}
