//! Animations for slides (issue #19): steps `from..=to` of a refinement as one self-contained
//! animated SVG — no script, SMIL `<animate>` only, so it plays in a browser and in slide
//! tools that show SVG — with the canvas's highlights.
//!
//! Each frame is a group `<g data-step="k">` holding only what step `k` changed: the
//! triangles and subsegments it created and the highlight of its event (the same shapes as the
//! canvas draws, from [`crate::canvas::event_shapes`]). Every element carries one looping
//! `visibility` animation over its lifetime (created at one frame, removed at another), so the
//! size grows with the changes, not with frames × mesh.

use crate::canvas::{event_shapes, View};
use egui::epaint::{ColorMode, Shape};
use egui::{Color32, Pos2, Rect};
use refinery_engine::{Event, Timeline, VertexId};
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// Most frames one animation may have.
pub const MAX_FRAMES: u64 = 2000;
/// Seconds per frame.
pub const FRAME_SECS: f64 = 0.5;
/// The SVG's width in pixels (its height follows the drawing's aspect).
const WIDTH: f32 = 800.0;

type TriKey = [VertexId; 3];
type SegKey = [VertexId; 2];

/// An element's lifetime in frames: shown from `born` until `died` (exclusive; `None`: to the
/// end).
#[derive(Clone, Copy)]
struct Life {
    born: usize,
    died: Option<usize>,
}

fn tri_key(mut t: [VertexId; 3]) -> TriKey {
    t.sort_unstable();
    t
}

fn color(c: Color32) -> String {
    let [r, g, b, a] = c.to_srgba_unmultiplied();
    if a == 255 {
        format!("#{r:02x}{g:02x}{b:02x}")
    } else {
        format!("rgba({r},{g},{b},{:.3})", a as f32 / 255.0)
    }
}

/// The `visibility` animation (and the initial value) for a lifetime of `frames` frames.
fn visibility(life: Life, frames: usize, dur: f64) -> (bool, String) {
    let t = |f: usize| f as f64 / frames as f64;
    let (values, times) = match (life.born, life.died) {
        (0, None) => return (true, String::new()),
        (0, Some(d)) => ("visible;hidden".to_string(), format!("0;{:.5}", t(d))),
        (b, None) => ("hidden;visible".to_string(), format!("0;{:.5}", t(b))),
        (b, Some(d)) => (
            "hidden;visible;hidden".to_string(),
            format!("0;{:.5};{:.5}", t(b), t(d)),
        ),
    };
    (
        life.born == 0,
        format!(
            "<animate attributeName=\"visibility\" values=\"{values}\" keyTimes=\"{times}\" \
             dur=\"{dur}s\" calcMode=\"discrete\" repeatCount=\"indefinite\"/>"
        ),
    )
}

fn element(out: &mut String, open: &str, life: Life, frames: usize, dur: f64) {
    let (visible, anim) = visibility(life, frames, dur);
    let vis = if visible {
        ""
    } else {
        " visibility=\"hidden\""
    };
    if anim.is_empty() {
        let _ = write!(out, "<{open}{vis}/>");
    } else {
        let tag = open.split(' ').next().unwrap_or("g");
        let _ = write!(out, "<{open}{vis}>{anim}</{tag}>");
    }
}

/// Updates the lifetimes of one kind of element (triangles or subsegments, by their sorted
/// ends) with those present at `frame`: the ones gone die there, the new ones are born.
fn track<K: Ord + Copy, const N: usize>(
    now: BTreeMap<K, [VertexId; N]>,
    frame: usize,
    list: &mut Vec<(K, [Pos2; N], Life)>,
    alive: &mut BTreeMap<K, usize>,
    at: impl Fn(VertexId) -> Pos2,
) {
    alive.retain(|k, i| {
        let keep = now.contains_key(k);
        if !keep {
            list[*i].2.died = Some(frame);
        }
        keep
    });
    for (k, v) in now {
        alive.entry(k).or_insert_with(|| {
            list.push((
                k,
                v.map(&at),
                Life {
                    born: frame,
                    died: None,
                },
            ));
            list.len() - 1
        });
    }
}

