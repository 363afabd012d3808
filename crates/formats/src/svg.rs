//! SVG in. usvg resolves what a drawing program writes — `<style>` sheets and `style`
//! attributes, units (`mm`, `in`, `%`), nested `transform`s, `use`, and the basic shapes
//! (`rect` with rounded corners, `circle`, `ellipse`, `line`, `polyline`, `polygon`) — into
//! paths of lines, quadratic and cubic Béziers (elliptical arcs become cubics), each with its
//! absolute transform and its fill. Here the paths are flattened (points on the curve) in the
//! drawing's own user units (the root `viewBox`'s, when it has one) with y pointing up, so the
//! mesh looks as the drawing does.
//!
//! Which faces are filled follows SVG's painting: a point is material if some filled path
//! covers it under that path's `fill-rule` (`nonzero`: winding number ≠ 0, `evenodd`: odd).
//! The domain is the union of the fills, and only its outline is kept: the edges between
//! overlapping paths and the outlines stroked over a fill are paint, not geometry (an icon's
//! highlight drawn half a pixel inside its shape would otherwise make a sliver that refines
//! without end). A drawing with no filled path at all (outlines only, `fill: none`) is read
//! by nesting instead: closed outlines bound material, outlines inside them holes, and so on,
//! and every outline is a segment. Text is not read (convert it to
//! paths); clip paths and masks are not applied.

use crate::{
    decide_faces, diagonal, flatten, winding, Builder, ImportError, ImportOptions, Imported,
};
use refinery_engine::Point;

struct Shape {
    /// Closed rings (subpaths) of a filled path, or the subpaths of an outline.
    subpaths: Vec<(Vec<Point>, bool)>,
    filled: Option<usvg::FillRule>,
}

pub fn import(text: &str, opts: &ImportOptions) -> Result<Imported, ImportError> {
    let tree = usvg::Tree::from_str(text, &usvg::Options::default(), &usvg::Resolvers::default())
        .map_err(|e| ImportError(format!("svg: {e}")))?;
    let mut out = Imported::default();
    let back = user_units(text, tree.size(), &mut out);
    let mut raw: Vec<(Vec<PathSeg>, Option<usvg::FillRule>, String)> = Vec::new();
    collect(tree.root(), &back, &mut raw);
    if tree.has_text_nodes() {
        out.notes
            .push("text is not read: convert it to paths in the drawing program".into());
    }
    // The tolerance is relative to the drawing's size (its control points' box: curves lie
    // inside it, so it bounds the flattened drawing's box).
    let diag = diagonal(
        raw.iter()
            .flat_map(|(segs, _, _)| segs.iter().map(|s| s.pts.as_slice())),
    );
    let tol = opts.tolerance * diag;
    let shapes: Vec<Shape> = raw
        .into_iter()
        .map(|(segs, filled, _id)| Shape {
            subpaths: flatten_path(&segs, tol, filled.is_some()),
            filled,
        })
        .collect();
    let any_filled = shapes.iter().any(|s| s.filled.is_some());
    // Subpaths that end where they began, and pieces that meet, do so up to rounding: path
    // data in relative steps of 6 decimals drifts, and usvg keeps coordinates in f32. Points
    // within 1e-7 of the drawing's diagonal, or 8 f32 ulps of its largest coordinate, are one.
    let mag = shapes
        .iter()
        .flat_map(|s| s.subpaths.iter().flat_map(|(pts, _)| pts.iter()))
        .map(|p| p.x.abs().max(p.y.abs()))
        .fold(0.0, f64::max);
    let mut b = Builder::snapping((1e-7 * diag).max(8.0 * f32::EPSILON as f64 * mag));
    for s in &shapes {
        // With fills, the fills alone make the domain: outlines drawn over them are paint.
        if any_filled && s.filled.is_none() {
            continue;
        }
        for (pts, closed) in &s.subpaths {
            b.polyline(pts, *closed, 0);
        }
    }
    if any_filled && shapes.iter().any(|s| s.filled.is_none()) {
        out.notes.push(format!(
            "{} stroked path(s) without fill left out: the filled paths make the domain",
            shapes.iter().filter(|s| s.filled.is_none()).count()
        ));
    }
    let mut pslg = b.pslg;
    if opts.holes && !pslg.segments.is_empty() {
        if any_filled {
            // The union of the fills, each under its own fill rule: its outline is kept.
            decide_faces(&mut pslg, |p| {
                shapes.iter().any(|s| covers(s, p)).then_some(0.0)
            })?;
        } else {
            out.notes.push(
                "no path is filled: holes decided by nesting (outlines inside outlines)".into(),
            );
            crate::nesting_holes(&mut pslg, &mut out.notes)?;
        }
    }
    out.pslg = pslg;
    Ok(out)
}

