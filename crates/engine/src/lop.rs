//! Corner-lopping (§6.1, Fig. 22; Bern, Eppstein and Gilbert; Ruppert), the traditional way
//! of handling small input angles, kept as a comparison mode for the Terminator (Fig. 23).
//!
//! Every apex `a` of an input angle below 60° (measured inside the domain) is shielded: a
//! circle of radius `lfs(a)/3` (lfs of the original PSLG, §3.2) meets the segments at `a`;
//! the arcs between them that lie inside the domain are divided into arcs of at most 60°;
//! the chords of those arcs ("shield edges") become segments of a modified PSLG `X'` that no
//! longer contains `a`, and the segments at `a` are shortened to the circle. `X'` is refined
//! as usual; afterwards each lopped corner is filled with a fan of triangles around `a`
//! ([`crate::Refiner`] does that as its last steps, one [`crate::Event::FillCorner`] each).

use crate::build::InitialMesh;
use crate::geometry::Point;
use crate::lfs::LocalFeatureSize;
use crate::mesh::{prev, VertexId, NONE};
use crate::pslg::Pslg;

/// One lopped corner of the plan (indices are vertices of `X'`).
#[derive(Clone, Debug, PartialEq)]
pub struct PlannedCorner {
    /// The apex (kept in `X'`'s vertex list, but outside its domain).
    pub apex: usize,
    /// The shield's chords (segments of `X'`).
    pub chords: Vec<[usize; 2]>,
    /// The points where the apex's segments meet the circle, with the input segment each
    /// comes from: the spokes along input segments.
    pub spokes: Vec<(usize, u32)>,
    /// Area of the lopped polygon (what the fan gives back).
    pub area: f64,
}

/// The modified PSLG `X'` and its lopped corners.
#[derive(Clone, Debug)]
pub struct LopPlan {
    pub pslg: Pslg,
    /// `X'`'s segment `i` comes from input segment `input[i]` (`NONE` for chords).
    pub segment_input: Vec<u32>,
    pub corners: Vec<PlannedCorner>,
}

