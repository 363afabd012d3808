//! Criterion benchmarks of the engine: the initial CDT and the refinement, on an area-bounded
//! unit square and on a smooth random polygon, at about 1e4, 1e5 and 1e6 triangles.
//! Throughput is reported in output triangles per second.
//!
//! `cargo bench -p refinery-engine` (add `-- square` etc. to filter).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use refinery_engine::{Params, Pslg, Refiner};
use std::hint::black_box;

fn triangles_of(p: &Pslg, params: &Params) -> usize {
    let mut r = Refiner::new(p, params.clone()).expect("valid");
    r.run().triangles
}

/// Refines `p` at `angle` with area bounds giving about 1e4, 1e5 and 1e6 triangles
/// (`area_scale / n`), reporting output triangles per second.
fn area_series(c: &mut Criterion, name: &str, p: &Pslg, angle: f64, area_scale: f64) {
    let mut g = c.benchmark_group(name);
    g.sample_size(10);
    for n in [1e4, 1e5, 1e6] {
        let params = Params {
            min_angle: angle,
            max_area: Some(area_scale / n),
            max_steiner: None,
            ..Params::default()
        };
        let tris = triangles_of(p, &params);
        g.throughput(Throughput::Elements(tris as u64));
        g.bench_with_input(BenchmarkId::from_parameter(tris), &params, |b, params| {
            b.iter(|| {
                let mut r = Refiner::new(black_box(p), params.clone()).expect("valid");
                black_box(r.run())
            })
        });
    }
    g.finish();
}

fn bench_refine(c: &mut Criterion) {
    area_series(
        c,
        "refine_unit_square_q30",
        &Pslg::unit_square(),
        30.0,
        1.58,
    );
    // A smooth random-like polygon of 1,000 vertices (area about 3.2).
    area_series(
        c,
        "refine_smooth_polygon_1000_q25",
        &Pslg::smooth_polygon(1000),
        25.0,
        5.0,
    );
}

fn bench_cdt(c: &mut Criterion) {
    let mut g = c.benchmark_group("initial_cdt_polygon");
    g.sample_size(10);
    for n in [10_000usize, 100_000] {
        let p = Pslg::smooth_polygon(n);
        g.throughput(Throughput::Elements(n as u64));
        g.bench_with_input(BenchmarkId::new("vertices", n), &p, |b, p| {
            b.iter(|| black_box(Refiner::new(black_box(p), Params::default()).expect("valid")))
        });
    }
    g.finish();
}

/// One step back on a timeline of an area-bounded square refined to about 1e5 triangles:
/// a checkpoint restore plus a short replay.
fn bench_step_back(c: &mut Criterion) {
    let params = Params {
        min_angle: 30.0,
        max_area: Some(1.58e-5),
        max_steiner: None,
        ..Params::default()
    };
    let r = Refiner::new(&Pslg::unit_square(), params).expect("valid");
    let mut t = refinery_engine::Timeline::new(r);
    t.run();
    let end = t.position();
    let mut g = c.benchmark_group("timeline");
    g.sample_size(20);
    g.bench_function(
        BenchmarkId::new("step_back_at_triangles", t.current().mesh().num_triangles()),
        |b| {
            b.iter(|| {
                t.seek(end);
                t.back();
                black_box(t.position())
            })
        },
    );
    g.finish();
}

criterion_group!(benches, bench_cdt, bench_refine, bench_step_back);
criterion_main!(benches);