fn covers(s: &Shape, p: Point) -> bool {
    let Some(rule) = s.filled else {
        return false;
    };
    let w: i32 = s.subpaths.iter().map(|(ring, _)| winding(ring, p)).sum();
    match rule {
        usvg::FillRule::NonZero => w != 0,
        usvg::FillRule::EvenOdd => w % 2 != 0,
    }
}

/// One piece of a path in user units: a move, a line, a quadratic or a cubic (`pts` holds
/// the control points after the current point), or a close.
struct PathSeg {
    kind: u8,
    pts: Vec<Point>,
}

/// The map from usvg's coordinates (CSS px of the viewport) back to the root's user units,
/// y flipped: `(sx, tx, sy, ty)` with `x' = sx·x + tx`, `y' = sy·y + ty`.
fn user_units(text: &str, size: usvg::Size, out: &mut Imported) -> [f64; 4] {
    let (w, h) = (size.width() as f64, size.height() as f64);
    // The root element's attributes (usvg parsed the document; its viewBox map is not public).
    let doc = usvg::roxmltree::Document::parse_with_options(
        text,
        usvg::roxmltree::ParsingOptions {
            allow_dtd: true,
            ..Default::default()
        },
    );
    let root_attr = |name: &str| -> Option<String> {
        doc.as_ref()
            .ok()
            .and_then(|d| d.root_element().attribute(name).map(str::to_string))
    };
    let vb = root_attr("viewBox").and_then(|v| {
        let n: Vec<f64> = v
            .split(|c: char| c == ',' || c.is_whitespace())
            .filter(|t| !t.is_empty())
            .filter_map(|t| t.parse().ok())
            .collect();
        (n.len() == 4 && n[2] > 0.0 && n[3] > 0.0).then(|| [n[0], n[1], n[2], n[3]])
    });
    let width_unit = root_attr("width").map(|w| {
        w.trim_start_matches(|c: char| {
            c.is_ascii_digit() || c == '.' || c == '-' || c == '+' || c == 'e'
        })
        .trim()
        .to_string()
    });
    match vb {
        Some([vx, vy, vw, vh]) => {
            // The viewBox's map to the viewport (SVG 1.1 §7.8, preserveAspectRatio: `none`,
            // or an alignment with `meet` (the default) or `slice`), inverted.
            let par = root_attr("preserveAspectRatio").unwrap_or_default();
            let mut words = par.split_whitespace().filter(|w| *w != "defer");
            let align = words.next().unwrap_or("xMidYMid");
            let slice = words.next() == Some("slice");
            let (sx, sy) = if align == "none" {
                (w / vw, h / vh)
            } else {
                let s = if slice {
                    (w / vw).max(h / vh)
                } else {
                    (w / vw).min(h / vh)
                };
                (s, s)
            };
            let at = |key: &str, free: f64| {
                if align.contains(&format!("{key}Min")) || align == "none" {
                    0.0
                } else if align.contains(&format!("{key}Max")) {
                    free
                } else {
                    free / 2.0
                }
            };
            let ox = at("x", w - vw * sx) - vx * sx;
            let oy = at("Y", h - vh * sy) - vy * sy;
            out.units = match width_unit.as_deref() {
                Some(u) if !u.is_empty() && (vw - w).abs() > 1e-9 => {
                    Some(format!("user units of the viewBox (width given in {u})"))
                }
                _ => Some("user units of the viewBox".into()),
            };
            if root_attr("transform").is_some() {
                out.notes.push(
                    "the root <svg>'s own transform is kept in the coordinates (user units are the viewBox's after it)".into(),
                );
            }
            [1.0 / sx, -ox / sx, -1.0 / sy, 2.0 * vy + vh + oy / sy]
        }
        None => {
            out.units = Some("px".into());
            [1.0, 0.0, -1.0, h]
        }
    }
}

