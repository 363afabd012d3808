//! One call from a PSLG's arrays to a mesh's arrays, with Triangle's switches: what the CLI,
//! the npm package (`refinery-mesh`, through `crates/engine-wasm`) and the Python wheel
//! (`refinery_mesh`, `crates/python`) share, so that the same switches give the same mesh on
//! every surface.
//!
//! [`Switches`] reads Triangle's letters (`"pq30a0.01"`); [`Switches::params`] turns them
//! into [`Params`] on top of a base, [`Params::best`] for a mesher (Triangle's letters choose
//! *what* to mesh, never *how*: the engine's best is how). [`triangulate`] runs it on an
//! [`Input`] and returns an [`Output`]: vertices with markers and interpolated attributes,
//! triangles (six nodes each with `o2`), their attributes, subsegments with markers, and as
//! asked the edges, the neighbours and the Voronoi dual.
//!
//! ```
//! use refinery_engine::api::{triangulate, Input, Switches};
//! use refinery_engine::{Params, Point, Pslg};
//!
//! // The unit square with a square hole, meshed with no angle under 30°.
//! let mut pslg = Pslg::polygon(&[
//!     Point::new(0.0, 0.0),
//!     Point::new(1.0, 0.0),
//!     Point::new(1.0, 1.0),
//!     Point::new(0.0, 1.0),
//! ]);
//! pslg.add_polygon(&[
//!     Point::new(0.4, 0.4),
//!     Point::new(0.6, 0.4),
//!     Point::new(0.6, 0.6),
//!     Point::new(0.4, 0.6),
//! ]);
//! pslg.holes.push(Point::new(0.5, 0.5));
//! let sw = Switches::parse("pq30").unwrap();
//! let out = triangulate(&Input::of(pslg), &sw, sw.params(Params::best(), false), None).unwrap();
//! assert!(out.summary.min_angle >= 30.0);
//! assert!(out.mesh.triangles.len() > 8);
//! ```

use crate::field::SizeFn;
use crate::poly::{add_midside_nodes, output_mesh, voronoi, OutputMesh, OutputParts, Voronoi};
use crate::refine::PriorMesh;
use crate::{Params, Point, Pslg, Refiner, Summary};

/// Triangle's switches, as its command line and its library (`triangulate("pq30", ...)`) read
/// them. Letters Triangle has that refinery does not implement are errors naming them.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Switches {
    /// `p`: mesh a PSLG (its segments, holes and regions); without it, only the vertices.
    pub poly: bool,
    /// `q[angle]`: the minimum angle (20° when the letter has no number).
    pub quality: Option<f64>,
    /// `a[area]`: `Some(Some(a))` a global bound, `Some(None)` regional bounds only.
    pub area: Option<Option<f64>>,
    /// `a` without a number: regional bounds (and with `r` each triangle's own).
    pub area_var: bool,
    /// `S[n]`: at most this many Steiner vertices.
    pub steiner: Option<usize>,
    /// `c`: mesh the convex hull.
    pub convex_hull: bool,
    /// `z`: number from zero.
    pub zero: bool,
    /// `A`: regional attributes on the triangles.
    pub attributes: bool,
    /// `C`: check the mesh's consistency.
    pub check: bool,
    pub verbose: bool,
    pub quiet: bool,
    /// `e`: the edges.
    pub edges: bool,
    /// `n`: the neighbours.
    pub neighbors: bool,
    /// `P`: no output `.poly`.
    pub no_poly: bool,
    /// `D`: conforming Delaunay.
    pub conforming: bool,
    /// `j`: leave out vertices that are not in the mesh.
    pub jettison: bool,
    /// `o2`: second-order triangles.
    pub second_order: bool,
    /// `v`: the Voronoi dual.
    pub voronoi: bool,
    /// `r`: refine a previous mesh.
    pub refine: bool,
    /// How many `Y`: 1 no Steiner vertex on the boundary, 2 none on any segment.
    pub no_bisect: u8,
}

/// Reads a number at the start of `s` (digits, '.', and an exponent when one follows: Triangle
/// reads only digits and '.', so `-a1.5e-05` would be `-a1.5 -e`; we accept the exponent when
/// it is followed by digits). Returns the number and the bytes used.
fn take_number(s: &str) -> (Option<f64>, usize) {
    let b = s.as_bytes();
    let mut i = 0;
    while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.') {
        i += 1;
    }
    if i > 0 && i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        let mut j = i + 1;
        if j < b.len() && (b[j] == b'-' || b[j] == b'+') {
            j += 1;
        }
        if j < b.len() && b[j].is_ascii_digit() {
            while j < b.len() && b[j].is_ascii_digit() {
                j += 1;
            }
            i = j;
        }
    }
    if i == 0 {
        (None, 0)
    } else {
        (s[..i].parse().ok(), i)
    }
}

