//! `refinery`: a command-line mesher invoked the way Triangle is.
//!
//! ```text
//! refinery -pq30a0.01 [--lens] [--queue=fifo|heap|buckets] FILE.poly
//! ```
//! reads `FILE.poly` (or `FILE.node`) and writes `FILE.1.node` and `FILE.1.ele`. A trailing
//! iteration number is honoured as Triangle does: `box.1.poly` gives `box.2.*`.

use refinery_engine::api::Switches;
use refinery_engine::poly::{
    add_midside_nodes, output_mesh, parse_area, parse_ele, parse_node, parse_poly, write_edge,
    write_ele_to, write_neigh, write_node_to, write_output_poly_to, write_svg, write_voronoi,
    OutputMesh, OutputParts, PolyFile,
};
use refinery_engine::{Encroachment, Params, PriorMesh, QueueOrder, Refiner, TerminatorOptions};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

const USAGE: &str =
    "usage: refinery -[pq[angle]a[area]crYQCVzS[n]eAnPDjo2v] [algorithm switches] FILE[.poly|.node]

  -p           read a PSLG (.poly): segments, holes, regions
  -q[angle]    quality mesh with no angle below [angle] degrees (default 20)
  -a[area]     maximum triangle area (regional bounds from the .poly apply with -a alone)
  -c           mesh the convex hull (its edges become segments)
  -S[n]        at most n Steiner vertices (default 5000000)
  -z           number the output from zero (an input numbered from zero is anyway, as in Triangle)
  -A           write regional attributes into the .ele file
  -e           also write the edges (.edge)
  -n           also write the neighbours of each triangle (.neigh)
  -P           do not write the output .poly (written by default with -p)
  -C           check the final mesh (conformity, orientation, constrained Delaunay, area)
  -V           verbose: statistics
  -Q           quiet
  -D           conforming Delaunay: every triangle Delaunay, not only constrained Delaunay
               (diametral circles and concentric shells, no Terminator: no subsegment is left
               encroached)
  -j           jettison input vertices that are not in the mesh from the output .node
  -o2          second-order triangles: a node at the midpoint of every edge (appended to the
               .node); the .ele lists six nodes, the last three opposite the corners
  -v           also write the Voronoi diagram dual to the mesh (.v.node, .v.edge)
  -r           refine a previous mesh: read FILE.node and FILE.ele (with -p also FILE.poly;
               with -a alone also FILE.area, a maximum area per triangle), write FILE+1 (box.1
               gives box.2.*); the triangles are the domain, their boundary edges segments
  -Y           no Steiner vertices on the boundary (subsegments with the domain on one side);
               -YY none on any segment. Triangles whose split would need one stay as they are
Triangle's -o (but -o2) -i -F -l -s -u -X -O -L -I -g -B -E -N -T are not implemented:
each is an error.