/// egui shapes (in the SVG's pixel coordinates) as SVG elements.
fn shapes_svg(out: &mut String, shapes: &[Shape]) {
    for s in shapes {
        match s {
            Shape::Vec(v) => shapes_svg(out, v),
            Shape::Circle(c) => {
                let fill = if c.fill == Color32::TRANSPARENT {
                    "none".to_string()
                } else {
                    color(c.fill)
                };
                let _ = write!(
                    out,
                    "<circle cx=\"{:.2}\" cy=\"{:.2}\" r=\"{:.2}\" fill=\"{fill}\"",
                    c.center.x, c.center.y, c.radius
                );
                if c.stroke.width > 0.0 {
                    let _ = write!(
                        out,
                        " stroke=\"{}\" stroke-width=\"{:.2}\"",
                        color(c.stroke.color),
                        c.stroke.width
                    );
                }
                out.push_str("/>");
            }
            Shape::LineSegment { points, stroke } => {
                let _ = write!(
                    out,
                    "<line x1=\"{:.2}\" y1=\"{:.2}\" x2=\"{:.2}\" y2=\"{:.2}\" stroke=\"{}\" stroke-width=\"{:.2}\"/>",
                    points[0].x,
                    points[0].y,
                    points[1].x,
                    points[1].y,
                    color(stroke.color),
                    stroke.width
                );
            }
            Shape::Path(p) => {
                let pts: Vec<String> = p
                    .points
                    .iter()
                    .map(|q| format!("{:.2},{:.2}", q.x, q.y))
                    .collect();
                let tag = if p.closed { "polygon" } else { "polyline" };
                let fill = if p.fill == Color32::TRANSPARENT || !p.closed {
                    "none".to_string()
                } else {
                    color(p.fill)
                };
                let stroke = match p.stroke.color {
                    ColorMode::Solid(c) if p.stroke.width > 0.0 => format!(
                        " stroke=\"{}\" stroke-width=\"{:.2}\"",
                        color(c),
                        p.stroke.width
                    ),
                    _ => String::new(),
                };
                let _ = write!(
                    out,
                    "<{tag} points=\"{}\" fill=\"{fill}\"{stroke}/>",
                    pts.join(" ")
                );
            }
            _ => {}
        }
    }
}

