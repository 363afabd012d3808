//! Triangle's `-r` (refine a previous mesh, with `.area` files and the `.ele`'s attributes)
//! and `-Y`/`-YY` (no Steiner vertices on the boundary / on any segment), through the binary,
//! checked on the written files by `check_mesh.py`'s report and by geometry computed here.

mod common;
use common::*;
use std::collections::BTreeSet;

/// An L-shaped domain with a square hole and a free-standing interior segment.
/// Segments 1–6 are the outline, 7–10 the hole (both boundary), 11 the interior one.
const L_POLY: &str = "12 2 0 0\n\
    1 0 0\n2 2 0\n3 2 1\n4 1 1\n5 1 2\n6 0 2\n\
    7 0.3 0.3\n8 0.6 0.3\n9 0.6 0.6\n10 0.3 0.6\n\
    11 1.2 0.2\n12 1.8 0.8\n\
    11 0\n1 1 2\n2 2 3\n3 3 4\n4 4 5\n5 5 6\n6 6 1\n\
    7 7 8\n8 8 9\n9 9 10\n10 10 7\n11 11 12\n\
    1\n1 0.45 0.45\n";

type P = (f64, f64);
/// A segment by its end points.
type Seg = (P, P);

fn l_points() -> Vec<P> {
    vec![
        (0.0, 0.0),
        (2.0, 0.0),
        (2.0, 1.0),
        (1.0, 1.0),
        (1.0, 2.0),
        (0.0, 2.0),
        (0.3, 0.3),
        (0.6, 0.3),
        (0.6, 0.6),
        (0.3, 0.6),
        (1.2, 0.2),
        (1.8, 0.8),
    ]
}

/// The L's segments as point pairs: (boundary, interior).
fn l_segments() -> (Vec<Seg>, Vec<Seg>) {
    let p = l_points();
    let ring = |a: usize, n: usize| (0..n).map(move |k| (a + k, a + (k + 1) % n));
    let boundary = ring(0, 6)
        .chain(ring(6, 4))
        .map(|(i, j)| (p[i], p[j]))
        .collect();
    (boundary, vec![(p[10], p[11])])
}

/// Is `q` on the segment `a b` (within a relative 1e-9), strictly between its ends?
fn on_segment(q: P, (a, b): Seg) -> bool {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len2 = dx * dx + dy * dy;
    let cross = (q.0 - a.0) * dy - (q.1 - a.1) * dx;
    let t = ((q.0 - a.0) * dx + (q.1 - a.1) * dy) / len2;
    cross.abs() <= 1e-9 * len2 && t > 1e-9 && t < 1.0 - 1e-9
}

/// Is `q` in the closed triangle (counterclockwise or not)?
fn in_triangle(q: P, t: [P; 3]) -> bool {
    let o = |a: P, b: P| (b.0 - a.0) * (q.1 - a.1) - (b.1 - a.1) * (q.0 - a.0);
    let s = [o(t[0], t[1]), o(t[1], t[2]), o(t[2], t[0])];
    let tol = 1e-12;
    s.iter().all(|&x| x >= -tol) || s.iter().all(|&x| x <= tol)
}

fn corners(m: &Mesh, t: &[usize; 3]) -> [P; 3] {
    t.map(|v| m.points[&v])
}

fn report_counts(v: &serde_json::Value) -> (u64, u64) {
    let q = &v["quality"];
    (
        q["n_below_requested_strict"].as_u64().expect("below count"),
        q["n_above_max_area"].as_u64().unwrap_or(0),
    )
}