Algorithm. By default the engine's best: the Terminator (section 6.3) with the conditions
of its pseudocode (Figs. A.1-A.2: A-E; F off, --terminator gives A-F) and lenses tied to
the angle bound (a vertex encroaches when it sees a subsegment at 180-2*angle degrees or more,
as Triangle does; the diametral lens of section 6.4 at 30), off-centers, Triangle's
shortest-edge-first queue, Triangle's rule for where shells apply (at an apex of 60
degrees or more only while one triangle spans the angle), Miller, Pav and Walkington's
rule as Triangle applies it, and with an area bound subsegments split to the length the
bounds need before the triangles are refined. The switches below change that;
--ruppert starts from plain Ruppert instead (diametral circles, circumcenters, Appendix A's
64 queues).
  --ruppert    plain Ruppert's algorithm (section 3) as the starting point
  --circles    diametral circles
  --lens       diametral lenses (section 6.4)
  --bound-lens lenses tied to the angle bound (the default)
  --chew       Chew's second algorithm: a subsegment is encroached only when a skinny
               triangle's circumcenter lies beyond it; free vertices in its diametral
               circle are deleted before it is split (section 4); never with the Terminator
  --shells     split subsegments at small input angles on concentric shells and leave
               triangles with small input angles alone (section 6.2)
  --terminator[=CONDS]
               the Terminator (section 6.3): concentric shells, and subsegment splits at
               small input angles declined unless one of the conditions CONDS holds
               (letters A-F; --terminator alone is ABCDEF, the default without it ABCDE;
               append +edge to compare with the shortest edge instead of the grandparent's
               insertion radius, section 6.5; =off for none)
  --no-terminator
               no Terminator, with concentric shells (section 6.2; it turns --shells on):
               every encroached subsegment is split, as Triangle does (a comparison mode;
               --terminator=off is no Terminator and no shells)
  --range-restricted
               keep subsegment lengths in legal ranges c*2^x (section 7.3)
  --interior-bound[=segfree|radius]
               a 30-degree bound away from segments (section 7.2): B=1 for triangles
               without segment vertices (segfree, default), or guarded splits (radius)
  --corner-lop lop off small input angles by shields of radius lfs/3 and fill them with
               fans afterwards (section 6.1; a comparison mode)
  --offcenter  insert off-centers (Ungor; as Triangle 1.6) instead of circumcenters when
               nearer to the shortest edge
  --mpw        Miller, Pav and Walkington's rule as Triangle applies it: a skinny triangle
               whose shortest edge has both ends on one shell around an apex is not split
               (the default; --no-mpw splits it)
  --paper-shells
               concentric shells at every apex, as section 6.2 states (the default uses
               them at a wide apex only while one triangle spans its angle, as Triangle does)
  --presplit   with an area bound, split every subsegment longer than an edge of a triangle
               meeting both bounds can be before refining the triangles (the default;
               --no-presplit leaves it to be encroached, as Triangle does)
  --no-coarsen once refinement is done, keep every vertex it added (the default removes each
               free vertex, and each on a segment with its two subsegments joined, whose
               deletion leaves only triangles within the bounds and no subsegment
               encroached; --coarsen turns it on with --ruppert)
  --no-wide-apices
               above the bound Table 1 proves (20.7 degrees with circles, 25.7 with lenses)
               the default declines no split, and spares no triangle by Miller, Pav and
               Walkington's rule, at an apex at least as wide as the bound; with this every
               apex is treated as Fig. A.2 says
  --queue=Q    order of bad triangles: shortest (Triangle's), buckets (Appendix A), heap,
               fifo
  --trace=FILE write every refinement event to FILE as JSON lines
  --svg[=FILE] draw the mesh as SVG (default FILE: the output name with .svg)

Geometry in and meshes out. FILE may also be a drawing: .svg, .dxf or .geojson (outputs
named as for a .poly: part.svg gives part.1.node, part.1.ele, part.1.poly).
  --tolerance=T
               flatten the curves of an SVG or DXF drawing to T times the drawing's
               diagonal (default 0.001); every vertex lies on its curve
  --holes=auto|given
               auto: find the holes from the segments by nesting (a face inside an even
               number of outlines is a hole), besides the hole points given; the default for
               drawings (with their fill rule); given: only the file's hole points (the
               default for .poly)
  --size=EXPR  a size field: the longest edge wanted at (x, y), e.g.
               \"0.02 + 0.1*hypot(x-1, y)\" (x, y, numbers, + - * / ^, pi, e, abs sqrt exp
               ln log log10 sin cos tan atan floor ceil hypot atan2 pow min max)
  --size-floor=L
               the size field is not followed below L (default a thousandth of the domain's
               diagonal), so refinement ends; the floor in effect is printed
  --msh[=4.1|2.2]
               also write gmsh's .msh (default 4.1): segment markers and region attributes
               as physical groups, 6-node triangles with -o2
  --vtu        also write VTK's .vtu: markers and attributes as cell data
";