impl Switches {
    /// The switches of one string of letters (a leading `-` allowed).
    pub fn parse(letters: &str) -> Result<Switches, String> {
        let mut s = Switches::default();
        s.add(letters)?;
        Ok(s)
    }

    /// Adds the letters of `letters` (a leading `-` allowed; spaces between groups too).
    pub fn add(&mut self, letters: &str) -> Result<(), String> {
        let mut rest = letters.trim_start_matches('-');
        while let Some(c) = rest.chars().next() {
            rest = &rest[c.len_utf8()..];
            match c {
                'p' => self.poly = true,
                'q' => {
                    let (n, used) = take_number(rest);
                    rest = &rest[used..];
                    self.quality = Some(n.unwrap_or(20.0));
                }
                'a' => {
                    let (n, used) = take_number(rest);
                    rest = &rest[used..];
                    if n.is_some() {
                        self.area = Some(n);
                    } else {
                        self.area_var = true;
                        self.area = Some(self.area.flatten());
                    }
                }
                'S' => {
                    let (n, used) = take_number(rest);
                    rest = &rest[used..];
                    self.steiner = Some(n.map_or(0, |x| x as usize));
                }
                'c' => self.convex_hull = true,
                'z' => self.zero = true,
                'A' => self.attributes = true,
                'C' => self.check = true,
                'V' => self.verbose = true,
                'Q' => self.quiet = true,
                'e' => self.edges = true,
                'n' => self.neighbors = true,
                'P' => self.no_poly = true,
                'D' => self.conforming = true,
                'j' => self.jettison = true,
                'o' if rest.starts_with('2') => {
                    rest = &rest[1..];
                    self.second_order = true;
                }
                'v' => self.voronoi = true,
                'r' => self.refine = true,
                'Y' => self.no_bisect = (self.no_bisect + 1).min(2),
                ' ' | '-' => {}
                'o' | 'i' | 'F' | 'l' | 's' | 'u' | 'X' | 'O' | 'L' | 'I' | 'g' | 'B' | 'E'
                | 'N' | 'T' => {
                    return Err(format!(
                        "Triangle's switch -{c} is not implemented by refinery (it has p r q a \
                         A c D j e v n o2 Y S z C Q V P)"
                    ))
                }
                _ => return Err(format!("unknown switch -{c}")),
            }
        }
        if self.conforming && self.no_bisect > 0 {
            return Err(
                "-D (conforming Delaunay) may need vertices on segments: it cannot be combined \
                 with -Y"
                    .into(),
            );
        }
        if self.refine && self.convex_hull {
            return Err(
                "-r refines the mesh's own triangles: -c (the convex hull) does not apply".into(),
            );
        }
        Ok(())
    }

    /// The parameters these switches ask for, on top of `base` (the engine's best,
    /// [`Params::best`], for a mesher): the angle (`q`; none without it), the area, the
    /// Steiner budget (5,000,000 unless `S`), the convex hull (`c`, or when there are no
    /// segments: `no_segments`), conforming Delaunay (`D`) and `Y`.
    pub fn params(&self, base: Params, no_segments: bool) -> Params {
        let mut p = base;
        p.min_angle = self.quality.unwrap_or(0.0);
        p.max_area = self.area.flatten();
        p.max_steiner = Some(self.steiner.unwrap_or(5_000_000));
        p.convex_hull = self.convex_hull || no_segments;
        if self.conforming {
            // -D: a conforming Delaunay triangulation. No vertex ends strictly inside a
            // subsegment's diametral circle (Ruppert's rule, §3.1, without the circle itself,
            // as Triangle's -D), so the CDT is Delaunay; the Terminator's declines would leave
            // some encroached, shells end the cascades at small angles (§6.2).
            p.encroachment = crate::Encroachment::OpenCircle;
            p.terminator = None;
            p.shells = true;
        }
        p.no_steiner = match self.no_bisect {
            0 => crate::SteinerBan::Off,
            1 => crate::SteinerBan::Boundary,
            _ => crate::SteinerBan::Segments,
        };
        p
    }

    /// Triangle's rule for regional area bounds: they apply only with `a` alone (its
    /// `vararea`); `a0.1` is the global bound only. Clears them from `pslg` otherwise.
    pub fn apply_region_areas(&self, pslg: &mut Pslg) {
        if !self.area_var {
            for r in &mut pslg.regions {
                r.max_area = None;
            }
        }
    }