fn collect(
    g: &usvg::Group,
    back: &[f64; 4],
    out: &mut Vec<(Vec<PathSeg>, Option<usvg::FillRule>, String)>,
) {
    for node in g.children() {
        match node {
            usvg::Node::Group(g) => collect(g, back, out),
            usvg::Node::Path(p) => {
                if !p.is_visible() {
                    continue;
                }
                let t = p.abs_transform();
                let map = |q: usvg::tiny_skia_path::Point| {
                    let (x, y) = (q.x as f64, q.y as f64);
                    let (x, y) = (
                        t.sx as f64 * x + t.kx as f64 * y + t.tx as f64,
                        t.ky as f64 * x + t.sy as f64 * y + t.ty as f64,
                    );
                    Point::new(back[0] * x + back[1], back[2] * y + back[3])
                };
                use usvg::tiny_skia_path::PathSegment as S;
                let segs = p
                    .data()
                    .segments()
                    .map(|s| match s {
                        S::MoveTo(a) => PathSeg {
                            kind: b'M',
                            pts: vec![map(a)],
                        },
                        S::LineTo(a) => PathSeg {
                            kind: b'L',
                            pts: vec![map(a)],
                        },
                        S::QuadTo(a, b) => PathSeg {
                            kind: b'Q',
                            pts: vec![map(a), map(b)],
                        },
                        S::CubicTo(a, b, c) => PathSeg {
                            kind: b'C',
                            pts: vec![map(a), map(b), map(c)],
                        },
                        S::Close => PathSeg {
                            kind: b'Z',
                            pts: vec![],
                        },
                    })
                    .collect();
                out.push((segs, p.fill().map(|f| f.rule()), p.id().to_string()));
            }
            usvg::Node::Image(_) | usvg::Node::Text(_) => {}
        }
    }
}

/// The subpaths of a path as polylines, each with whether it is closed (a filled path's
/// subpaths are closed for filling, as SVG fills them).
fn flatten_path(segs: &[PathSeg], tol: f64, filled: bool) -> Vec<(Vec<Point>, bool)> {
    let mut out = Vec::new();
    let mut cur: Vec<Point> = Vec::new();
    let mut closed = false;
    let finish = |cur: &mut Vec<Point>, closed: bool, out: &mut Vec<(Vec<Point>, bool)>| {
        let mut pts = std::mem::take(cur);
        pts.dedup();
        if closed && pts.len() > 1 && pts.first() == pts.last() {
            pts.pop();
        }
        if pts.len() >= 2 {
            let closed = (closed || filled) && pts.len() >= 3;
            out.push((pts, closed));
        }
    };
    for s in segs {
        match s.kind {
            b'M' => {
                finish(&mut cur, closed, &mut out);
                closed = false;
                cur.push(s.pts[0]);
            }
            b'L' => cur.push(s.pts[0]),
            b'Q' => {
                let a = cur.last().copied().unwrap_or(s.pts[0]);
                flatten::quad(a, s.pts[0], s.pts[1], tol, &mut cur);
            }
            b'C' => {
                let a = cur.last().copied().unwrap_or(s.pts[0]);
                flatten::cubic(a, s.pts[0], s.pts[1], s.pts[2], tol, &mut cur);
            }
            _ => {
                let start = cur.first().copied();
                finish(&mut cur, true, &mut out);
                // A path may go on from the closed subpath's start without a move.
                if let Some(p) = start {
                    cur.push(p);
                }
                closed = false;
            }
        }
    }
    finish(&mut cur, closed, &mut out);
    out
}
