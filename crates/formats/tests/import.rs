//! The importers on small files written here, with the expected geometry computed here: the
//! viewBox's aspect rules, a scaled block's flattening, open drawings (their convex hull),
//! object coordinate systems, outlines closed up to rounding, constraint lines inside a
//! GeoJSON polygon, and hostile numbers that must not panic.

use refinery_formats::{import, Format, ImportOptions};

fn opts() -> ImportOptions {
    ImportOptions::default()
}

#[test]
fn svg_user_units_follow_preserve_aspect_ratio() {
    // A 10 x 10 viewBox stretched over 200 x 100 px: the square stays 10 x 10 in user units.
    for par in ["none", "xMinYMin meet", "xMaxYMax slice", "xMidYMid"] {
        let svg = format!(
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="200" height="100" viewBox="0 0 10 10" preserveAspectRatio="{par}"><rect x="2" y="1" width="6" height="3"/></svg>"#
        );
        let p = import(&svg, Format::Svg, &opts()).expect("svg").pslg;
        let (lo, hi) = p.bbox().expect("box");
        // y up: the rect's top edge y=1 becomes 9, its bottom y=4 becomes 6.
        for (got, want) in [(lo.x, 2.0), (hi.x, 8.0), (lo.y, 6.0), (hi.y, 9.0)] {
            assert!((got - want).abs() < 1e-4, "{par}: {lo:?} {hi:?}");
        }
    }
}

fn dxf(entities: &str, blocks: &str) -> String {
    format!("0\nSECTION\n2\nBLOCKS\n{blocks}0\nENDSEC\n0\nSECTION\n2\nENTITIES\n{entities}0\nENDSEC\n0\nEOF\n")
}

#[test]
fn a_block_inserted_at_scale_1000_is_flattened_to_the_drawing_tolerance() {
    let blocks = "0\nBLOCK\n2\nC\n10\n0\n20\n0\n0\nCIRCLE\n8\n0\n10\n0\n20\n0\n40\n1\n0\nENDBLK\n";
    let ents = "0\nINSERT\n2\nC\n10\n5000\n20\n0\n41\n1000\n42\n1000\n";
    let p = import(&dxf(ents, blocks), Format::Dxf, &opts())
        .expect("dxf")
        .pslg;
    // Every vertex on the circle of radius 1000 about (5000, 0), every chord within the
    // tolerance (1e-3 of the diagonal, 2828) of it.
    let tol = 1e-3 * 2000f64.hypot(2000.0);
    for s in &p.segments {
        let (a, b) = (p.vertices[s[0]], p.vertices[s[1]]);
        for q in [a, b] {
            assert!(
                ((q.x - 5000.0).hypot(q.y) - 1000.0).abs() < 1e-6,
                "{q:?} off the circle"
            );
        }
        let m = ((a.x + b.x) / 2.0 - 5000.0).hypot((a.y + b.y) / 2.0);
        assert!(
            1000.0 - m <= tol * 1.0001,
            "a chord {} from the circle",
            1000.0 - m
        );
    }
    assert!(p.segments.len() >= 8);
}

#[test]
fn an_open_drawing_is_meshed_over_its_convex_hull() {
    let ents = "0\nLINE\n10\n0\n20\n0\n11\n3\n21\n1\n0\nLINE\n10\n3\n20\n1\n11\n5\n21\n0\n";
    let im = import(&dxf(ents, ""), Format::Dxf, &opts()).expect("an open drawing");
    let p = &im.pslg;
    assert_eq!(
        (p.vertices.len(), p.segments.len(), p.holes.len()),
        (3, 3, 0)
    );
    // The hull's one new edge closes the two lines: (5, 0) to (0, 0).
    let [a, b] = p.segments[2];
    let ends = [
        (p.vertices[a].x, p.vertices[a].y),
        (p.vertices[b].x, p.vertices[b].y),
    ];
    assert!(
        ends.contains(&(5.0, 0.0)) && ends.contains(&(0.0, 0.0)),
        "{ends:?}"
    );
    assert!(
        im.notes.iter().any(|n| n.contains("convex hull")),
        "{:?}",
        im.notes
    );
}

