//! Geometry in, meshes out (#32), judged by programs that are not refinery: real SVG, DXF and
//! GeoJSON files from `../shared/real-inputs/formats/` (as their programs wrote them) mesh,
//! pass `check_mesh.py`, and have their material and holes where the file's own rule puts them
//! (`tests/formats_oracle.py`, which reads the source again with svgelements, ezdxf or json);
//! `.msh` and `.vtu` read back by meshio and the `.msh` by gmsh itself; a size field measured edge by edge; holes by
//! nesting against the hole points of `../shared/cases/`; the zero-vertex `.poly`.

mod common;
use common::*;
use std::path::{Path, PathBuf};
use std::process::Command;

fn formats_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/real-inputs/formats")
}

fn oracle() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/formats_oracle.py")
}

fn python(args: &[&str]) -> (bool, String) {
    let out = Command::new("python3")
        .args(args)
        .output()
        .expect("python3 runs");
    (
        out.status.success(),
        format!(
            "{}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        ),
    )
}

/// Copies `src` into `dir`; returns its file name.
fn copy_in(dir: &Path, src: &Path) -> String {
    let name = src
        .file_name()
        .and_then(|n| n.to_str())
        .expect("name")
        .to_string();
    std::fs::copy(src, dir.join(&name)).expect("copy");
    name
}

/// The real drawings, by format folder.
fn drawings() -> Vec<PathBuf> {
    let mut out = Vec::new();
    for sub in ["svg", "dxf", "geojson"] {
        let mut v: Vec<PathBuf> = std::fs::read_dir(formats_dir().join(sub))
            .expect("shared/real-inputs/formats")
            .map(|e| e.expect("entry").path())
            .collect();
        v.sort();
        out.extend(v);
    }
    out
}

/// Every drawing is judged by the oracle: holes by winding (`nonzero`: the 8 and the gear),
/// by `evenodd` (the PDF's letters, the pentagram), letters with counters, clip art with
/// overlapping fills and a text-flow rect browsers do not draw, a skewed rect in a scaled
/// group, units in `mm`, a stroke font whose letters close up to rounding, an enclave in a
/// GeoJSON country, a lake with its island, a union of rings that share edges up to their
/// decimals, routes and rivers without polygons (their convex hull), DXF bulges (full
/// circles of two bulges, a 281° arc, a closing bulge), an INSERTed block with its base
/// point, open splines meeting up to rounding, polylines in a tilted object coordinate
/// system, an AC1003 file and one with nameless tables (ezdxf reads those two through its
/// recovery reader). The oracles run two at a time.
#[test]
fn real_drawings_mesh_valid_with_holes_where_their_rule_puts_them() {
    let dir = tmpdir("drawings");
    let mut failures = Vec::new();
    let mut meshed = Vec::new();
    for src in drawings() {
        let name = copy_in(&dir, &src);
        let out = refinery(&["-Q", "-q30", &name], &dir);
        if !out.status.success() {
            failures.push(format!("{name}: {}", String::from_utf8_lossy(&out.stderr)));
            continue;
        }
        let stem = name.rsplit_once('.').expect("ext").0;
        let mesh = dir.join(format!("{stem}.1"));
        let (_, report) = check_mesh_report(&with(&mesh, "poly"), &mesh, &[]);
        if report["failures"].as_array().is_none_or(|f| !f.is_empty()) {
            failures.push(format!("{name}: check_mesh.py: {}", report["failures"]));
        }
        meshed.push((name, mesh));
    }
    assert_eq!(
        meshed.len(),
        drawings().len(),
        "every drawing meshes: {failures:#?}"
    );
    assert!(
        meshed.len() >= 41,
        "the 41 files of real-inputs/formats ({})",
        meshed.len()
    );
    let next = std::sync::atomic::AtomicUsize::new(0);
    let disagreements = std::sync::Mutex::new(Vec::new());
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| loop {
                let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                let Some((name, mesh)) = meshed.get(k) else {
                    break;
                };
                let (agree, said) = python(&[
                    oracle().to_str().expect("path"),
                    dir.join(name).to_str().expect("path"),
                    mesh.to_str().expect("path"),
                ]);
                if !agree {
                    disagreements
                        .lock()
                        .expect("lock")
                        .push(format!("{name}: the oracle disagrees: {}", said.trim()));
                }
            });
        }
    });
    failures.extend(disagreements.into_inner().expect("lock"));
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn msh_and_vtu_are_read_back_by_meshio_and_gmsh_with_points_cells_and_markers() {
    let dir = tmpdir("meshio");
    // Layers as markers (DXF), features as attributes (GeoJSON), and -o2.
    for (file, extra) in [
        ("dxf/openscad_example009.dxf", vec!["--msh"]),
        ("geojson/worldgeojson_ZAF.geojson", vec!["--msh=2.2"]),
        ("geojson/turf_brazil_states.geojson", vec!["--msh", "-A"]),
        ("svg/bootstrap_gear-fill.svg", vec!["--msh=2.2", "-o2"]),
        ("svg/bootstrap_filetype-pdf.svg", vec!["--msh", "-o2"]),
    ] {
        let name = copy_in(&dir, &formats_dir().join(file));
        let mut args = vec!["-Q", "-q30", "--vtu", "-A"];
        args.extend(extra.iter().copied());
        args.push(&name);
        ok(&refinery(&args, &dir));
        let stem = dir.join(format!("{}.1", name.rsplit_once('.').expect("ext").0));
        let script = r##"
import sys, numpy as np, meshio
stem = sys.argv[1]
node = np.loadtxt(stem + ".node", skiprows=1, comments="#", ndmin=2)
ele = np.loadtxt(stem + ".ele", skiprows=1, comments="#", ndmin=2)
poly = open(stem + ".poly").read().split("\n")
base = int(node[:, 0].min())
pts = node[:, 1:3]
k = 6 if "-o2" in sys.argv else 3
tris = ele[:, 1:1 + k].astype(int) - base
attrs = ele[:, 1 + k] if ele.shape[1] > 1 + k else np.zeros(len(tris))
for ext in ("msh", "vtu"):
    m = meshio.read(stem + "." + ext)
    assert np.array_equal(m.points[:, :2], pts), ext + ": points differ"
    kind = "triangle6" if k == 6 else "triangle"
    got = np.concatenate([c.data for c in m.cells if c.type == kind])
    # Same triangles as the .ele (Triangle's -o2 lists midside nodes opposite corners;
    # gmsh and VTK by edges 0-1, 1-2, 2-0).
    want = tris if k == 3 else tris[:, [0, 1, 2, 5, 3, 4]]
    # Grouped by physical group in the .msh: compared as sets, keyed by sorted corners.
    by_key = {tuple(sorted(t[:3])): (tuple(t), a) for t, a in zip(want.tolist(), attrs.tolist())}
    assert len(got) == len(want) and all(by_key.get(tuple(sorted(g[:3])), (None,))[0] == tuple(g) for g in got.tolist()), ext + ": triangles differ"
    got_attr = [by_key[tuple(sorted(g[:3]))][1] for g in got.tolist()]
    lines = np.concatenate([c.data for c in m.cells if c.type in ("line", "line3")])
    if ext == "vtu":
        blocks = [i for i, c in enumerate(m.cells) if c.type == kind]
        a = np.concatenate([m.cell_data["attribute"][i] for i in blocks])
        assert np.array_equal(a, got_attr), "vtu: attributes differ"
        mk = np.concatenate([m.cell_data["marker"][i] for i, c in enumerate(m.cells) if c.type in ("line", "line3")])
    else:
        phys = m.cell_data["gmsh:physical"]
        tb = [i for i, c in enumerate(m.cells) if c.type == kind]
        tp = np.concatenate([phys[i] for i in tb])
        distinct = sorted(set(attrs.tolist()))
        integral = all(a >= 1 and a == int(a) for a in distinct)
        want_tags = [int(a) if integral else distinct.index(a) + 1 for a in got_attr]
        assert np.array_equal(tp, want_tags), "msh: physical tags of triangles differ"
        mk = np.concatenate([phys[i] for i, c in enumerate(m.cells) if c.type in ("line", "line3")])
    # Every subsegment of the output .poly with a positive marker is a line with that marker.
    seg = {}
    hdr = [l.split() for l in poly if l.split() and not l.startswith("#")]
    ns, nm = int(hdr[1][0]), int(hdr[1][1])
    for row in hdr[2:2 + ns]:
        a, b = int(row[1]) - base, int(row[2]) - base
        seg[(min(a, b), max(a, b))] = int(row[3]) if nm else 0
    got_seg = {(min(l[0], l[1]), max(l[0], l[1])): int(v) for l, v in zip(lines, mk)}
    want_seg = {e: v for e, v in seg.items() if v > 0 or ext == "vtu"}
    assert got_seg == want_seg, ext + ": lines and markers differ from the .poly's segments"
# gmsh's own reader (the wheel from PyPI): the same nodes, triangles and lines, and a
# physical group for each marker and attribute.
import gmsh
gmsh.initialize()
gmsh.option.setNumber("General.Terminal", 0)
gmsh.open(stem + ".msh")
tags, _, _ = gmsh.model.mesh.getNodes()
assert len(tags) == len(pts), "gmsh: nodes differ"
_, t2, _ = gmsh.model.mesh.getElements(2)
assert sum(len(t) for t in t2) == len(tris), "gmsh: triangles differ"
_, t1, _ = gmsh.model.mesh.getElements(1)
assert sum(len(t) for t in t1) == sum(1 for v in seg.values() if v > 0), "gmsh: lines differ"
groups = gmsh.model.getPhysicalGroups()
assert {t for d, t in groups if d == 1} == {v for v in seg.values() if v > 0}, "gmsh: line groups"
assert len([1 for d, t in groups if d == 2]) == len(set(attrs.tolist())), "gmsh: surface groups"
gmsh.finalize()
print("ok", stem)
"##;
        let mut a = vec!["-c", script, stem.to_str().expect("path")];
        a.extend(extra.iter().copied());
        let (good, said) = python(&a);
        assert!(good, "{name}: {said}");
    }
}