    /// The optional parts of the output these switches ask for.
    pub fn parts(&self) -> OutputParts {
        OutputParts {
            edges: self.edges,
            neighbors: self.neighbors,
            jettison: self.jettison,
        }
    }
}

/// What [`triangulate`] meshes: a PSLG, and for `r` a previous mesh's triangles.
#[derive(Clone, Debug, Default)]
pub struct Input {
    pub pslg: Pslg,
    /// `n_vertex_attributes` numbers per vertex, row by row (Triangle's point attributes):
    /// interpolated linearly to the vertices refinement adds.
    pub vertex_attributes: Vec<f64>,
    pub n_vertex_attributes: usize,
    /// With `r`: the previous mesh's triangles (indices into the vertices).
    pub triangles: Vec<[usize; 3]>,
    /// With `r`: one attribute per triangle (empty: none), carried to the triangles inside.
    pub triangle_attributes: Vec<f64>,
    /// With `r` and `a` alone: each triangle's area bound (≤ 0: none).
    pub triangle_max_area: Vec<f64>,
}

impl Input {
    /// A PSLG alone.
    pub fn of(pslg: Pslg) -> Input {
        Input {
            pslg,
            ..Default::default()
        }
    }
}

/// Regions from rows of `x, y, attribute, maximum area` (Triangle's region list, where a
/// maximum area of zero or less is no bound); a last row short of four numbers is left out.
pub fn regions_of(rows: &[f64]) -> Vec<crate::Region> {
    rows.chunks_exact(4)
        .map(|c| crate::Region {
            at: Point::new(c[0], c[1]),
            attribute: c[2],
            max_area: (c[3] > 0.0).then_some(c[3]),
        })
        .collect()
}

/// What [`triangulate`] returns.
#[derive(Clone, Debug)]
pub struct Output {
    /// Vertices (input ones first, as Triangle numbers them), markers, triangles (with
    /// `o2` their midside nodes in `mesh.midside`), attributes, subsegments, and as asked the
    /// edges and neighbours.
    pub mesh: OutputMesh,
    /// Each output vertex's attributes (`n_vertex_attributes` each, row by row).
    pub vertex_attributes: Vec<f64>,
    pub n_vertex_attributes: usize,
    /// The triangles carry attributes (`A` with regions, or `r` with attributes).
    pub has_triangle_attributes: bool,
    /// With `v`.
    pub voronoi: Option<Voronoi>,
    pub summary: Summary,
    /// Repairs of the input (merged duplicates, split crossings), as sentences.
    pub notes: Vec<String>,
}

/// An error of [`triangulate`]: what is wrong and, where one is to blame, which vertex,
/// segment, hole, region, triangle or parameter.
pub type ApiError = String;

/// Meshes `input` with `params` (from [`Switches::params`]) and the output parts of `sw`, and
/// an optional size field. Without `p`, only the vertices are triangulated (segments, holes
/// and regions are ignored, as by Triangle). [`Run`] is the same in steps.
pub fn triangulate(
    input: &Input,
    sw: &Switches,
    params: Params,
    size: Option<std::sync::Arc<SizeFn>>,
) -> Result<Output, ApiError> {
    Run::start(std::borrow::Cow::Borrowed(input), sw, params, size)?.finish()
}

/// [`triangulate`] a number of refinement steps at a time (for a worker that reports progress
/// between them).
pub struct Run<'a> {
    input: std::borrow::Cow<'a, Input>,
    sw: Switches,
    pslg: Pslg,
    refiner: Refiner,
    prior: Option<PriorMesh>,
    summary: Option<Summary>,
}

