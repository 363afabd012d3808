//! The switches and files a Triangle user touches, through the `refinery` binary, checked on
//! the written files with geometry this test computes itself: `.node` input, `-c`, `-z`,
//! `-A` with several regions, the content of `.neigh` and the markers of `.edge`, and the
//! error exits (no such file, two files, conflicting switches).

mod common;
use common::*;
use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

#[test]
fn a_node_file_is_triangulated_as_points_and_z_numbers_the_output_from_zero() {
    let dir = tmpdir("node");
    // A square's corners, its centre and two points on its sides, numbered from one.
    std::fs::write(
        dir.join("pts.node"),
        "7 2 0 0\n1 0 0\n2 2 0\n3 2 2\n4 0 2\n5 1 1\n6 1 0\n7 0 1.5\n",
    )
    .expect("write");
    ok(&refinery(&["-Q", "pts.node"], &dir));
    let m = read_mesh(&dir.join("pts.1"));
    assert_eq!(m.first, 1, "numbered as the input");
    assert_eq!(m.points.len(), 7);
    // Every triangle counterclockwise, the hull (the square) covered exactly, every input
    // point a vertex: 2n - 2 - h = 14 - 2 - 6 = 6 triangles (h = 6 points on the hull).
    assert!(m.triangles.iter().all(|t| area(&m, t) > 0.0));
    assert!(
        (total_area(&m) - 4.0).abs() < 1e-12,
        "area {}",
        total_area(&m)
    );
    assert_eq!(m.triangles.len(), 6);

    ok(&refinery(&["-zQ", "pts.node"], &dir));
    let z = read_mesh(&dir.join("pts.1"));
    assert_eq!(z.first, 0, "-z numbers the output from zero");
    assert!(z.points.contains_key(&0) && !z.points.contains_key(&7));
    assert!(z.triangles.iter().flatten().all(|&v| v < 7));
    assert!((total_area(&z) - 4.0).abs() < 1e-12);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn c_meshes_the_convex_hull_of_an_open_pslg() {
    let dir = tmpdir("hull");
    // An L of two segments and a lone point: no closed boundary. With -c the domain is the
    // convex hull of the vertices.
    let poly = "4 2 0 0\n1 0 0\n2 4 0\n3 4 3\n4 1 2\n2 0\n1 1 2\n2 2 3\n0\n";
    std::fs::write(dir.join("l.poly"), poly).expect("write");
    ok(&refinery(&["-pcq25Q", "l.poly"], &dir));
    let m = read_mesh(&dir.join("l.1"));
    // The hull of (0,0), (4,0), (4,3), (1,2) (convex in that order): shoelace area 8.5.
    let want = {
        let p = [(0.0, 0.0), (4.0, 0.0), (4.0, 3.0), (1.0, 2.0)];
        let mut s = 0.0;
        for i in 0..4 {
            let (a, b) = (p[i], p[(i + 1) % 4]);
            s += a.0 * b.1 - b.0 * a.1;
        }
        s / 2.0
    };
    assert!(
        (total_area(&m) - want).abs() < 1e-9 * want,
        "mesh area {} hull {want}",
        total_area(&m)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_with_several_regions_writes_each_region_s_attribute_into_the_ele_file() {
    let dir = tmpdir("regions");
    // Two squares side by side, split by a segment at x = 1; region 7 on the left, 3 on the
    // right, and an area bound for the right one only (-a without a number).
    let poly = "6 2 0 0\n1 0 0\n2 1 0\n3 2 0\n4 2 1\n5 1 1\n6 0 1\n7 0\n\
                1 1 2\n2 2 3\n3 3 4\n4 4 5\n5 5 6\n6 6 1\n7 2 5\n0\n\
                2\n1 0.5 0.5 7 -1\n2 1.5 0.5 3 0.01\n";
    std::fs::write(dir.join("two.poly"), poly).expect("write");
    ok(&refinery(&["-pq30AaQ", "two.poly"], &dir));
    let m = read_mesh(&dir.join("two.1"));
    let (mut left, mut right) = (0.0, 0.0);
    for (t, a) in m.triangles.iter().zip(&m.attributes) {
        assert_eq!(a.len(), 1, "one attribute per triangle");
        let (x, _) = centroid(&m, t);
        let want = if x < 1.0 { 7.0 } else { 3.0 };
        assert_eq!(a[0], want, "triangle {t:?} at x {x}");
        if x < 1.0 {
            left += area(&m, t);
        } else {
            right += area(&m, t);
            assert!(
                area(&m, t) <= 0.01 * (1.0 + 1e-9),
                "right region's area bound"
            );
        }
    }
    assert!(
        (left - 1.0).abs() < 1e-9 && (right - 1.0).abs() < 1e-9,
        "{left} {right}"
    );
    // The left region has no area bound (-1): it is not held to the right one's.
    assert!(
        m.triangles
            .iter()
            .any(|t| centroid(&m, t).0 < 1.0 && area(&m, t) > 0.01),
        "the left region was refined to the right region's bound"
    );
    // Without -A there is no attribute column.
    ok(&refinery(&["-pq30aQ", "two.poly"], &dir));
    assert_eq!(rows(&dir.join("two.1.ele"))[0][2], 0.0);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn neigh_names_the_triangle_across_each_edge_and_edge_carries_the_markers() {
    let dir = tmpdir("neigh");
    // A square with boundary markers 5 (bottom), 6 (right), 7 (top), 8 (left) and a hole.
    let poly = "8 2 0 1\n1 0 0 0\n2 3 0 0\n3 3 3 0\n4 0 3 0\n5 1 1 0\n6 2 1 0\n7 2 2 0\n8 1 2 0\n\
                8 1\n1 1 2 5\n2 2 3 6\n3 3 4 7\n4 4 1 8\n5 5 6 9\n6 6 7 9\n7 7 8 9\n8 8 5 9\n\
                1\n1 1.5 1.5\n";
    std::fs::write(dir.join("sq.poly"), poly).expect("write");
    ok(&refinery(&["-pq25a0.2enQ", "sq.poly"], &dir));
    let m = read_mesh(&dir.join("sq.1"));
    let neigh = rows(&dir.join("sq.1.neigh"));
    assert_eq!(neigh[0][0] as usize, m.triangles.len());
    let first = m.first as i64;
    let by_number: BTreeMap<i64, [usize; 3]> = m
        .triangles
        .iter()
        .enumerate()
        .map(|(i, t)| (i as i64 + first, *t))
        .collect();
    let mut boundary_edges = BTreeSet::new();
    for r in &neigh[1..] {
        let me = r[0] as i64;
        let t = by_number[&me];
        for k in 0..3 {
            // Neighbour k is opposite vertex k: it shares the edge of the other two.
            let edge: BTreeSet<usize> = [t[(k + 1) % 3], t[(k + 2) % 3]].into();
            let n = r[1 + k] as i64;
            if n == -1 {
                boundary_edges.insert(edge.iter().copied().collect::<Vec<_>>());
                continue;
            }
            let u = by_number[&n];
            let shared: BTreeSet<usize> = u.iter().copied().filter(|v| edge.contains(v)).collect();
            assert_eq!(shared, edge, "triangle {me} and its neighbour {n}");
            // Symmetric: the neighbour names this triangle back.
            let back = &neigh[(n - first) as usize + 1];
            assert!(back[1..4].contains(&(me as f64)), "{n} does not name {me}");
        }
    }
    // .edge: each edge once; boundary edges carry their segment's marker (by position),
    // interior edges 0.
    let edges = rows(&dir.join("sq.1.edge"));
    let ne = edges[0][0] as usize;
    assert_eq!(edges[0][1], 1.0, "with markers");
    let mut seen = BTreeSet::new();
    let mut on_boundary = 0;
    for r in &edges[1..=ne] {
        let (a, b, marker) = (r[1] as usize, r[2] as usize, r[3]);
        assert!(seen.insert((a.min(b), a.max(b))), "edge {a}-{b} twice");
        let (p, q) = (m.points[&a], m.points[&b]);
        let mid = ((p.0 + q.0) / 2.0, (p.1 + q.1) / 2.0);
        let want = if mid.1 == 0.0 {
            5.0
        } else if mid.0 == 3.0 {
            6.0
        } else if mid.1 == 3.0 {
            7.0
        } else if mid.0 == 0.0 {
            8.0
        } else if (1.0..=2.0).contains(&mid.0)
            && (1.0..=2.0).contains(&mid.1)
            && (mid.0 == 1.0 || mid.0 == 2.0 || mid.1 == 1.0 || mid.1 == 2.0)
        {
            9.0
        } else {
            0.0
        };
        assert_eq!(marker, want, "edge {a}-{b} at {mid:?}");
        if want != 0.0 {
            on_boundary += 1;
            assert!(
                boundary_edges.contains(&vec![a.min(b), a.max(b)]),
                "boundary edge {a}-{b} has a neighbour in .neigh"
            );
        }
    }
    assert_eq!(
        on_boundary,
        boundary_edges.len(),
        "the -1s of .neigh are the boundary"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn errors_exit_non_zero_and_say_what_is_wrong() {
    let dir = tmpdir("errors");
    std::fs::write(
        dir.join("a.poly"),
        "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n3 0\n1 1 2\n2 2 3\n3 3 1\n0\n",
    )
    .expect("write");
    std::fs::copy(dir.join("a.poly"), dir.join("b.poly")).expect("copy");
    for (args, want) in [
        (vec!["-pq", "missing.poly"], "missing.poly"),
        (vec!["-pq", "a.poly", "b.poly"], "more than one input file"),
        (vec!["-pq", "--circles", "--lens", "a.poly"], "choose one"),
        (
            vec!["-pq", "--terminator=AC", "--no-terminator", "a.poly"],
            "--terminator and --no-terminator",
        ),
        (
            vec!["-pq", "--no-mpw", "--mpw", "a.poly"],
            "--mpw and --no-mpw",
        ),
        (
            vec!["-pq", "--presplit", "--no-presplit", "a.poly"],
            "--presplit and --no-presplit",
        ),
        (vec!["-pq", "--terminator=offf", "a.poly"], "--terminator"),
        (vec!["-pq"], "usage: refinery"),
    ] {
        let out = refinery(&args, &dir);
        assert!(!out.status.success(), "{args:?} succeeded");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(want), "{args:?}: {err}");
        // Nothing written for a failed run.
        let mut left: Vec<String> = std::fs::read_dir(&dir)
            .expect("dir")
            .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
            .collect();
        left.sort();
        assert_eq!(left, ["a.poly", "b.poly"], "{args:?} wrote files");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Edges whose two triangles are not Delaunay: the vertex across the edge strictly inside the
/// circumcircle (relative tolerance on the incircle determinant), counted by this test from
/// the written files alone.
fn non_delaunay_edges(m: &Mesh) -> usize {
    let mut across: BTreeMap<(usize, usize), Vec<usize>> = BTreeMap::new();
    for t in &m.triangles {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            across
                .entry((a.min(b), a.max(b)))
                .or_default()
                .push(t[(k + 2) % 3]);
        }
    }
    let mut bad = 0;
    for (&(a, b), opp) in &across {
        if let [c, d] = opp[..] {
            let p = |v: usize| m.points[&v];
            let (pa, pb, pc, pd) = (p(a), p(b), p(c), p(d));
            // Orient a, b, c counterclockwise, then test d against their circle.
            let orient = (pb.0 - pa.0) * (pc.1 - pa.1) - (pb.1 - pa.1) * (pc.0 - pa.0);
            let (pa, pb) = if orient > 0.0 { (pa, pb) } else { (pb, pa) };
            let row = |q: (f64, f64)| {
                let (x, y) = (q.0 - pd.0, q.1 - pd.1);
                (x, y, x * x + y * y)
            };
            let (r1, r2, r3) = (row(pa), row(pb), row(pc));
            let det = r1.0 * (r2.1 * r3.2 - r2.2 * r3.1) - r1.1 * (r2.0 * r3.2 - r2.2 * r3.0)
                + r1.2 * (r2.0 * r3.1 - r2.1 * r3.0);
            let scale = [r1, r2, r3].iter().map(|r| r.2).fold(0.0, f64::max).powi(2);
            if det > 1e-9 * scale {
                bad += 1;
            }
        }
    }
    bad
}

/// Triangles whose circumcircle holds a vertex of the mesh strictly inside (any vertex, seen
/// or not: the Delaunay property of the whole vertex set), counted by brute force.
fn non_delaunay_triangles(m: &Mesh) -> usize {
    let pts: Vec<(f64, f64)> = m.points.values().copied().collect();
    m.triangles
        .iter()
        .filter(|t| {
            let [a, b, c] = t.map(|v| m.points[&v]);
            let d = 2.0 * (a.0 * (b.1 - c.1) + b.0 * (c.1 - a.1) + c.0 * (a.1 - b.1));
            let sq = |p: (f64, f64)| p.0 * p.0 + p.1 * p.1;
            let ux = (sq(a) * (b.1 - c.1) + sq(b) * (c.1 - a.1) + sq(c) * (a.1 - b.1)) / d;
            let uy = (sq(a) * (c.0 - b.0) + sq(b) * (a.0 - c.0) + sq(c) * (b.0 - a.0)) / d;
            let r2 = (a.0 - ux).powi(2) + (a.1 - uy).powi(2);
            pts.iter().any(|p| {
                let d2 = (p.0 - ux).powi(2) + (p.1 - uy).powi(2);
                d2 < r2 * (1.0 - 1e-9)
            })
        })
        .count()
}

#[test]
fn d_makes_every_triangle_delaunay() {
    let dir = tmpdir("conforming");
    let cases = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/cases");
    // A long segment inside a rectangle with a vertex just above and one just below its
    // middle: its CDT is not Delaunay (each triangle's circle holds the other vertex).
    std::fs::write(
        dir.join("slit.poly"),
        "8 2 0 0\n1 0 0\n2 4 0\n3 4 1\n4 0 1\n5 0.5 0.5\n6 3.5 0.5\n7 2 0.56\n8 2 0.44\n\
         5 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n5 5 6\n0\n",
    )
    .expect("write");
    let mut default_bad = 0;
    for name in [
        "slit",
        "nonconvex_U_narrow_slot",
        "comb_segments_10_gap1e-2",
        "wedge_10",
    ] {
        if name != "slit" {
            std::fs::copy(
                cases.join(format!("{name}.poly")),
                dir.join(format!("{name}.poly")),
            )
            .expect("copy");
        }
        let stem = dir.join(format!("{name}.1"));
        // The constrained Delaunay triangulation alone (no -D).
        ok(&refinery(&["-pQ", &format!("{name}.poly")], &dir));
        let cdt = read_mesh(&stem);
        default_bad += non_delaunay_edges(&cdt) + non_delaunay_triangles(&cdt);
        for sw in ["-pq25DQ", "-pDQ"] {
            ok(&refinery(&[sw, &format!("{name}.poly")], &dir));
            let m = read_mesh(&stem);
            assert!(m.triangles.iter().all(|t| area(&m, t) > 0.0));
            assert_eq!(
                non_delaunay_edges(&m),
                0,
                "{name} {sw}: an edge is not Delaunay"
            );
            assert_eq!(
                non_delaunay_triangles(&m),
                0,
                "{name} {sw}: a triangle's circumcircle holds a vertex"
            );
        }
    }
    // The check is not vacuous: the constrained Delaunay triangulations have such edges.
    assert!(default_bad > 0, "the CDTs are all Delaunay too");
    let out = refinery(&["-pqD", "--lens", "wedge_10.poly"], &dir);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("conforming Delaunay"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn j_leaves_out_the_input_vertices_not_in_the_mesh() {
    let dir = tmpdir("jettison");
    // A square with a square hole, and vertex 1 alone inside the hole (so that the others
    // are renumbered when it is left out).
    std::fs::write(
        dir.join("h.poly"),
        "9 2 0 0\n1 2 2\n2 0 0\n3 4 0\n4 4 4\n5 0 4\n6 1 1\n7 3 1\n8 3 3\n9 1 3\n\
         8 0\n1 2 3\n2 3 4\n3 4 5\n4 5 2\n5 6 7\n6 7 8\n7 8 9\n8 9 6\n1\n1 1.5 2.5\n",
    )
    .expect("write");
    ok(&refinery(&["-pQ", "h.poly"], &dir));
    let kept = read_mesh(&dir.join("h.1"));
    assert!(
        kept.points.values().any(|&p| p == (2.0, 2.0)),
        "without -j every input vertex is written, as Triangle does"
    );
    ok(&refinery(&["-pjeQ", "h.poly"], &dir));
    let m = read_mesh(&dir.join("h.1"));
    let numbers: BTreeSet<usize> = m.points.keys().copied().collect();
    assert_eq!(
        numbers,
        (1..=m.points.len()).collect::<BTreeSet<_>>(),
        "numbered densely from 1"
    );
    let edges = rows(&dir.join("h.1.edge"));
    let ne = edges[0][0] as usize;
    for r in &edges[1..=ne] {
        assert!(
            numbers.contains(&(r[1] as usize)) && numbers.contains(&(r[2] as usize)),
            "edge {} names a vertex not in the .node",
            r[0]
        );
    }
    assert!(
        !m.points.values().any(|&p| p == (2.0, 2.0)),
        "-j leaves out the vertex in the hole"
    );
    assert_eq!(m.points.len(), kept.points.len() - 1);
    let used: BTreeSet<usize> = m.triangles.iter().flatten().copied().collect();
    assert_eq!(
        used.len(),
        m.points.len(),
        "every vertex written is in a triangle"
    );
    assert!((total_area(&m) - 12.0).abs() < 1e-12);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn o2_writes_six_node_triangles_with_midside_nodes_at_edge_midpoints() {
    let dir = tmpdir("second-order");
    std::fs::write(
        dir.join("sq.poly"),
        "4 2 0 1\n1 0 0 1\n2 2 0 1\n3 2 1 1\n4 0 1 1\n4 1\n1 1 2 5\n2 2 3 5\n3 3 4 5\n4 4 1 5\n0\n",
    )
    .expect("write");
    ok(&refinery(&["-pq30Q", "sq.poly"], &dir));
    let linear = read_mesh(&dir.join("sq.1"));
    ok(&refinery(&["-pq30o2Q", "sq.poly"], &dir));
    let node = rows(&dir.join("sq.1.node"));
    let ele = rows(&dir.join("sq.1.ele"));
    let nv = node[0][0] as usize;
    let (nt, per) = (ele[0][0] as usize, ele[0][1] as usize);
    assert_eq!(per, 6, "six nodes per triangle");
    assert_eq!(nt, linear.triangles.len(), "the same triangles");
    let pts: BTreeMap<usize, (f64, f64, f64)> = node[1..=nv]
        .iter()
        .map(|r| (r[0] as usize, (r[1], r[2], r[3])))
        .collect();
    let mut midside = BTreeSet::new();
    for r in &ele[1..=nt] {
        let n: Vec<usize> = r[1..7].iter().map(|&x| x as usize).collect();
        for k in 0..3 {
            // Node 4 + k lies at the midpoint of the edge opposite corner k.
            let (a, b) = (pts[&n[(k + 1) % 3]], pts[&n[(k + 2) % 3]]);
            let m = pts[&n[3 + k]];
            assert!(
                (m.0 - (a.0 + b.0) / 2.0).abs() < 1e-12 && (m.1 - (a.1 + b.1) / 2.0).abs() < 1e-12,
                "triangle {}: node {} is not the midpoint opposite corner {k}",
                r[0],
                n[3 + k]
            );
            midside.insert(n[3 + k]);
        }
    }
    // One node per edge, shared by the triangles on both sides: E = V + T - 1 on a disk.
    let v = linear.points.len();
    assert_eq!(midside.len(), v + nt - 1);
    assert_eq!(
        nv,
        v + midside.len(),
        "the midside nodes are appended to the vertices"
    );
    // Those on the boundary carry the segment's marker, the others 0.
    let on_boundary = |p: (f64, f64, f64)| {
        p.0.abs() < 1e-12
            || (p.0 - 2.0).abs() < 1e-12
            || p.1.abs() < 1e-12
            || (p.1 - 1.0).abs() < 1e-12
    };
    for &i in &midside {
        let p = pts[&i];
        assert_eq!(
            p.2,
            if on_boundary(p) { 5.0 } else { 0.0 },
            "marker of node {i}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn v_writes_the_voronoi_diagram_dual_to_the_mesh() {
    let dir = tmpdir("voronoi");
    std::fs::write(
        dir.join("sq.poly"),
        "4 2 0 0\n1 0 0\n2 2 0\n3 2 1\n4 0 1\n4 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n0\n",
    )
    .expect("write");
    ok(&refinery(&["-pq25vQ", "sq.poly"], &dir));
    let m = read_mesh(&dir.join("sq.1"));
    let vnode = rows(&dir.join("sq.1.v.node"));
    let vedge = rows(&dir.join("sq.1.v.edge"));
    let nt = m.triangles.len();
    assert_eq!(vnode[0][0] as usize, nt, "a Voronoi vertex per triangle");
    let p = |v: usize| m.points[&v];
    // Each Voronoi vertex is its triangle's circumcenter (equidistant from its corners).
    let cc: Vec<(f64, f64)> = vnode[1..=nt].iter().map(|r| (r[1], r[2])).collect();
    for (i, t) in m.triangles.iter().enumerate() {
        let d: Vec<f64> = t
            .iter()
            .map(|&v| ((p(v).0 - cc[i].0).powi(2) + (p(v).1 - cc[i].1).powi(2)).sqrt())
            .collect();
        assert!(
            (d[0] - d[1]).abs() < 1e-9 && (d[1] - d[2]).abs() < 1e-9,
            "triangle {i}: {d:?}"
        );
    }
    // One Voronoi edge per mesh edge: between the two triangles sharing it, or a ray outward.
    let mut sides: BTreeMap<(usize, usize), Vec<usize>> = BTreeMap::new();
    for (i, t) in m.triangles.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            sides.entry((a.min(b), a.max(b))).or_default().push(i);
        }
    }
    let ne = vedge[0][0] as usize;
    assert_eq!(ne, sides.len());
    let first = m.first;
    let (mut finite, mut rays) = (BTreeSet::new(), 0);
    let mut ray_edges: BTreeSet<(usize, usize)> = BTreeSet::new();
    for r in &vedge[1..=ne] {
        let a = r[1] as usize - first;
        if r[2] < 0.0 {
            // A ray from triangle a's circumcenter, pointing away from the triangle.
            rays += 1;
            let t = m.triangles[a];
            let g = centroid(&m, &t);
            let (dx, dy) = (r[3], r[4]);
            // It leaves through one of the triangle's boundary edges, perpendicularly, and
            // each boundary edge has its own ray.
            let hit = (0..3).find(|&k| {
                let (u, w) = (p(t[k]), p(t[(k + 1) % 3]));
                let key = (t[k].min(t[(k + 1) % 3]), t[k].max(t[(k + 1) % 3]));
                let mid = ((u.0 + w.0) / 2.0, (u.1 + w.1) / 2.0);
                let perpendicular = (dx * (w.0 - u.0) + dy * (w.1 - u.1)).abs() < 1e-9;
                let outward = dx * (mid.0 - g.0) + dy * (mid.1 - g.1) > 0.0;
                sides[&key].len() == 1 && perpendicular && outward && !ray_edges.contains(&key)
            });
            let k = hit.unwrap_or_else(|| panic!("ray {}", r[0]));
            ray_edges.insert((t[k].min(t[(k + 1) % 3]), t[k].max(t[(k + 1) % 3])));
        } else {
            let b = r[2] as usize - first;
            finite.insert((a.min(b), a.max(b)));
        }
    }
    let want: BTreeSet<(usize, usize)> = sides
        .values()
        .filter(|s| s.len() == 2)
        .map(|s| (s[0].min(s[1]), s[0].max(s[1])))
        .collect();
    assert_eq!(finite, want, "the finite edges join neighbouring triangles");
    assert_eq!(rays, sides.values().filter(|s| s.len() == 1).count());
    let _ = std::fs::remove_dir_all(&dir);
}
