//! gmsh's `.msh` out, version 4.1 (gmsh ≥ 4.1) or 2.2 (older readers, FEniCS's dolfin-convert,
//! many solvers' own readers), ASCII.
//!
//! The mesh becomes one surface entity per region attribute and one curve entity per segment
//! marker; each is its own physical group, so a solver finds its boundary conditions and its
//! materials by physical tag: subsegments (line elements) tagged with their marker, triangles
//! with their attribute. Physical tags must be positive: markers ≤ 0 get no physical group
//! (their lines are left out), and attributes that are not all positive integers are numbered
//! 1, 2, ... in increasing order (the names say which value each stands for). With `-o2` the
//! elements are second order (6-node triangles, 3-node lines), nodes in gmsh's order.

use refinery_engine::poly::OutputMesh;
use std::fmt::Write as _;

/// The two versions written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Version {
    V41,
    V22,
}

impl Version {
    pub fn parse(s: &str) -> Result<Version, String> {
        match s {
            "" | "4" | "4.1" => Ok(Version::V41),
            "2" | "2.2" => Ok(Version::V22),
            other => Err(format!(
                "msh version '{other}' is not one refinery writes (4.1 or 2.2)"
            )),
        }
    }
}

/// Names for markers and attributes (from the importer: DXF layers, GeoJSON features).
#[derive(Clone, Debug, Default)]
pub struct Names {
    pub markers: Vec<(i32, String)>,
    pub attributes: Vec<(f64, String)>,
    /// Numeric properties of the regions, by name: `(property, [(attribute, value)])`
    /// (written by `.vtu` as cell data).
    pub values: Vec<(String, Vec<(f64, f64)>)>,
}

/// The physical groups: `(dim, tag, name)` and the element lists they hold.
pub(crate) struct Groups {
    /// Segment marker → physical tag (same value), in increasing order.
    pub lines: Vec<(i32, Vec<usize>)>,
    /// Physical tag, the attribute it stands for, the triangles.
    pub surfaces: Vec<(i32, f64, Vec<usize>)>,
}

pub(crate) fn groups(m: &OutputMesh) -> Groups {
    let mut lines: std::collections::BTreeMap<i32, Vec<usize>> = Default::default();
    for (k, &(_, mk)) in m.subsegments.iter().enumerate() {
        if mk > 0 {
            lines.entry(mk).or_default().push(k);
        }
    }
    let mut values: Vec<f64> = m.attributes.clone();
    if values.is_empty() {
        values = vec![0.0; m.triangles.len()];
    }
    let mut distinct: Vec<f64> = values.clone();
    distinct.sort_by(f64::total_cmp);
    distinct.dedup();
    let integral = distinct
        .iter()
        .all(|&a| a >= 1.0 && a.fract() == 0.0 && a <= i32::MAX as f64);
    let tag_of = |a: f64| -> i32 {
        if integral {
            a as i32
        } else {
            distinct.iter().position(|&d| d == a).unwrap_or(0) as i32 + 1
        }
    };
    let mut surfaces: Vec<(i32, f64, Vec<usize>)> = distinct
        .iter()
        .map(|&a| (tag_of(a), a, Vec::new()))
        .collect();
    for (t, &a) in values.iter().enumerate() {
        let i = distinct.iter().position(|&d| d == a).unwrap_or(0);
        surfaces[i].2.push(t);
    }
    Groups {
        lines: lines.into_iter().collect(),
        surfaces,
    }
}

/// The six nodes of triangle `t` in gmsh's and VTK's order (corners, then the midpoints of
/// edges 0–1, 1–2, 2–0), or its three corners.
pub(crate) fn nodes_of(m: &OutputMesh, t: usize) -> Vec<usize> {
    let c = m.triangles[t];
    match m.midside.get(t) {
        Some(s) => vec![c[0], c[1], c[2], s[2], s[0], s[1]],
        None => c.to_vec(),
    }
}

/// The nodes of subsegment `k`: its ends, and its midside node with `-o2`.
pub(crate) fn line_nodes(
    m: &OutputMesh,
    mid: &std::collections::HashMap<[usize; 2], usize>,
    k: usize,
) -> Vec<usize> {
    let [a, b] = m.subsegments[k].0;
    match mid.get(&[a.min(b), a.max(b)]) {
        Some(&c) => vec![a, b, c],
        None => vec![a, b],
    }
}

/// The midside node of each edge, from the triangles' (empty without `-o2`).
pub(crate) fn midside_of_edges(m: &OutputMesh) -> std::collections::HashMap<[usize; 2], usize> {
    let mut out = std::collections::HashMap::new();
    for (t, s) in m.midside.iter().enumerate() {
        let c = m.triangles[t];
        for k in 0..3 {
            let (a, b) = (c[(k + 1) % 3], c[(k + 2) % 3]);
            out.insert([a.min(b), a.max(b)], s[k]);
        }
    }
    out
}

fn name_of_marker(names: &Names, mk: i32) -> String {
    names
        .markers
        .iter()
        .find(|(m, _)| *m == mk)
        .map(|(_, n)| n.clone())
        .unwrap_or_else(|| format!("marker {mk}"))
}

fn name_of_attribute(names: &Names, a: f64) -> String {
    names
        .attributes
        .iter()
        .find(|(v, _)| *v == a)
        .map(|(_, n)| n.clone())
        .unwrap_or_else(|| {
            if a == 0.0 {
                "domain".to_string()
            } else {
                format!("attribute {a}")
            }
        })
}

fn quoted(s: &str) -> String {
    format!("\"{}\"", s.replace(['"', '\n', '\r'], "'"))
}