impl<'a> Run<'a> {
    /// The initial triangulation of `input` (borrowed, or owned by the run), ready to refine.
    pub fn start(
        input: std::borrow::Cow<'a, Input>,
        sw: &Switches,
        params: Params,
        size: Option<std::sync::Arc<SizeFn>>,
    ) -> Result<Run<'a>, ApiError> {
        let k = input.n_vertex_attributes;
        let n = input.pslg.vertices.len();
        if input.vertex_attributes.len() != n * k {
            return Err(format!(
                "vertex attributes: {} numbers for {n} vertices of {k} attributes each",
                input.vertex_attributes.len()
            ));
        }
        let mut pslg = input.pslg.clone();
        if !sw.poly {
            pslg.segments.clear();
            pslg.segment_markers.clear();
            pslg.holes.clear();
            pslg.regions.clear();
        }
        sw.apply_region_areas(&mut pslg);
        let (mut refiner, prior) = if sw.refine {
            if input.triangles.is_empty() {
                return Err("-r refines a previous mesh: give its triangles".into());
            }
            let count = |what: &str, len: usize| {
                if len != 0 && len != input.triangles.len() {
                    Err(format!(
                        "{what}: {len} for {} triangles (one each)",
                        input.triangles.len()
                    ))
                } else {
                    Ok(())
                }
            };
            count("triangle attributes", input.triangle_attributes.len())?;
            count("triangle_max_area", input.triangle_max_area.len())?;
            let prior = PriorMesh {
                pslg: pslg.clone(),
                triangles: input.triangles.clone(),
                max_area: if sw.area_var {
                    input.triangle_max_area.clone()
                } else {
                    Vec::new()
                },
            };
            let r = Refiner::from_prior(&prior, params).map_err(|e| e.to_string())?;
            (r, Some(prior))
        } else {
            (
                Refiner::new(&pslg, params).map_err(|e| e.to_string())?,
                None,
            )
        };
        if let Some(f) = size {
            let floor = refiner.params().size_floor;
            refiner.set_size_field(f, floor);
        }
        reserve(&mut refiner);
        Ok(Run {
            input,
            sw: sw.clone(),
            pslg,
            refiner,
            prior,
            summary: None,
        })
    }

    /// Up to `steps` refinement steps; the summary once the refinement has finished.
    pub fn advance(&mut self, steps: usize) -> Option<&Summary> {
        if self.summary.is_none() {
            if steps == usize::MAX {
                self.summary = Some(self.refiner.run());
            } else {
                for _ in 0..steps {
                    if let crate::Event::Finished(s) = self.refiner.step() {
                        self.summary = Some(s);
                        break;
                    }
                }
            }
        }
        self.summary.as_ref()
    }

    /// The mesh as it is now.
    pub fn refiner(&self) -> &Refiner {
        &self.refiner
    }

    /// The output (refining to the end first if [`Run::advance`] has not).
    pub fn finish(mut self) -> Result<Output, ApiError> {
        let summary = loop {
            if let Some(s) = self.advance(usize::MAX) {
                break s.clone();
            }
        };
        let (sw, input, refiner) = (&self.sw, &*self.input, &self.refiner);
        if sw.check {
            refiner
                .check()
                .map_err(|e| format!("the mesh failed its check: {e}"))?;
        }
        let mut out = output_mesh(refiner, &self.pslg, sw.parts());
        let mut has_attributes = sw.attributes && !self.pslg.regions.is_empty();
        if let Some(prior) = &self.prior {
            if !input.triangle_attributes.is_empty() {
                carry_attributes(prior, &input.triangle_attributes, &mut out);
                has_attributes = true;
            }
        }
        if sw.second_order {
            add_midside_nodes(&mut out);
        }
        let k = input.n_vertex_attributes;
        let vertex_attributes = if k > 0 {
            interpolate(
                &input.pslg.vertices,
                &input.vertex_attributes,
                k,
                &out.points,
            )?
        } else {
            Vec::new()
        };
        let notes = refiner.notes().iter().map(|n| n.to_string()).collect();
        let vor = sw.voronoi.then(|| voronoi(&out));
        Ok(Output {
            mesh: out,
            vertex_attributes,
            n_vertex_attributes: k,
            has_triangle_attributes: has_attributes,
            voronoi: vor,
            summary,
            notes,
        })
    }
}

/// Room for the final mesh: about one vertex per area bound of the domain with an area bound,
/// else the input's vertices 2.5 times over (measured: 2.4 on a 10,000-vertex polygon with 20
/// holes at q25), within the Steiner budget. A low estimate only means growth as before.
pub fn reserve(r: &mut Refiner) {
    let input_vertices = r.mesh().num_vertices();
    let budget = r.params().max_steiner.unwrap_or(0);
    let estimate = r
        .estimated_vertices()
        .unwrap_or(0)
        .max((input_vertices * 5 / 2).min(input_vertices + budget));
    r.reserve(estimate);
}

/// `-r` with attributes: each new triangle carries the attribute of the old triangle that
/// holds its centroid (Triangle carries the attributes through refinement).
pub fn carry_attributes(prior: &PriorMesh, attributes: &[f64], out: &mut OutputMesh) {
    let field = prior.field();
    for (t, a) in out.triangles.iter().zip(out.attributes.iter_mut()) {
        let [p, q, w] = t.map(|v| out.points[v]);
        let c = Point::new((p.x + q.x + w.x) / 3.0, (p.y + q.y + w.y) / 3.0);
        *a = field.triangle_at(c).map_or(0.0, |i| attributes[i]);
    }
}

