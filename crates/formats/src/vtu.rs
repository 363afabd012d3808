//! VTK's `.vtu` out (an XML `UnstructuredGrid`, ASCII): the points, the triangles (VTK type 5,
//! or 22 for `-o2`'s 6-node triangles) and the subsegments as line cells (3, or 21 for 3-node
//! lines), with cell data `marker` (the segment marker of a line, 0 on a triangle) and
//! `attribute` (the region attribute of a triangle, 0 on a line), and point data
//! `vertex_marker`, and each numeric property of the regions (GeoJSON features') as cell data
//! of its name. ParaView and meshio read it as it is.

use crate::msh::{line_nodes, midside_of_edges, nodes_of};
use refinery_engine::poly::OutputMesh;
use std::fmt::Write as _;

/// XML-escapes a name for an attribute value.
fn escaped(name: &str) -> String {
    name.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// `names.values` (the regions' numeric properties) become cell data arrays of those names:
/// each triangle the value of its region's attribute (NaN where the region has none), each
/// line NaN.
pub fn write(m: &OutputMesh, names: &crate::msh::Names) -> String {
    let mid = midside_of_edges(m);
    let second = !m.midside.is_empty();
    let (tri_type, line_type) = if second { (22, 21) } else { (5, 3) };
    let nt = m.triangles.len();
    let nl = m.subsegments.len();
    let mut s = String::new();
    s.push_str("<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n<UnstructuredGrid>\n");
    let _ = writeln!(
        s,
        "<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">",
        m.points.len(),
        nt + nl
    );
    s.push_str("<PointData>\n<DataArray type=\"Int32\" Name=\"vertex_marker\" format=\"ascii\">\n");
    for k in 0..m.points.len() {
        let _ = write!(s, "{} ", m.markers.get(k).copied().unwrap_or(0));
    }
    s.push_str("\n</DataArray>\n</PointData>\n");
    s.push_str(
        "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n",
    );
    for p in &m.points {
        let _ = writeln!(s, "{:?} {:?} 0", p.x, p.y);
    }
    s.push_str("</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n");
    let mut offsets = Vec::with_capacity(nt + nl);
    let mut off = 0;
    for t in 0..nt {
        let n = nodes_of(m, t);
        off += n.len();
        offsets.push(off);
        for v in n {
            let _ = write!(s, "{v} ");
        }
        s.push('\n');
    }
    for k in 0..nl {
        let n = line_nodes(m, &mid, k);
        off += n.len();
        offsets.push(off);
        for v in n {
            let _ = write!(s, "{v} ");
        }
        s.push('\n');
    }
    s.push_str("</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n");
    for o in offsets {
        let _ = write!(s, "{o} ");
    }
    s.push_str("\n</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n");
    for _ in 0..nt {
        let _ = write!(s, "{tri_type} ");
    }
    for _ in 0..nl {
        let _ = write!(s, "{line_type} ");
    }
    s.push_str("\n</DataArray>\n</Cells>\n<CellData>\n<DataArray type=\"Int32\" Name=\"marker\" format=\"ascii\">\n");
    for _ in 0..nt {
        s.push_str("0 ");
    }
    for &(_, mk) in &m.subsegments {
        let _ = write!(s, "{mk} ");
    }
    s.push_str(
        "\n</DataArray>\n<DataArray type=\"Float64\" Name=\"attribute\" format=\"ascii\">\n",
    );
    for t in 0..nt {
        let _ = write!(s, "{:?} ", m.attributes.get(t).copied().unwrap_or(0.0));
    }
    for _ in 0..nl {
        s.push_str("0 ");
    }
    s.push_str("\n</DataArray>\n");
    for (name, values) in &names.values {
        if name == "marker" || name == "attribute" {
            continue; // the arrays above keep their names
        }
        let _ = writeln!(
            s,
            "<DataArray type=\"Float64\" Name=\"{}\" format=\"ascii\">",
            escaped(name)
        );
        let of: std::collections::HashMap<u64, f64> =
            values.iter().map(|&(a, v)| (a.to_bits(), v)).collect();
        for t in 0..nt {
            let a = m.attributes.get(t).copied().unwrap_or(0.0);
            match of.get(&a.to_bits()) {
                Some(v) => {
                    let _ = write!(s, "{v:?} ");
                }
                None => s.push_str("NaN "),
            }
        }
        for _ in 0..nl {
            s.push_str("NaN ");
        }
        s.push_str("\n</DataArray>\n");
    }
    s.push_str("</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n");
    s
}
