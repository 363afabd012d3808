//! `spade-refine FILE.poly ANGLE [AREA]`: reads a `.poly` (with the engine's parser), builds
//! spade's constrained Delaunay triangulation (`bulk_load_cdt`), refines it with spade's
//! `refine` (angle limit, maximum area, outer faces excluded: spade finds the domain by the
//! parity of constraint edges, so holes must be enclosed by segments), and prints one JSON
//! line: seconds for the CDT and for the refinement, and the triangles in the domain. The
//! reference of `bench/compare.py`.
use spade::{
    AngleLimit, ConstrainedDelaunayTriangulation, Point2, RefinementParameters, Triangulation,
};
use std::process::ExitCode;
use std::time::Instant;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().collect();
    if args.len() < 3 {
        eprintln!("usage: spade-refine FILE.poly ANGLE [AREA]");
        return ExitCode::from(2);
    }
    let text = match std::fs::read_to_string(&args[1]) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("{}: {e}", args[1]);
            return ExitCode::from(1);
        }
    };
    let pslg = match refinery_engine::poly::parse_poly(&text, None) {
        Ok(f) => f.pslg,
        Err(e) => {
            eprintln!("{}: {e}", args[1]);
            return ExitCode::from(1);
        }
    };
    let angle: f64 = args[2].parse().unwrap_or(20.0);
    let area: Option<f64> = args.get(3).and_then(|a| a.parse().ok());
    let t0 = Instant::now();
    let verts: Vec<Point2<f64>> = pslg
        .vertices
        .iter()
        .map(|p| Point2::new(p.x, p.y))
        .collect();
    let mut cdt = match ConstrainedDelaunayTriangulation::<Point2<f64>>::bulk_load_cdt(
        verts,
        pslg.segments.clone(),
    ) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("spade: {e:?}");
            return ExitCode::from(1);
        }
    };
    let cdt_s = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let mut params = RefinementParameters::<f64>::new()
        .with_angle_limit(AngleLimit::from_deg(angle))
        .exclude_outer_faces(true)
        .with_max_additional_vertices(50_000_000);
    if let Some(a) = area {
        params = params.with_max_allowed_area(a);
    }
    let result = cdt.refine(params);
    let refine_s = t1.elapsed().as_secs_f64();
    let triangles = cdt.num_inner_faces() - result.excluded_faces.len();
    println!(
        "{{\"cdt_seconds\": {cdt_s}, \"refine_seconds\": {refine_s}, \"triangles\": {triangles}, \"complete\": {}}}",
        result.refinement_complete
    );
    ExitCode::SUCCESS
}