#[test]
fn r_refines_a_previous_mesh_to_both_new_bounds() {
    let dir = tmpdir("refine");
    std::fs::write(dir.join("L.poly"), L_POLY).expect("write");
    ok(&refinery(&["-pq20Q", "L.poly"], &dir));
    let first = read_mesh(&dir.join("L.1"));
    // Triangle's example: refine at q20, then -rq32a0.002 meets both bounds.
    ok(&refinery(&["-rpq32a0.002Q", "L.1"], &dir));
    let second = read_mesh(&dir.join("L.2"));
    let v = check_mesh(
        &dir.join("L.poly"),
        &dir.join("L.2"),
        &["--min-angle", "32", "--max-area", "0.002"],
    );
    assert_eq!(v["pass"], true, "{v}");
    assert_eq!(report_counts(&v), (0, 0), "below 32 deg / above 0.002");
    // The first mesh was not already fine enough: the test asks for real work.
    let v1 = check_mesh(
        &dir.join("L.poly"),
        &dir.join("L.1"),
        &["--min-angle", "32", "--max-area", "0.002"],
    );
    let (b1, a1) = report_counts(&v1);
    assert!(
        b1 > 0 && a1 > 0,
        "L.1 already meets the bounds ({b1}, {a1})"
    );
    // Refinement keeps every vertex of the previous mesh.
    let kept: BTreeSet<(u64, u64)> = second
        .points
        .values()
        .map(|p| (p.0.to_bits(), p.1.to_bits()))
        .collect();
    for p in first.points.values() {
        assert!(kept.contains(&(p.0.to_bits(), p.1.to_bits())), "{p:?} lost");
    }
    assert!(second.triangles.len() > first.triangles.len());
    // Without -p: the boundary edges of L.1 are the segments, so the hole stays a hole and
    // the domain the L (check_mesh.py compares with the domain of a .poly without the
    // interior segment, which only -p keeps).
    ok(&refinery(&["-rq30a0.01Q", "L.1"], &dir));
    let outline = L_POLY.replace("11 0\n", "10 0\n").replace("11 11 12\n", "");
    std::fs::write(dir.join("outline.poly"), outline).expect("write");
    let v = check_mesh(
        &dir.join("outline.poly"),
        &dir.join("L.2"),
        &["--min-angle", "30"],
    );
    assert_eq!(v["pass"], true, "{v}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn r_with_an_area_file_bounds_each_old_triangle_s_region() {
    let dir = tmpdir("area-file");
    std::fs::write(dir.join("L.poly"), L_POLY).expect("write");
    ok(&refinery(&["-pq25Q", "L.poly"], &dir));
    let old = read_mesh(&dir.join("L.1"));
    // A bound of 0.001 for the old triangles left of x = 1, none (-1) for the others.
    let bound: Vec<f64> = old
        .triangles
        .iter()
        .map(|t| {
            if centroid(&old, t).0 < 1.0 {
                0.001
            } else {
                -1.0
            }
        })
        .collect();
    let mut text = format!("{}\n", bound.len());
    for (i, b) in bound.iter().enumerate() {
        text.push_str(&format!("{} {b}\n", i + old.first));
    }
    std::fs::write(dir.join("L.1.area"), text).expect("write");
    assert!(
        old.triangles
            .iter()
            .zip(&bound)
            .any(|(t, &b)| b > 0.0 && area(&old, t) > b),
        "the old mesh already meets the bounds"
    );
    ok(&refinery(&["-rpq25aQ", "L.1"], &dir));
    let new = read_mesh(&dir.join("L.2"));
    let v = check_mesh(
        &dir.join("L.poly"),
        &dir.join("L.2"),
        &["--min-angle", "25"],
    );
    assert_eq!(v["pass"], true, "{v}");
    let mut unbounded_large = 0;
    for t in &new.triangles {
        let c = centroid(&new, t);
        // The bound of the old triangle(s) holding the centroid (brute force).
        let b = old
            .triangles
            .iter()
            .zip(&bound)
            .filter(|(o, _)| in_triangle(c, corners(&old, o)))
            .map(|(_, &b)| if b > 0.0 { b } else { f64::INFINITY })
            .fold(f64::INFINITY, f64::min);
        assert!(
            area(&new, t) <= b * (1.0 + 1e-9),
            "triangle at {c:?}: area {} over its old triangle's bound {b}",
            area(&new, t)
        );
        if b.is_infinite() && area(&new, t) > 0.001 {
            unbounded_large += 1;
        }
    }
    assert!(
        unbounded_large > 0,
        "the bound was applied everywhere, not only where the old triangles had it"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn r_carries_the_ele_attributes_and_names_bad_files() {
    let dir = tmpdir("refine-attributes");
    // Two unit squares, region 7 on the left and 3 on the right.
    let poly = "6 2 0 0\n1 0 0\n2 1 0\n3 2 0\n4 2 1\n5 1 1\n6 0 1\n7 0\n\
                1 1 2\n2 2 3\n3 3 4\n4 4 5\n5 5 6\n6 6 1\n7 2 5\n0\n\
                2\n1 0.5 0.5 7 -1\n2 1.5 0.5 3 -1\n";
    std::fs::write(dir.join("two.poly"), poly).expect("write");
    ok(&refinery(&["-pq20AQ", "two.poly"], &dir));
    ok(&refinery(&["-rpq30a0.005Q", "two.1"], &dir));
    let m = read_mesh(&dir.join("two.2"));
    assert!(m.triangles.len() > 300, "{}", m.triangles.len());
    for (t, a) in m.triangles.iter().zip(&m.attributes) {
        let want = if centroid(&m, t).0 < 1.0 { 7.0 } else { 3.0 };
        assert_eq!(a, &vec![want], "triangle {t:?}");
    }
    // A corner out of range names the .ele's line.
    let ele = std::fs::read_to_string(dir.join("two.1.ele")).expect("ele");
    let mut lines: Vec<String> = ele.lines().map(String::from).collect();
    let mut f: Vec<String> = lines[2].split_whitespace().map(String::from).collect();
    f[2] = "999".into();
    lines[2] = f.join(" ");
    std::fs::write(dir.join("bad.1.ele"), lines.join("\n")).expect("write");
    std::fs::copy(dir.join("two.1.node"), dir.join("bad.1.node")).expect("copy");
    let out = refinery(&["-rQ", "bad.1"], &dir);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        err.contains("bad.1.ele: line 3") && err.contains("999"),
        "{err}"
    );
    // A triangle repeated: the edge has two triangles on one side.
    let mut lines: Vec<String> = ele.lines().map(String::from).collect();
    let n: usize = lines[0]
        .split_whitespace()
        .next()
        .and_then(|t| t.parse().ok())
        .expect("the .ele header");
    let dup: Vec<String> = lines[1].split_whitespace().map(String::from).collect();
    let extra = format!("{} {}", n + 1, dup[1..].join(" "));
    lines[0] = lines[0].replacen(&n.to_string(), &(n + 1).to_string(), 1);
    lines.insert(n + 1, extra);
    std::fs::write(dir.join("bad.1.ele"), lines.join("\n")).expect("write");
    let out = refinery(&["-rQ", "bad.1"], &dir);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        err.contains("bad.1.ele: line") && err.contains("do not form a mesh"),
        "{err}"
    );
    // No .ele at all; -r with -c.
    let out = refinery(&["-rQ", "two.poly"], &dir);
    assert!(String::from_utf8_lossy(&out.stderr).contains("two.ele"));
    let out = refinery(&["-rcQ", "two.1"], &dir);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("-c"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// Output vertices that are not input vertices, on the boundary and on the interior segment.
fn steiner_on_segments(m: &Mesh) -> (usize, usize) {
    let input: BTreeSet<(u64, u64)> = l_points()
        .iter()
        .map(|p| (p.0.to_bits(), p.1.to_bits()))
        .collect();
    let (boundary, interior) = l_segments();
    let mut n = (0, 0);
    for &p in m.points.values() {
        if input.contains(&(p.0.to_bits(), p.1.to_bits())) {
            continue;
        }
        n.0 += boundary.iter().filter(|&&s| on_segment(p, s)).count();
        n.1 += interior.iter().filter(|&&s| on_segment(p, s)).count();
    }
    n
}

#[test]
fn y_keeps_steiner_vertices_off_the_boundary_and_yy_off_every_segment() {
    let dir = tmpdir("no-steiner");
    std::fs::write(dir.join("L.poly"), L_POLY).expect("write");
    let mut seen = Vec::new();
    for sw in ["-pq30a0.01Q", "-pq30a0.01YQ", "-pq30a0.01YYQ"] {
        ok(&refinery(&[sw, "L.poly"], &dir));
        let m = read_mesh(&dir.join("L.1"));
        // Still a constrained Delaunay mesh of the domain (no angle claim with -Y).
        let v = check_mesh(&dir.join("L.poly"), &dir.join("L.1"), &[]);
        assert_eq!(v["pass"], true, "{sw}: {v}");
        seen.push((steiner_on_segments(&m), m.triangles.len()));
    }
    let [(plain, _), (y, ny), (yy, nyy)] = [seen[0], seen[1], seen[2]];
    assert!(
        plain.0 > 0 && plain.1 > 0,
        "the plain run splits both kinds: {plain:?}"
    );
    assert_eq!(y.0, 0, "-Y: a Steiner vertex on the boundary");
    assert!(y.1 > 0, "-Y still splits the interior segment: {y:?}");
    assert_eq!(yy, (0, 0), "-YY: a Steiner vertex on a segment");
    assert!(
        ny > 50 && nyy > 50,
        "the area bound still refines ({ny}, {nyy})"
    );
    let out = refinery(&["-pqDYQ", "L.poly"], &dir);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("-Y"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_y_switch_is_the_no_steiner_parameter_everywhere() {
    // The text form shared with the embed attributes and the JavaScript API.
    let mut p = refinery_engine::Params::default();
    p.set("no-steiner", "boundary").expect("boundary");
    assert_eq!(p.no_steiner, refinery_engine::SteinerBan::Boundary);
    assert!(p.pairs().contains(&("no-steiner", "boundary".to_string())));
    let err = p.set("no-steiner", "everywhere").expect_err("not a value");
    assert!(err.contains("off, boundary, segments"), "{err}");
}