fn num(s: &mut String, x: f64) {
    let _ = write!(s, "{}", zfmt(x));
}

/// Shortest round-trip decimal.
fn zfmt(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else {
        format!("{x:?}")
    }
}

/// The mesh as `.msh` text.
pub fn write(m: &OutputMesh, names: &Names, version: Version) -> String {
    let g = groups(m);
    let mid = midside_of_edges(m);
    let second = !m.midside.is_empty();
    let (tri_type, line_type) = if second { (9, 8) } else { (2, 1) };
    let mut s = String::new();
    s.push_str(match version {
        Version::V41 => "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n",
        Version::V22 => "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n",
    });
    let _ = writeln!(s, "$PhysicalNames\n{}", g.lines.len() + g.surfaces.len());
    for (mk, _) in &g.lines {
        let _ = writeln!(s, "1 {mk} {}", quoted(&name_of_marker(names, *mk)));
    }
    for (tag, a, _) in &g.surfaces {
        let _ = writeln!(s, "2 {tag} {}", quoted(&name_of_attribute(names, *a)));
    }
    s.push_str("$EndPhysicalNames\n");
    let n_nodes = m.points.len();
    let n_elems: usize = g.lines.iter().map(|l| l.1.len()).sum::<usize>()
        + g.surfaces.iter().map(|x| x.2.len()).sum::<usize>();
    match version {
        Version::V41 => {
            // Entities: curve k+1 for each marker, surface k+1 for each attribute.
            let bbox = |idx: &mut dyn Iterator<Item = usize>| {
                let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
                for i in idx {
                    let p = m.points[i];
                    lo = [lo[0].min(p.x), lo[1].min(p.y)];
                    hi = [hi[0].max(p.x), hi[1].max(p.y)];
                }
                if !lo[0].is_finite() {
                    (lo, hi) = ([0.0; 2], [0.0; 2]);
                }
                format!(
                    "{} {} 0 {} {} 0",
                    zfmt(lo[0]),
                    zfmt(lo[1]),
                    zfmt(hi[0]),
                    zfmt(hi[1])
                )
            };
            let _ = writeln!(s, "$Entities\n0 {} {} 0", g.lines.len(), g.surfaces.len());
            for (k, (mk, segs)) in g.lines.iter().enumerate() {
                let b = bbox(&mut segs.iter().flat_map(|&i| m.subsegments[i].0));
                let _ = writeln!(s, "{} {b} 1 {mk} 0", k + 1);
            }
            for (k, (tag, _, tris)) in g.surfaces.iter().enumerate() {
                let b = bbox(&mut tris.iter().flat_map(|&t| m.triangles[t]));
                let _ = writeln!(s, "{} {b} 1 {tag} 0", k + 1);
            }
            s.push_str("$EndEntities\n");
            // Nodes: one block on the first surface.
            let _ = writeln!(s, "$Nodes\n1 {n_nodes} {} {n_nodes}", n_nodes.min(1));
            let _ = writeln!(s, "2 1 0 {n_nodes}");
            for i in 0..n_nodes {
                let _ = writeln!(s, "{}", i + 1);
            }
            for p in &m.points {
                num(&mut s, p.x);
                s.push(' ');
                num(&mut s, p.y);
                s.push_str(" 0\n");
            }
            s.push_str("$EndNodes\n");
            let _ = writeln!(
                s,
                "$Elements\n{} {n_elems} {} {n_elems}",
                g.lines.len() + g.surfaces.len(),
                n_elems.min(1)
            );
            let mut id = 0;
            for (k, (_, segs)) in g.lines.iter().enumerate() {
                let _ = writeln!(s, "1 {} {line_type} {}", k + 1, segs.len());
                for &i in segs {
                    id += 1;
                    let _ = write!(s, "{id}");
                    for v in line_nodes(m, &mid, i) {
                        let _ = write!(s, " {}", v + 1);
                    }
                    s.push('\n');
                }
            }
            for (k, (_, _, tris)) in g.surfaces.iter().enumerate() {
                let _ = writeln!(s, "2 {} {tri_type} {}", k + 1, tris.len());
                for &t in tris {
                    id += 1;
                    let _ = write!(s, "{id}");
                    for v in nodes_of(m, t) {
                        let _ = write!(s, " {}", v + 1);
                    }
                    s.push('\n');
                }
            }
            s.push_str("$EndElements\n");
        }
        Version::V22 => {
            let _ = writeln!(s, "$Nodes\n{n_nodes}");
            for (i, p) in m.points.iter().enumerate() {
                let _ = write!(s, "{} ", i + 1);
                num(&mut s, p.x);
                s.push(' ');
                num(&mut s, p.y);
                s.push_str(" 0\n");
            }
            s.push_str("$EndNodes\n");
            let _ = writeln!(s, "$Elements\n{n_elems}");
            let mut id = 0;
            for (k, (mk, segs)) in g.lines.iter().enumerate() {
                for &i in segs {
                    id += 1;
                    let _ = write!(s, "{id} {line_type} 2 {mk} {}", k + 1);
                    for v in line_nodes(m, &mid, i) {
                        let _ = write!(s, " {}", v + 1);
                    }
                    s.push('\n');
                }
            }
            for (k, (tag, _, tris)) in g.surfaces.iter().enumerate() {
                for &t in tris {
                    id += 1;
                    let _ = write!(s, "{id} {tri_type} 2 {tag} {}", k + 1);
                    for v in nodes_of(m, t) {
                        let _ = write!(s, " {}", v + 1);
                    }
                    s.push('\n');
                }
            }
            s.push_str("$EndElements\n");
        }
    }
    s
}
