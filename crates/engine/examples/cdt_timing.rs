//! Times the initial CDT of a smooth polygon: spade alone against the engine's build.
//! `cargo run --release -p refinery-engine --example cdt_timing -- 100000`
use refinery_engine::{Params, Pslg, Refiner};
use spade::{ConstrainedDelaunayTriangulation, Point2, Triangulation};
use std::time::Instant;

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(10_000);
    let p = Pslg::smooth_polygon(n);
    let pts = p.vertices.clone();
    if std::env::args().nth(2).as_deref() == Some("spade") {
        let t0 = Instant::now();
        let verts: Vec<Point2<f64>> = pts.iter().map(|p| Point2::new(p.x, p.y)).collect();
        let dt = spade::DelaunayTriangulation::<Point2<f64>>::bulk_load(verts.clone()).expect("ok");
        println!(
            "spade DT of the vertices: {:?} ({} faces)",
            t0.elapsed(),
            dt.num_inner_faces()
        );
        let t0 = Instant::now();
        let cdt = ConstrainedDelaunayTriangulation::<Point2<f64>>::bulk_load_cdt(
            verts,
            p.segments.clone(),
        )
        .expect("ok");
        println!(
            "spade bulk_load_cdt: {:?} ({} faces)",
            t0.elapsed(),
            cdt.num_inner_faces()
        );
    }
    let t0 = Instant::now();
    let r = Refiner::new(&p, Params::default()).expect("valid");
    println!(
        "engine build (spade + copy + domain): {:?} ({} triangles)",
        t0.elapsed(),
        r.mesh().num_triangles()
    );
}