/// The attributes at `points`, interpolated linearly over the Delaunay triangulation of the
/// input's vertices (an input vertex keeps its own; a point on a segment gets the linear
/// blend of the segment's ends, as the triangle holding it has that edge or its value there).
fn interpolate(
    verts: &[Point],
    attrs: &[f64],
    k: usize,
    points: &[Point],
) -> Result<Vec<f64>, ApiError> {
    use crate::build::{build, BuildOptions};
    let bare = Pslg {
        vertices: verts.to_vec(),
        ..Default::default()
    };
    let opts = BuildOptions {
        convex_hull: true,
        ..Default::default()
    };
    let im = build(&bare, &opts).map_err(|e| format!("vertex attributes: {e}"))?;
    let m = &im.mesh;
    let mut exact: std::collections::HashMap<(u64, u64), usize> = Default::default();
    for (i, p) in verts.iter().enumerate() {
        exact
            .entry(((p.x + 0.0).to_bits(), (p.y + 0.0).to_bits()))
            .or_insert(i);
    }
    let mut out = Vec::with_capacity(points.len() * k);
    let mut hint = m.triangles().next();
    for &p in points {
        if let Some(&i) = exact.get(&((p.x + 0.0).to_bits(), (p.y + 0.0).to_bits())) {
            out.extend_from_slice(&attrs[i * k..(i + 1) * k]);
            continue;
        }
        let t = hint
            .and_then(|h| m.locate(h, p))
            .or_else(|| m.locate_point(p));
        let Some(t) = t else {
            // Beyond the hull (cannot happen for a point of the mesh): the nearest vertex.
            let i = (0..verts.len())
                .min_by(|&a, &b| verts[a].dist2(p).total_cmp(&verts[b].dist2(p)))
                .unwrap_or(0);
            out.extend_from_slice(&attrs[i * k..(i + 1) * k]);
            continue;
        };
        hint = Some(t);
        let [va, vb, vc] = m.tri[t];
        let [a, b, c] = m.tri_points(t);
        let area = crate::geometry::orient2d(a, b, c);
        let w = [
            crate::geometry::orient2d(p, b, c) / area,
            crate::geometry::orient2d(a, p, c) / area,
            crate::geometry::orient2d(a, b, p) / area,
        ];
        let src = [va, vb, vc].map(|v| im.vertex_input[v.index()] as usize);
        for j in 0..k {
            out.push((0..3).map(|q| w[q] * attrs[src[q] * k + j]).sum());
        }
    }
    Ok(out)
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn switches_parse_like_triangle() {
        let s = Switches::parse("-pq30a0.01Q").expect("valid");
        assert!(s.poly && s.quiet);
        assert_eq!(s.quality, Some(30.0));
        assert_eq!(s.area, Some(Some(0.01)));
        let s = Switches::parse("pa1.5e-05q").expect("valid");
        assert_eq!(s.area, Some(Some(1.5e-5)));
        assert_eq!(s.quality, Some(20.0));
        // 'e' followed by a non-digit is Triangle's -e switch.
        let s = Switches::parse("pq25e").expect("valid");
        assert_eq!(s.quality, Some(25.0));
        assert!(s.edges);
        assert!(Switches::parse("pk").is_err());
        let e = Switches::parse("pqF").expect_err("not implemented");
        assert!(e.contains("-F") && e.contains("not implemented"), "{e}");
    }

    #[test]
    fn attributes_interpolate_linearly_to_added_vertices() {
        // f(x, y) = 2x + 3y + 1 on the square's corners: linear, so every added vertex gets
        // its exact value.
        let pslg = Pslg::polygon(&[
            Point::new(0.0, 0.0),
            Point::new(2.0, 0.0),
            Point::new(2.0, 1.0),
            Point::new(0.0, 1.0),
        ]);
        let f = |p: &Point| 2.0 * p.x + 3.0 * p.y + 1.0;
        let input = Input {
            vertex_attributes: pslg.vertices.iter().map(f).collect(),
            n_vertex_attributes: 1,
            pslg,
            ..Default::default()
        };
        let sw = Switches::parse("pq30a0.01").expect("valid");
        let out = triangulate(&input, &sw, sw.params(Params::best(), false), None).expect("mesh");
        assert!(out.mesh.points.len() > 50);
        for (p, a) in out.mesh.points.iter().zip(&out.vertex_attributes) {
            assert!((a - f(p)).abs() < 1e-12, "{p:?}: {a} vs {}", f(p));
        }
    }
}