#[test]
fn geojson_numeric_properties_are_cell_data_of_the_vtu_where_the_features_are() {
    // The Brazilian states, each with its population: every triangle of the .vtu carries the
    // population of the state its centroid lies in, found here from the GeoJSON by shapely
    // (not refinery's importer), and every line NaN.
    let dir = tmpdir("values");
    let name = copy_in(
        &dir,
        &formats_dir().join("geojson/turf_brazil_states.geojson"),
    );
    ok(&refinery(&["-Q", "-q25", "--vtu", &name], &dir));
    let script = r##"
import sys, json, math, numpy as np, meshio, shapely
from shapely.geometry import shape
src, vtu = sys.argv[1], sys.argv[2]
feats = json.load(open(src))["features"]
shapes = [shape(f["geometry"]) for f in feats]
m = meshio.read(vtu)
assert "population" in m.cell_data, sorted(m.cell_data)
checked = 0
for i, c in enumerate(m.cells):
    vals = m.cell_data["population"][i]
    if c.type != "triangle":
        assert all(math.isnan(v) for v in vals), "lines carry no value"
        continue
    cent = m.points[c.data][:, :, :2].mean(axis=1)
    for (x, y), v in zip(cent, vals):
        inside = [k for k, g in enumerate(shapes) if g.contains(shapely.Point(x, y))]
        if len(inside) != 1:
            continue  # on a shared border, within rounding
        assert v == feats[inside[0]]["properties"]["population"], (x, y, v, inside)
        checked += 1
assert checked > 1000, checked
print("ok", checked)
"##;
    let vtu = dir.join(format!("{}.1.vtu", name.rsplit_once('.').expect("ext").0));
    let src = dir.join(&name);
    let (good, said) = python(&[
        "-c",
        script,
        src.to_str().expect("path"),
        vtu.to_str().expect("path"),
    ]);
    assert!(good, "{said}");
}