/// Steps `from..=to` of `t` as an animated SVG (see the module's documentation). `from` is
/// shown as it is (the first frame); each later step adds a frame.
pub fn animation_svg(t: &Timeline, from: u64, to: u64) -> Result<String, String> {
    if from > to {
        return Err(format!(
            "animationSvg: fromStep {from} is after toStep {to}"
        ));
    }
    if to - from > MAX_FRAMES {
        return Err(format!(
            "animationSvg: at most {MAX_FRAMES} steps in one animation (asked for {})",
            to - from
        ));
    }
    let mut r = t.refiner_at(from);
    let from = r.steps();
    // The view: the whole domain in WIDTH pixels, a margin around it.
    let m = r.mesh();
    let (mut lo, mut hi) = (
        refinery_engine::Point::new(f64::INFINITY, f64::INFINITY),
        refinery_engine::Point::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
    );
    for v in m.live_vertices() {
        let p = m.pt(v);
        lo = refinery_engine::Point::new(lo.x.min(p.x), lo.y.min(p.y));
        hi = refinery_engine::Point::new(hi.x.max(p.x), hi.y.max(p.y));
    }
    if !(lo.x.is_finite() && hi.x.is_finite()) {
        return Err("animationSvg: the mesh is empty".into());
    }
    let aspect = ((hi.y - lo.y) / (hi.x - lo.x).max(1e-300)).clamp(0.25, 4.0) as f32;
    let height = (WIDTH * aspect).round();
    let rect = Rect::from_min_size(Pos2::ZERO, egui::vec2(WIDTH, height));
    let mut view = View::default();
    view.fit(rect, lo, hi);
    let px = |v: VertexId, r: &refinery_engine::Refiner| view.to_screen(rect, r.mesh().pt(v));

    // Lifetimes of every triangle and subsegment that exists at some frame, in the order they
    // appear; each frame's highlight.
    let mut tris: Vec<(TriKey, [Pos2; 3], Life)> = Vec::new();
    let mut segs: Vec<(SegKey, [Pos2; 2], Life)> = Vec::new();
    let mut alive_t: BTreeMap<TriKey, usize> = BTreeMap::new();
    let mut alive_s: BTreeMap<SegKey, usize> = BTreeMap::new();
    let mut frames_hl: Vec<String> = vec![String::new()];
    let mut steps: Vec<u64> = vec![from];
    let mut frame = 0usize;
    let collect = |r: &refinery_engine::Refiner,
                   frame: usize,
                   tris: &mut Vec<(TriKey, [Pos2; 3], Life)>,
                   segs: &mut Vec<(SegKey, [Pos2; 2], Life)>,
                   alive_t: &mut BTreeMap<TriKey, usize>,
                   alive_s: &mut BTreeMap<SegKey, usize>| {
        let m = r.mesh();
        let now_t: BTreeMap<TriKey, [VertexId; 3]> = m
            .triangles()
            .map(|t| {
                let v = m.triangle(t);
                (tri_key(v), v)
            })
            .collect();
        let now_s: BTreeMap<SegKey, SegKey> = m
            .subsegments()
            .map(|e| {
                let (a, b) = (m.org(e), m.dest(e));
                ([a.min(b), a.max(b)], [a, b])
            })
            .collect();
        let at = |v: VertexId| px(v, r);
        track(now_t, frame, tris, alive_t, at);
        track(now_s, frame, segs, alive_s, at);
    };
    collect(&r, 0, &mut tris, &mut segs, &mut alive_t, &mut alive_s);
    while r.steps() < to && !r.is_done() {
        let ev = r.step();
        if matches!(ev, Event::Finished(_)) {
            break;
        }
        frame += 1;
        collect(&r, frame, &mut tris, &mut segs, &mut alive_t, &mut alive_s);
        let (shapes, _) = event_shapes(&r, &ev, rect, &view);
        let mut hl = String::new();
        shapes_svg(&mut hl, &shapes);
        frames_hl.push(hl);
        steps.push(r.steps());
    }
    let frames = frame + 1;
    // One frame more at the end: the last state holds before the loop starts again.
    let total = frames + 1;
    let dur = total as f64 * FRAME_SECS;

    let mut out = String::with_capacity(64 * (tris.len() + segs.len()) + 1024);
    let _ = write!(
        out,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{WIDTH}\" height=\"{height}\" \
         viewBox=\"0 0 {WIDTH} {height}\" data-from=\"{from}\" data-to=\"{}\" data-frames=\"{frames}\">\
         <title>Refinery: steps {from}–{} of Delaunay refinement</title>\
         <rect width=\"100%\" height=\"100%\" fill=\"#fafafc\"/>",
        steps[frames - 1],
        steps[frames - 1]
    );
    // Per frame: its new triangles, its new subsegments, then its highlight.
    let mut by_frame_t: Vec<Vec<usize>> = vec![Vec::new(); frames];
    for (i, t) in tris.iter().enumerate() {
        by_frame_t[t.2.born].push(i);
    }
    let mut by_frame_s: Vec<Vec<usize>> = vec![Vec::new(); frames];
    for (i, s) in segs.iter().enumerate() {
        by_frame_s[s.2.born].push(i);
    }
    let fill = color(crate::colors::FILL);
    let edge = color(crate::colors::EDGE);
    let sub = color(crate::colors::SUBSEGMENT);
    for f in 0..frames {
        let _ = write!(out, "<g data-step=\"{}\">", steps[f]);
        if !by_frame_t[f].is_empty() {
            let _ = write!(
                out,
                "<g fill=\"{fill}\" stroke=\"{edge}\" stroke-width=\"0.6\" stroke-linejoin=\"round\">"
            );
            for &i in &by_frame_t[f] {
                let (_, p, life) = tris[i];
                let open = format!(
                    "polygon points=\"{:.2},{:.2} {:.2},{:.2} {:.2},{:.2}\"",
                    p[0].x, p[0].y, p[1].x, p[1].y, p[2].x, p[2].y
                );
                element(&mut out, &open, life, total, dur);
            }
            out.push_str("</g>");
        }
        if !by_frame_s[f].is_empty() {
            let _ = write!(
                out,
                "<g stroke=\"{sub}\" stroke-width=\"2\" stroke-linecap=\"round\">"
            );
            for &i in &by_frame_s[f] {
                let (_, p, life) = segs[i];
                let open = format!(
                    "line x1=\"{:.2}\" y1=\"{:.2}\" x2=\"{:.2}\" y2=\"{:.2}\"",
                    p[0].x, p[0].y, p[1].x, p[1].y
                );
                element(&mut out, &open, life, total, dur);
            }
            out.push_str("</g>");
        }
        if !frames_hl[f].is_empty() {
            let open = "g class=\"highlight\"".to_string();
            let (visible, anim) = visibility(
                Life {
                    born: f,
                    died: Some(f + 1),
                },
                total,
                dur,
            );
            let vis = if visible {
                ""
            } else {
                " visibility=\"hidden\""
            };
            let _ = write!(out, "<{open}{vis}>{anim}{}</g>", frames_hl[f]);
        }
        out.push_str("</g>");
    }
    out.push_str("</svg>");
    Ok(out)
}

#[cfg(test)]
mod test {
    use super::*;
    use refinery_engine::{Params, Refiner};