#[test]
fn geojson_without_polygons_is_its_convex_hull_even_where_its_lines_loop() {
    // A route that crosses itself (a loop a polygon would make material) and a survey point.
    let g = r#"{"type": "FeatureCollection", "features": [
      {"type": "Feature", "properties": {}, "geometry": {"type": "LineString", "coordinates": [[0,0],[4,4],[4,0],[0,4]]}},
      {"type": "Feature", "properties": {}, "geometry": {"type": "Point", "coordinates": [2,-3]}}]}"#;
    let p = import(g, Format::GeoJson, &opts()).expect("geojson").pslg;
    assert!(p.holes.is_empty(), "{:?}", p.holes);
    let seg = |x0: f64, y0: f64, x1: f64, y1: f64| {
        p.segments.iter().any(|s| {
            let (a, b) = (p.vertices[s[0]], p.vertices[s[1]]);
            (a.x, a.y, b.x, b.y) == (x0, y0, x1, y1) || (b.x, b.y, a.x, a.y) == (x0, y0, x1, y1)
        })
    };
    // The route's 3 segments, and the hull (0,0) (2,-3) (4,0) (4,4) (0,4): its edge (4,0)-(4,4)
    // is the route's own, so 4 are added.
    assert!(seg(0.0, 0.0, 4.0, 4.0) && seg(4.0, 4.0, 4.0, 0.0) && seg(4.0, 0.0, 0.0, 4.0));
    assert!(seg(0.0, 0.0, 2.0, -3.0) && seg(2.0, -3.0, 4.0, 0.0) && seg(0.0, 4.0, 0.0, 0.0));
    assert!(seg(4.0, 4.0, 0.0, 4.0));
    assert_eq!(p.segments.len(), 7, "{:?}", p.segments);
}

#[test]
fn dxf_object_coordinate_systems_map_by_the_arbitrary_axis_algorithm() {
    // A 10 x 10 LWPOLYLINE at elevation 5 in the OCS of extrusion (0, 0.6, 0.8). By the DXF
    // reference: Ax = Wz x N = (-0.6, 0, 0), unit (-1, 0, 0); Ay = N x Ax = (0, -0.8, 0.6).
    // Seen from above, (x, y) goes to (-x, -0.8 y) + 5 (0, 0.6): x in [-10, 0], y in [-5, 3].
    let square = "90\n4\n70\n1\n10\n0\n20\n0\n10\n10\n20\n0\n10\n10\n20\n10\n10\n0\n20\n10\n";
    let ents = format!("0\nLWPOLYLINE\n8\n0\n38\n5\n{square}210\n0\n220\n0.6\n230\n0.8\n");
    let p = import(&dxf(&ents, ""), Format::Dxf, &opts())
        .expect("dxf")
        .pslg;
    let (lo, hi) = p.bbox().expect("box");
    for (got, want) in [(lo.x, -10.0), (hi.x, 0.0), (lo.y, -5.0), (hi.y, 3.0)] {
        assert!((got - want).abs() < 1e-12, "{lo:?} {hi:?}");
    }
    // The mirrored OCS common from CAD, (0, 0, -1): Ax = Wy x N = (-1, 0, 0), Ay = (0, 1, 0).
    let ents = format!("0\nLWPOLYLINE\n8\n0\n{square}230\n-1\n");
    let p = import(&dxf(&ents, ""), Format::Dxf, &opts())
        .expect("dxf")
        .pslg;
    let (lo, hi) = p.bbox().expect("box");
    assert_eq!((lo.x, hi.x, lo.y, hi.y), (-10.0, 0.0, 0.0, 10.0));
    // A CIRCLE there: its centre (3, 4) in the OCS is (-3, 4) in the world.
    let ents = "0\nCIRCLE\n8\n0\n10\n3\n20\n4\n40\n1\n230\n-1\n";
    let p = import(&dxf(ents, ""), Format::Dxf, &opts())
        .expect("dxf")
        .pslg;
    let (lo, hi) = p.bbox().expect("box");
    assert!(((lo.x + hi.x) / 2.0 + 3.0).abs() < 1e-9 && ((lo.y + hi.y) / 2.0 - 4.0).abs() < 1e-9);
}