#[test]
fn size_field_bounds_every_edge_at_its_midpoint_without_overrefining() {
    let dir = tmpdir("size");
    std::fs::write(dir.join("s.poly"), SQUARE).expect("input");
    let expr = "0.01 + 0.08*hypot(x - 1, y)";
    ok(&refinery(
        &["-Q", "-pq25", &format!("--size={expr}"), "s.poly"],
        &dir,
    ));
    let m = read_mesh(&dir.join("s.1"));
    let size = |x: f64, y: f64| 0.01 + 0.08 * (x - 1.0).hypot(y);
    let (mut worst, mut sum, mut n) = (0.0f64, 0.0, 0usize);
    let mut seen = std::collections::BTreeSet::new();
    for t in &m.triangles {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            if !seen.insert((a.min(b), a.max(b))) {
                continue;
            }
            let (p, q) = (m.points[&a], m.points[&b]);
            let len = (p.0 - q.0).hypot(p.1 - q.1);
            let h = size((p.0 + q.0) / 2.0, (p.1 + q.1) / 2.0);
            worst = worst.max(len / h);
            sum += len / h;
            n += 1;
        }
    }
    assert!(worst <= 1.0 + 1e-9, "an edge exceeds the field: {worst}");
    let mean = sum / n as f64;
    assert!(
        mean >= 0.5,
        "on average no more than 2x finer than the field: {mean}"
    );
    // The field is followed: far more triangles near (1, 0) than near (0, 1).
    let near = |cx: f64, cy: f64| {
        m.triangles
            .iter()
            .filter(|t| {
                let c = centroid(&m, t);
                (c.0 - cx).hypot(c.1 - cy) < 0.2
            })
            .count()
    };
    assert!(
        near(0.9, 0.1) > 4 * near(0.1, 0.9),
        "{} vs {}",
        near(0.9, 0.1),
        near(0.1, 0.9)
    );
    // A bad expression is an error naming the place.
    let out = refinery(&["-Q", "-pq25", "--size=0.1 + hypot(x", "s.poly"], &dir);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("')' expected"));
    let out = refinery(&["-Q", "-pq25", "--size=eval(x)", "s.poly"], &dir);
    assert!(String::from_utf8_lossy(&out.stderr).contains("unknown name 'eval'"));
}