    fn timeline() -> Timeline {
        let doc = crate::doc::Document::default();
        let params = Params {
            max_area: Some(0.01),
            ..doc.params.clone()
        };
        Timeline::new(Refiner::new(&doc.pslg, params).expect("valid"))
    }

    #[test]
    fn one_group_per_step_and_only_the_changes() {
        let mut t = timeline();
        t.seek(5); // the animation does not depend on where the timeline is (checked below)
        let svg = animation_svg(&t, 0, 20).expect("animation");
        let frames = svg.matches("<g data-step=").count();
        assert_eq!(frames, 21, "steps 0..=20");
        for k in 0..=20 {
            assert!(svg.contains(&format!("<g data-step=\"{k}\">")), "frame {k}");
        }
        assert_eq!(t.position(), 5, "the timeline did not move");
        t.seek(0);
        assert_eq!(
            animation_svg(&t, 0, 20).expect("animation"),
            svg,
            "the same wherever the timeline is"
        );
        // Every element of frame k appears at k/22 of the loop (21 frames and a hold) and,
        // if it is removed later, disappears after that.
        let total = 22.0;
        let mut sections = svg.split("<g data-step=\"").skip(1);
        for k in 0..=20 {
            let sec = sections.next().expect("a frame");
            let sec = sec.split("<g data-step=").next().unwrap_or(sec);
            for kt in sec.split("keyTimes=\"").skip(1) {
                let times: Vec<f64> = kt
                    .split('"')
                    .next()
                    .unwrap_or("")
                    .split(';')
                    .map(|x| x.parse().expect("a time"))
                    .collect();
                if k == 0 {
                    // Present from the start: only a removal.
                    assert_eq!(times.len(), 2, "frame 0: {times:?}");
                    assert!(times[1] > 0.0);
                } else {
                    assert!(
                        (times[1] - k as f64 / total).abs() < 1e-4,
                        "frame {k}: {times:?}"
                    );
                    if let Some(&died) = times.get(2) {
                        assert!(died > times[1], "frame {k}: {times:?}");
                    }
                }
            }
        }
        // Each triangle is drawn once however many frames it lives: no more polygons than
        // the triangles of step 0 plus those the 20 steps created.
        let r0 = t.refiner_at(0);
        let mut r = r0.clone();
        let events: Vec<Event> = (0..20).map(|_| r.step()).collect();
        let polys: usize = svg
            .split("<g fill=\"")
            .skip(1)
            .map(|g| {
                g.split("</g>")
                    .next()
                    .unwrap_or("")
                    .matches("<polygon points=")
                    .count()
            })
            .sum();
        let created: usize = events
            .iter()
            .map(|e| match e {
                Event::InsertCircumcenter { cavity, .. }
                | Event::SplitSubsegment { cavity, .. } => cavity.len() + 3,
                _ => 8,
            })
            .sum();
        let n0 = r0.mesh().num_triangles();
        assert!(
            polys >= n0 + 20 && polys <= n0 + created,
            "{polys} polygons, {n0} at step 0"
        );
        // Self-contained: no script, no external reference.
        assert!(!svg.contains("<script") && !svg.contains("href"));
        assert!(svg.contains("repeatCount=\"indefinite\""));
        assert!(animation_svg(&t, 9, 3).is_err());
        assert!(!svg.contains("NaN") && !svg.contains("inf"));
        assert!(animation_svg(&t, 0, MAX_FRAMES + 1).is_err());
    }

    #[test]
    fn two_hundred_steps_of_a_two_thousand_triangle_mesh_stay_under_two_megabytes() {
        let doc = crate::doc::Document::default();
        let params = Params {
            max_area: Some(0.0004),
            ..doc.params.clone()
        };
        let mut t = Timeline::new(Refiner::new(&doc.pslg, params).expect("valid"));
        t.run();
        // The 200 steps that end with the mesh at about 2,000 triangles.
        let mut end = 0;
        while end < t.known_steps() && t.refiner_at(end).mesh().num_triangles() < 2000 {
            end += 50;
        }
        let n = t.refiner_at(end).mesh().num_triangles();
        assert!(n >= 2000, "{n} triangles at step {end}");
        let from = end.saturating_sub(200);
        let svg = animation_svg(&t, from, end).expect("animation");
        assert_eq!(svg.matches("<g data-step=").count() as u64, end - from + 1);
        eprintln!(
            "animation of steps {from}..={end} ({n} triangles at the end): {} bytes",
            svg.len()
        );
        assert!(svg.len() < 2_000_000, "{} bytes", svg.len());
    }
}