#[derive(Debug, Default)]
struct Options {
    /// Triangle's one-letter switches (`-pq30a0.01`).
    sw: Switches,
    lens: bool,
    shells: bool,
    chew: bool,
    /// `--terminator[=…]` as given: `Some(None)` is `--terminator=off`.
    terminator: Option<Option<TerminatorOptions>>,
    range_restricted: bool,
    interior: Option<refinery_engine::InteriorBound>,
    corner_lop: bool,
    offcenter: bool,
    mpw: bool,
    no_mpw: bool,
    no_terminator: bool,
    paper_shells: bool,
    presplit: bool,
    no_presplit: bool,
    coarsen: bool,
    no_coarsen: bool,
    /// `--no-wide-apices`: the Terminator declines at every cluster, as Fig. A.2 says.
    no_wide_apices: bool,
    /// Start from plain Ruppert (circles, circumcenters, Appendix A's queue) instead of the
    /// engine's best.
    ruppert: bool,
    circles: bool,
    bound_lens: bool,
    queue: Option<QueueOrder>,
    trace: Option<String>,
    svg: Option<Option<String>>,
    /// `--holes=auto` (found by nesting or the drawing's fill rule) or `--holes=given`.
    holes: Option<bool>,
    /// `--msh[=4.1|2.2]`: also write gmsh's `.msh`.
    msh: Option<refinery_formats::msh::Version>,
    /// `--vtu`: also write VTK's `.vtu`.
    vtu: bool,
    /// `--size=EXPR` and `--size-floor=L`: a size field.
    size: Option<String>,
    size_floor: Option<f64>,
    /// `--tolerance=T`: curve flattening for SVG and DXF, relative to the drawing's size.
    tolerance: Option<f64>,
    file: Option<String>,
}