/// Plans the lopping of the initial CDT `im` of the input (its vertices keep their indices as
/// the first vertices of `X'`). `holes`, `regions` are the input's.
pub fn plan(im: &InitialMesh, input: &Pslg) -> LopPlan {
    let m = &im.mesh;
    let n0 = m.points.len();
    let feature_pslg = Pslg {
        vertices: m.points.clone(),
        segments: im
            .segments
            .iter()
            .map(|s| [s.a as usize, s.b as usize])
            .collect(),
        ..Pslg::default()
    };
    let lfs = LocalFeatureSize::new(&feature_pslg);
    // Segments at each vertex: (angle, segment index).
    let mut at: Vec<Vec<(f64, usize)>> = vec![Vec::new(); n0];
    for (i, s) in im.segments.iter().enumerate() {
        let (a, b) = (m.pt(s.a), m.pt(s.b));
        at[s.a as usize].push(((b.y - a.y).atan2(b.x - a.x), i));
        at[s.b as usize].push(((a.y - b.y).atan2(a.x - b.x), i));
    }
    let mut vertices = m.points.clone();
    let mut corners = Vec::new();
    let mut holes = input.holes.clone();
    // (apex, segment) -> the X' vertex where the segment meets the apex's circle.
    let mut cut: Vec<(usize, usize, usize)> = Vec::new();
    for (a, segs) in at.iter_mut().enumerate() {
        if segs.len() < 2 || m.vert_edge[a] == NONE {
            continue;
        }
        segs.sort_by(|x, y| x.0.total_cmp(&y.0));
        let pa = m.pt(a as VertexId);
        let k = segs.len();
        // Sectors: from segs[j] counterclockwise to segs[j+1].
        let sectors: Vec<(f64, f64, bool)> = (0..k)
            .map(|j| {
                let t0 = segs[j].0;
                let mut t1 = segs[(j + 1) % k].0;
                if t1 <= t0 {
                    t1 += std::f64::consts::TAU;
                }
                let mid = 0.5 * (t0 + t1);
                (t0, t1 - t0, interior_direction(im, a as VertexId, mid))
            })
            .collect();
        let small = sectors
            .iter()
            .any(|&(_, d, inside)| inside && d.to_degrees() < 60.0);
        if !small {
            continue;
        }
        let rho = lfs.at_vertex(a) / 3.0;
        // The shield's points must be distinct from the apex and each other in doubles.
        let mag = pa.x.abs().max(pa.y.abs());
        if !(rho.is_finite() && rho > mag * 1e-9 && rho > 0.0) {
            continue;
        }
        let on_circle = |t: f64| Point::new(pa.x + rho * t.cos(), pa.y + rho * t.sin());
        let first = vertices.len();
        for &(t, s) in segs.iter() {
            vertices.push(on_circle(t));
            cut.push((a, s, vertices.len() - 1));
        }
        let mut chords = Vec::new();
        let mut area = 0.0;
        for (j, &(t0, d, inside)) in sectors.iter().enumerate() {
            if !inside {
                continue;
            }
            let n = ((d.to_degrees() / 60.0) - 1e-9).ceil().max(1.0) as usize;
            let mut prev_v = first + j;
            for i in 1..=n {
                let v = if i == n {
                    first + (j + 1) % k
                } else {
                    vertices.push(on_circle(t0 + d * i as f64 / n as f64));
                    vertices.len() - 1
                };
                chords.push([prev_v, v]);
                let (p, q) = (vertices[prev_v], vertices[v]);
                area += 0.5 * ((p.x - pa.x) * (q.y - pa.y) - (p.y - pa.y) * (q.x - pa.x));
                prev_v = v;
            }
        }
        if sectors.iter().all(|s| s.2) {
            // A closed shield: its inside is a hole of X'.
            let (t0, d, _) = sectors[0];
            holes.push(on_circle(t0 + d / 2.0).sub(pa).scale(0.5).add(pa));
        }
        let spokes = segs
            .iter()
            .enumerate()
            .map(|(j, &(_, s))| (first + j, im.segments[s].input))
            .collect();
        corners.push(PlannedCorner {
            apex: a,
            chords,
            spokes,
            area,
        });
    }
    let cut_of = |a: usize, s: usize| {
        cut.iter()
            .find(|c| c.0 == a && c.1 == s)
            .map(|c| c.2)
            .unwrap_or(a)
    };
    let mut segments = Vec::new();
    let mut segment_input = Vec::new();
    for (i, s) in im.segments.iter().enumerate() {
        segments.push([cut_of(s.a as usize, i), cut_of(s.b as usize, i)]);
        segment_input.push(s.input);
    }
    for c in &corners {
        for ch in &c.chords {
            segments.push(*ch);
            segment_input.push(NONE);
        }
    }
    LopPlan {
        pslg: Pslg {
            vertices,
            segments,
            holes,
            regions: input.regions.clone(),
            ..Pslg::default()
        },
        segment_input,
        corners,
    }
}

/// Does the direction at angle `t` from vertex `a` point into the domain (into one of the
/// triangles at `a`)?
fn interior_direction(im: &InitialMesh, a: VertexId, t: f64) -> bool {
    let m = &im.mesh;
    let d = Point::new(t.cos(), t.sin());
    let cross = |u: Point, v: Point| u.x * v.y - u.y * v.x;
    let pa = m.pt(a);
    let mut inside = false;
    let mut check = |h: u32| {
        let u = m.pt(m.dest(h)).sub(pa);
        let v = m.pt(m.org(prev(h))).sub(pa);
        if cross(u, d) > 0.0 && cross(d, v) > 0.0 {
            inside = true;
            return false;
        }
        true
    };
    if m.pinched.get(a as usize).copied().unwrap_or(false) {
        for t in m.triangles() {
            for k in 0..3 {
                if m.org(3 * t + k) == a && !check(3 * t + k) {
                    return true;
                }
            }
        }
        return inside;
    }
    m.for_each_out_edge(a, check);
    inside
}