#[test]
fn an_svg_outline_that_closes_up_to_rounding_is_one_loop() {
    // A stroked square drawn in relative steps that miss its start by 2e-5 (as the drift of
    // Inkscape's 6-decimal relative steps adds up in stroke fonts; more than usvg's f32
    // rounding there), no fill: one closed loop of 4 vertices, by nesting.
    let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 100 100"><path fill="none" stroke="black" d="m 10,10 h 50 v 50.00002 h -50 l 0,-50"/></svg>"#;
    let p = import(svg, Format::Svg, &opts()).expect("svg").pslg;
    assert_eq!(
        (p.vertices.len(), p.segments.len()),
        (4, 4),
        "{:?}",
        p.vertices
    );
}

#[test]
fn geojson_lines_and_points_inside_a_polygon_stay_constraints() {
    let g = r#"{"type": "FeatureCollection", "features": [
      {"type": "Feature", "properties": {"name": "field"}, "geometry": {"type": "Polygon", "coordinates": [[[0,0],[10,0],[10,10],[0,10],[0,0]]]}},
      {"type": "Feature", "properties": {}, "geometry": {"type": "LineString", "coordinates": [[2,2],[8,3]]}},
      {"type": "Feature", "properties": {}, "geometry": {"type": "Point", "coordinates": [5,7]}}]}"#;
    let p = import(g, Format::GeoJson, &opts()).expect("geojson").pslg;
    let has = |x: f64, y: f64| p.vertices.iter().any(|v| v.x == x && v.y == y);
    assert!(
        has(2.0, 2.0) && has(8.0, 3.0) && has(5.0, 7.0),
        "{:?}",
        p.vertices
    );
    let line = p.segments.iter().any(|s| {
        let (a, b) = (p.vertices[s[0]], p.vertices[s[1]]);
        (a.x, a.y, b.x, b.y) == (2.0, 2.0, 8.0, 3.0) || (b.x, b.y, a.x, a.y) == (2.0, 2.0, 8.0, 3.0)
    });
    assert!(line, "the LineString is a segment");
    assert_eq!(p.segments.len(), 5);
}

#[test]
fn hostile_numbers_are_errors_or_curves_never_panics() {
    // A spline of degree 1e20, knots backwards; a bulge of 1e308; a LINE at 1e12.
    let ents =
        "0\nSPLINE\n71\n1e20\n40\n3\n40\n2\n40\n1\n10\n0\n20\n0\n10\n1\n20\n1\n10\n2\n20\n0\n\
                0\nLWPOLYLINE\n90\n2\n70\n1\n10\n0\n20\n0\n42\n1e308\n10\n1\n20\n0\n42\n1\n\
                0\nLINE\n10\n1e12\n20\n0\n11\n1000000000001\n21\n0\n";
    let _ = import(&dxf(ents, ""), Format::Dxf, &opts());
    let e = import(&dxf("0\nLINE\n10\nabc\n", ""), Format::Dxf, &opts()).expect_err("not a number");
    assert!(e.0.contains("LINE group 10 'abc' is not a number"), "{e}");
    // Rows and columns that would expand a block a million times over, nested.
    let blocks = "0\nBLOCK\n2\nA\n0\nCIRCLE\n10\n0\n20\n0\n40\n1\n0\nENDBLK\n\
                  0\nBLOCK\n2\nB\n0\nINSERT\n2\nA\n70\n1000\n71\n1000\n44\n3\n45\n3\n0\nENDBLK\n";
    let ents = "0\nINSERT\n2\nB\n70\n1000\n71\n1000\n44\n4000\n45\n4000\n";
    let e = import(&dxf(ents, blocks), Format::Dxf, &opts()).expect_err("too many");
    assert!(e.0.contains("expands to more than"), "{e}");
}

#[test]
fn size_expressions_nest_boundedly() {
    let deep = format!("{}1", "+".repeat(3000));
    let e = refinery_engine::field::SizeExpr::parse(&deep).expect_err("too deep");
    assert!(e.contains("nests more than"), "{e}");
    let f = refinery_engine::field::SizeExpr::parse("-2^2 + 2^3^2").expect("parses");
    assert_eq!(f.eval(0.0, 0.0), -4.0 + 512.0);
}