fn parse_args(args: &[String]) -> Result<Options, String> {
    let mut o = Options::default();
    for a in args {
        if let Some(long) = a.strip_prefix("--") {
            match long.split_once('=') {
                None if long == "lens" => o.lens = true,
                None if long == "circles" => o.circles = true,
                None if long == "bound-lens" => o.bound_lens = true,
                None if long == "ruppert" => o.ruppert = true,
                None if long == "mpw" => o.mpw = true,
                None if long == "no-mpw" => o.no_mpw = true,
                None if long == "paper-shells" => o.paper_shells = true,
                None if long == "presplit" => o.presplit = true,
                None if long == "no-presplit" => o.no_presplit = true,
                None if long == "coarsen" => o.coarsen = true,
                None if long == "no-coarsen" => o.no_coarsen = true,
                None if long == "no-wide-apices" => o.no_wide_apices = true,
                None if long == "shells" => o.shells = true,
                None if long == "chew" => o.chew = true,
                None if long == "terminator" => o.terminator = Some(Some(Default::default())),
                None if long == "no-terminator" => o.no_terminator = true,
                Some(("terminator", c)) => {
                    // The parameters' one vocabulary: `off` (no Terminator), `on`, letters.
                    let t = TerminatorOptions::parse_setting(c);
                    o.terminator = Some(t.map_err(|e| format!("--terminator: {e}"))?)
                }
                None if long == "range-restricted" => o.range_restricted = true,
                None if long == "interior-bound" => {
                    o.interior = Some(refinery_engine::InteriorBound::SegmentFree)
                }
                Some(("interior-bound", k)) => {
                    // 1 and 2 name the strategies in §7.2's order.
                    let k = match k {
                        "1" => "segfree",
                        "2" => "radius",
                        k => k,
                    };
                    o.interior = Some(k.parse().map_err(|e| format!("--interior-bound: {e}"))?)
                }
                None if long == "corner-lop" => o.corner_lop = true,
                None if long == "offcenter" => o.offcenter = true,
                None if long == "help" => return Err(String::new()),
                Some(("trace", f)) => o.trace = Some(f.to_string()),
                None if long == "svg" => o.svg = Some(None),
                Some(("svg", f)) => o.svg = Some(Some(f.to_string())),
                Some(("queue", q)) => {
                    o.queue = Some(q.parse().map_err(|e| format!("--queue: {e}"))?)
                }
                Some(("holes", h)) => {
                    o.holes = Some(match h {
                        "auto" => true,
                        "given" => false,
                        _ => {
                            return Err(format!(
                                "--holes={h}: auto (found from the segments) or given (the hole points as written)"
                            ))
                        }
                    })
                }
                None if long == "msh" => o.msh = Some(refinery_formats::msh::Version::V41),
                Some(("msh", v)) => {
                    o.msh = Some(refinery_formats::msh::Version::parse(v).map_err(|e| format!("--msh: {e}"))?)
                }
                None if long == "vtu" => o.vtu = true,
                Some(("size", e)) => {
                    refinery_engine::field::SizeExpr::parse(e).map_err(|e| format!("--{e}"))?;
                    o.size = Some(e.to_string());
                }
                Some(("size-floor", f)) => {
                    o.size_floor = Some(
                        refinery_engine::refine::params::number("--size-floor", f, 0.0, f64::MAX)
                            .and_then(|x| if x > 0.0 { Ok(x) } else { Err("--size-floor must be positive".into()) })?,
                    )
                }
                Some(("tolerance", t)) => {
                    o.tolerance = Some(refinery_engine::refine::params::number("--tolerance", t, 1e-9, 0.49)?)
                }
                _ => return Err(format!("unknown option --{long}")),
            }
        } else if let Some(sw) = a.strip_prefix('-') {
            o.sw.add(sw)?;
        } else if o.file.is_none() {
            o.file = Some(a.clone());
        } else {
            return Err(format!("more than one input file ('{a}')"));
        }
    }
    if [o.lens, o.chew, o.circles, o.bound_lens]
        .iter()
        .filter(|&&x| x)
        .count()
        > 1
    {
        return Err(
            "--circles, --lens, --bound-lens and --chew are encroachment rules: choose one".into(),
        );
    }
    for (yes, no, a, b) in [
        (
            o.terminator.is_some(),
            o.no_terminator,
            "--terminator",
            "--no-terminator",
        ),
        (o.mpw, o.no_mpw, "--mpw", "--no-mpw"),
        (o.presplit, o.no_presplit, "--presplit", "--no-presplit"),
        (o.coarsen, o.no_coarsen, "--coarsen", "--no-coarsen"),
    ] {
        if yes && no {
            return Err(format!("{a} and {b} contradict each other: choose one"));
        }
    }
    if o.sw.conforming
        && (o.lens || o.chew || o.bound_lens || matches!(o.terminator, Some(Some(_))))
    {
        return Err(
            "-D (conforming Delaunay) uses diametral circles and no Terminator: drop \
                    --lens, --bound-lens, --chew and --terminator"
                .into(),
        );
    }
    Ok(o)
}

/// From this many triangles the `.node` and the `.ele` are written on two threads.
const PARALLEL_OUTPUT: usize = 20_000;

/// The parameters of a run: the engine's best (or plain Ruppert with `--ruppert`), then each
/// algorithm switch on top.
fn params_of(o: &Options, no_segments: bool) -> Params {
    // Without segments there is no boundary: mesh the hull as Triangle does for .node.
    let base = if o.ruppert {
        Params::default()
    } else {
        Params::best()
    };
    let mut p = o.sw.params(base, no_segments);
    if o.circles {
        p.encroachment = Encroachment::DiametralCircle;
    }
    if o.lens {
        p.encroachment = Encroachment::DiametralLens;
    }
    if o.bound_lens {
        p.encroachment = Encroachment::BoundLens;
    }
    if o.chew {
        // Not with the Terminator (§6.4, Fig. 31).
        p.encroachment = Encroachment::Chew;
        p.terminator = None;
    }
    if let Some(t) = o.terminator {
        p.terminator = t;
    }
    if o.no_terminator {
        p.terminator = None;
        p.shells = true;
    }
    p.shells |= o.shells;
    p.range_restricted |= o.range_restricted;
    if o.interior.is_some() {
        p.interior = o.interior;
    }
    p.corner_lop |= o.corner_lop;
    p.offcenter |= o.offcenter;
    p.mpw |= o.mpw;
    if o.no_mpw {
        p.mpw = false;
    }
    if o.paper_shells {
        p.local_shells = false;
    }
    p.presplit |= o.presplit;
    if o.no_presplit {
        p.presplit = false;
    }
    p.coarsen |= o.coarsen;
    if o.no_coarsen {
        p.coarsen = false;
    }
    if o.no_wide_apices {
        p.wide_apices = false;
    }
    if let Some(q) = o.queue {
        p.queue = q;
    }
    p.size.clone_from(&o.size);
    p.size_floor = o.size_floor;
    p
}