const SQUARE: &str = "8 2 0 0\n1 0 0\n2 1 0\n3 1 1\n4 0 1\n5 0.35 0.35\n6 0.65 0.35\n7 0.65 0.65\n8 0.35 0.65\n8 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n5 5 6\n6 6 7\n7 7 8\n8 8 5\n1\n1 0.5 0.5\n";

#[test]
fn holes_by_nesting_give_the_mesh_the_hole_points_give() {
    let dir = tmpdir("nesting");
    let mut compared = 0;
    let mut entries: Vec<PathBuf> = std::fs::read_dir(cases_dir())
        .expect("cases")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "poly"))
        .collect();
    entries.sort();
    for p in entries {
        let text = std::fs::read_to_string(&p).expect("case");
        // Every case is read (none is skipped unread); those with hole points are compared.
        let f = refinery_engine::poly::parse_poly(&text, None)
            .unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        assert!(
            !f.needs_node_file,
            "{}: a case with its own vertices",
            p.display()
        );
        if f.pslg.holes.is_empty() {
            continue;
        }
        let mut bare = f.pslg.clone();
        bare.holes.clear();
        std::fs::write(dir.join("given.poly"), &text).expect("write");
        std::fs::write(
            dir.join("auto.poly"),
            refinery_engine::poly::write_poly(&bare, f.base),
        )
        .expect("write");
        ok(&refinery(&["-Q", "-pq28", "given.poly"], &dir));
        ok(&refinery(
            &["-Q", "-pq28", "--holes=auto", "auto.poly"],
            &dir,
        ));
        for ext in ["node", "ele"] {
            let a = std::fs::read_to_string(dir.join(format!("given.1.{ext}"))).expect("out");
            let b = std::fs::read_to_string(dir.join(format!("auto.1.{ext}"))).expect("out");
            assert!(a == b, "{}: the meshes differ in .{ext}", p.display());
        }
        compared += 1;
    }
    // ../shared/cases has 7 inputs with hole points.
    assert!(compared >= 7, "cases with hole points compared: {compared}");
}

#[test]
fn a_zero_vertex_poly_reads_its_node_numbered_from_zero() {
    let dir = tmpdir("zero-vertex");
    std::fs::write(dir.join("z.node"), "4 2 0 0\n0 0 0\n1 1 0\n2 1 1\n3 0 1\n").expect("w");
    std::fs::write(
        dir.join("z.poly"),
        "0 2 0 0\n4 0\n0 0 1\n1 1 2\n2 2 3\n3 3 0\n0\n",
    )
    .expect("w");
    ok(&refinery(&["-Q", "-pq30", "z.poly"], &dir));
    // Its own output pair (a zero-vertex .poly beside a .node numbered from zero) reads too.
    assert!(std::fs::read_to_string(dir.join("z.1.poly"))
        .expect("out")
        .starts_with("0 2 0"));
    ok(&refinery(&["-Q", "-pq30", "z.1.poly"], &dir));
    // A segment naming a vertex the .node does not have is still an error.
    std::fs::write(dir.join("y.node"), "3 2 0 0\n0 0 0\n1 1 0\n2 1 1\n").expect("w");
    std::fs::write(dir.join("y.poly"), "0 2 0 0\n1 0\n0 0 7\n0\n").expect("w");
    let out = refinery(&["-Q", "-p", "y.poly"], &dir);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("endpoint 7 is not a vertex"));
}