/// Splits `box.1.poly` into (`box`, 1): outputs are numbered one higher.
fn output_stem(input: &Path) -> PathBuf {
    let stem = input.with_extension("");
    let s = stem.to_string_lossy().to_string();
    if let Some((base, n)) = s.rsplit_once('.') {
        if let Ok(k) = n.parse::<u64>() {
            return PathBuf::from(format!("{base}.{}", k + 1));
        }
    }
    PathBuf::from(format!("{s}.1"))
}

fn read(path: &Path) -> Result<String, String> {
    std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))
}

fn run(o: &Options) -> Result<(), String> {
    let file = o.file.as_ref().ok_or("no input file")?;
    let mut path = PathBuf::from(file);
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
    let drawing = refinery_formats::Format::of_name(&path.to_string_lossy())
        .filter(|_| !o.sw.refine && ext != "poly" && ext != "node");
    if o.sw.refine && (ext == "ele" || ext == "area") {
        // `-r box.1.ele` names the mesh as well as `-r box.1`.
        path = path.with_extension(if o.sw.poly { "poly" } else { "node" });
    } else if drawing.is_none() && ext != "poly" && ext != "node" {
        path = PathBuf::from(format!(
            "{file}.{}",
            if o.sw.poly { "poly" } else { "node" }
        ));
    }
    let is_poly = drawing.is_some() || path.extension().and_then(|e| e.to_str()) == Some("poly");
    let t_start = std::time::Instant::now();
    let text = if drawing.is_some() {
        // A DXF may be in its code page (ANSI_1252): only text entities, not read, use it.
        let bytes = std::fs::read(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        String::from_utf8_lossy(&bytes).into_owned()
    } else {
        read(&path)?
    };
    let name = path.display().to_string();
    let mut names = refinery_formats::msh::Names::default();
    let parsed: PolyFile = if let Some(format) = drawing {
        // SVG, DXF, GeoJSON: a PSLG with its holes decided by the drawing's own rule.
        let opts = refinery_formats::ImportOptions {
            tolerance: o.tolerance.unwrap_or(1e-3),
            holes: o.holes != Some(false),
        };
        let imp =
            refinery_formats::import(&text, format, &opts).map_err(|e| format!("{name}: {e}"))?;
        if !o.sw.quiet {
            for n in &imp.notes {
                eprintln!("refinery: {name}: note: {n}");
            }
        }
        names.markers = imp.marker_names.clone();
        names.attributes = imp.region_names.clone();
        names.values = imp.region_values.clone();
        PolyFile::of_pslg(imp.pslg)
    } else if is_poly {
        let f = parse_poly(&text, None).map_err(|e| format!("{name}: {e}"))?;
        if f.needs_node_file {
            let node_path = path.with_extension("node");
            let node = read(&node_path)?;
            parse_poly(&text, Some(&node)).map_err(|e| format!("{name}: {e}"))?
        } else {
            f
        }
    } else {
        parse_node(&text).map_err(|e| format!("{name}: {e}"))?
    };
    if o.tolerance.is_some() && drawing.is_none() {
        return Err(
            "--tolerance flattens the curves of an SVG or DXF drawing; this input has none".into(),
        );
    }
    let mut pslg = parsed.pslg.clone();
    if !(o.sw.poly && is_poly) && drawing.is_none() {
        pslg.segments.clear();
        pslg.holes.clear();
        pslg.regions.clear();
    }
    if o.holes == Some(true) && drawing.is_none() {
        // Holes by nesting, added to those the file gives (written to the output .poly).
        let found =
            refinery_engine::faces::holes_by_nesting(&pslg).map_err(|e| format!("{name}: {e}"))?;
        pslg.holes.extend(found);
    }
    let params = params_of(o, pslg.segments.is_empty() && !o.sw.refine);
    o.sw.apply_region_areas(&mut pslg);
    // -r: the previous mesh's triangles (FILE.ele) and, with -a alone, its area bounds
    // (FILE.area), numbered as its .node.
    let prior = if o.sw.refine {
        let stem = path.with_extension("");
        let ele_path = PathBuf::from(format!("{}.ele", stem.display()));
        let ele_name = ele_path.display().to_string();
        let ele = parse_ele(&read(&ele_path)?, parsed.base, pslg.vertices.len())
            .map_err(|e| format!("{ele_name}: {e}"))?;
        if ele.n_attributes > 1 {
            return Err(format!(
                "{ele_name}: {} attributes per triangle; refinery carries one",
                ele.n_attributes
            ));
        }
        let max_area = if o.sw.area_var {
            let area_path = PathBuf::from(format!("{}.area", stem.display()));
            let area_name = area_path.display().to_string();
            parse_area(&read(&area_path)?, parsed.base, ele.triangles.len())
                .map_err(|e| format!("{area_name}: {e}"))?
        } else {
            Vec::new()
        };
        let lines = ele.lines.clone();
        let prior = PriorMesh {
            pslg: pslg.clone(),
            triangles: ele.triangles.clone(),
            max_area,
        };
        Some((prior, ele, ele_name, lines))
    } else {
        None
    };
    let t_read = t_start.elapsed();
    let built = match &prior {
        None => Refiner::new(&pslg, params),
        Some((prior, ..)) => Refiner::from_prior(prior, params),
    };
    let mut r = built.map_err(|e| {
        // Name the line of the culprit where the error names a vertex, a segment or (with
        // -r) a triangle of the .ele.
        use refinery_engine::InputError as E;
        let msg = e.to_string();
        let (file, line) = match &e {
            E::NonFiniteVertex { index, .. } => (&name, parsed.vertex_lines.get(*index)),
            E::SegmentVertexOutOfRange { index, .. } => (&name, parsed.segment_lines.get(*index)),
            E::TriangleVertexOutOfRange { index: t, .. }
            | E::DegenerateTriangle { index: t, .. }
            | E::NonManifoldEdge { triangle: t, .. } => match &prior {
                Some((_, _, ele_name, lines)) => (ele_name, lines.get(*t)),
                None => (&name, None),
            },
            _ => (&name, None),
        };
        match line {
            Some(l) => format!("{file}: line {l}: {msg}"),
            None => format!("{file}: {msg}"),
        }
    })?;
    if !o.sw.quiet {
        // A drawing's outlines cross and repeat often: its first notes, and how many more.
        let shown = if drawing.is_some() && !o.sw.verbose {
            8
        } else {
            usize::MAX
        };
        for n in r.notes().iter().take(shown) {
            eprintln!("refinery: {name}: note: {n}");
        }
        if r.notes().len() > shown {
            eprintln!(
                "refinery: {name}: note: and {} more repairs of the drawing's segments (-V lists them)",
                r.notes().len() - shown
            );
        }
    }
    refinery_engine::api::reserve(&mut r);
    let t_cdt = t_start.elapsed();
    let summary = match &o.trace {
        None => r.run(),
        Some(t) => {
            // The event trace as JSON lines, one event per line.
            let mut out = String::new();
            let s = loop {
                let ev = r.step();
                out.push_str(&serde_json::to_string(&ev).map_err(|e| e.to_string())?);
                out.push('\n');
                if let refinery_engine::Event::Finished(s) = ev {
                    break s;
                }
            };
            std::fs::write(t, out).map_err(|e| format!("{t}: {e}"))?;
            s
        }
    };
    let t_refine = t_start.elapsed();
    if o.sw.check {
        r.check()
            .map_err(|e| format!("{name}: the mesh failed its check: {e}"))?;
    }
    let mut out = output_mesh(
        &r,
        &pslg,
        OutputParts {
            edges: o.sw.edges,
            neighbors: o.sw.neighbors,
            jettison: o.sw.jettison,
        },
    );
    // -r: each new triangle carries the attribute of the old triangle that holds its
    // centroid (Triangle carries the .ele's attributes through refinement).
    let mut with_attributes = o.sw.attributes;
    if let Some((prior, ele, ..)) = &prior {
        if ele.n_attributes == 1 {
            refinery_engine::api::carry_attributes(prior, &ele.attributes, &mut out);
            with_attributes = true;
        }
    }
    if o.sw.second_order {
        add_midside_nodes(&mut out);
    }
    let base = if o.sw.zero { 0 } else { parsed.base };
    let stem = output_stem(&path);
    let mut written: Vec<String> = Vec::new();
    // The two large files are formatted and written at once, one per core, when they are
    // large: for a small mesh the thread costs more than it saves (a process of a few
    // milliseconds, as `bench/mesher.py`'s small inputs are, spent a fifth of it there).
    let file = |ext: &str| PathBuf::from(format!("{}.{ext}", stem.display()));
    let (node_path, ele_path) = (file("node"), file("ele"));
    let save = |path: &PathBuf, text: String| {
        std::fs::write(path, text).map_err(|e| format!("{}: {e}", path.display()))
    };
    // The .poly of the output (segments and holes), when written, goes with the .node.
    let poly_path =
        ((o.sw.poly || drawing.is_some()) && is_poly && !o.sw.no_poly).then(|| file("poly"));
    let node_and_poly = || {
        save_text(&node_path, |w| write_node_to(w, &out, base))?;
        match &poly_path {
            Some(p) => save_text(p, |w| write_output_poly_to(w, &out, &pslg, base)),
            None => Ok(()),
        }
    };
    let ele_only = || save_text(&ele_path, |w| write_ele_to(w, &out, base, with_attributes));
    let (node_done, ele_done) = if out.triangles.len() < PARALLEL_OUTPUT {
        (node_and_poly(), ele_only())
    } else {
        std::thread::scope(|sc| {
            let node = sc.spawn(node_and_poly);
            let ele = ele_only();
            (node.join().expect("writing the .node"), ele)
        })
    };
    node_done?;
    written.push(node_path.display().to_string());
    ele_done?;
    written.push(ele_path.display().to_string());
    if let Some(p) = &poly_path {
        written.push(p.display().to_string());
    }
    let mut write = |ext: &str, text: String| -> Result<(), String> {
        let path = file(ext);
        save(&path, text)?;
        written.push(path.display().to_string());
        Ok(())
    };
    if o.sw.edges {
        write("edge", write_edge(&out, base))?;
    }
    if o.sw.neighbors {
        write("neigh", write_neigh(&out, base))?;
    }
    if o.sw.voronoi {
        let (vnode, vedge) = write_voronoi(&out, base);
        write("v.node", vnode)?;
        write("v.edge", vedge)?;
    }
    if let Some(v) = o.msh {
        write("msh", refinery_formats::msh::write(&out, &names, v))?;
    }
    if o.vtu {
        write("vtu", refinery_formats::vtu::write(&out, &names))?;
    }
    if let Some(svg) = &o.svg {
        match svg {
            None => write("svg", write_svg(&out, 800.0))?,
            Some(f) => {
                std::fs::write(f, write_svg(&out, 800.0)).map_err(|e| format!("{f}: {e}"))?;
                written.push(f.clone());
            }
        }
    }
    if !o.sw.quiet {
        println!(
            "{name}: {} vertices, {} triangles; {}",
            out.points.len(),
            out.triangles.len(),
            summary.outcome()
        );
        if o.sw.verbose {
            println!(
                "  steps {}, Steiner vertices {}, rejected circumcenters {}, deleted {}, \
                 removed by coarsening {}, angles {:.3}..{:.3} degrees, bad triangles left {}",
                summary.steps,
                summary.steiner,
                summary.rejected,
                summary.deleted,
                summary.coarsened,
                summary.min_angle,
                summary.max_angle,
                summary.bad_remaining
            );
        }
        if o.sw.verbose {
            print!("{}", angle_histogram(&out));
            let ms = |d: std::time::Duration| d.as_secs_f64() * 1e3;
            println!(
                "  time: read {:.1} ms, initial CDT {:.1} ms, refinement {:.1} ms, check and output {:.1} ms",
                ms(t_read),
                ms(t_cdt - t_read),
                ms(t_refine - t_cdt),
                ms(t_start.elapsed() - t_refine)
            );
        }
        println!("  wrote {}", written.join(", "));
    }
    Ok(())
}

/// The angles of all triangles in 10° bins, as Triangle's `-V` prints them.
fn angle_histogram(m: &OutputMesh) -> String {
    let mut bins = [0usize; 18];
    for t in &m.triangles {
        let [a, b, c] = t.map(|i| m.points[i]);
        for x in refinery_engine::geometry::angles_deg(a, b, c) {
            bins[((x / 10.0) as usize).min(17)] += 1;
        }
    }
    let mut s = String::from("  Angle histogram:\n");
    for i in 0..9 {
        s.push_str(&format!(
            "    {:3} - {:3} degrees: {:9}    |  {:3} - {:3} degrees: {:9}\n",
            10 * i,
            10 * i + 10,
            bins[i],
            10 * i + 90,
            10 * i + 100,
            bins[i + 9]
        ));
    }
    s
}

/// A text file the output writers append to through a 64 KB buffer (their
/// [`std::fmt::Write`] sink): the file is never held whole in memory. (A `String` of the
/// output's size, in fresh pages, was a third of the page faults of a 10,000-vertex polygon
/// with 20 holes.)
struct TextFile {
    w: std::io::BufWriter<std::fs::File>,
    err: Option<std::io::Error>,
}

impl std::fmt::Write for TextFile {
    fn write_str(&mut self, s: &str) -> std::fmt::Result {
        use std::io::Write as _;
        if self.err.is_some() {
            return Err(std::fmt::Error);
        }
        self.w.write_all(s.as_bytes()).map_err(|e| {
            self.err = Some(e);
            std::fmt::Error
        })
    }
}

/// Writes the file at `path` by `write`; an error names the file.
fn save_text(path: &Path, write: impl FnOnce(&mut TextFile)) -> Result<(), String> {
    use std::io::Write as _;
    let named = |e: std::io::Error| format!("{}: {e}", path.display());
    let file = std::fs::File::create(path).map_err(named)?;
    let mut t = TextFile {
        w: std::io::BufWriter::with_capacity(1 << 16, file),
        err: None,
    };
    write(&mut t);
    if let Some(e) = t.err.take() {
        return Err(named(e));
    }
    t.w.flush().map_err(named)
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let o = match parse_args(&args) {
        Ok(o) => o,
        Err(e) => {
            if !e.is_empty() {
                eprintln!("refinery: {e}");
            }
            eprint!("{USAGE}");
            return ExitCode::from(2);
        }
    };
    if o.file.is_none() {
        eprint!("{USAGE}");
        return ExitCode::from(2);
    }
    match run(&o) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("refinery: {e}");
            ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn switches_parse_like_triangle() {
        let o = parse_args(&["-pq30a0.01Q".into(), "box.poly".into()]).expect("valid");
        assert!(o.sw.poly && o.sw.quiet);
        assert_eq!((o.sw.quality, o.sw.area), (Some(30.0), Some(Some(0.01))));
        assert!(parse_args(&["-pk".into()]).is_err());
    }

    #[test]
    fn iteration_numbers() {
        assert_eq!(output_stem(Path::new("box.poly")), PathBuf::from("box.1"));
        assert_eq!(
            output_stem(Path::new("dir/box.1.poly")),
            PathBuf::from("dir/box.2")
        );
    }
}
