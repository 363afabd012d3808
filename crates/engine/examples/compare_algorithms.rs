//! Prints the triangle counts of the paper's algorithm variants on every PSLG of a directory
//! (default `../shared/cases`), side by side, with totals and ratios: the report behind the
//! comparisons of Figs. 15, 23, A.5 and §6.5, and the off-center savings.
//!
//! ```text
//! cargo run --release -p refinery-engine --example compare_algorithms [DIR] [ANGLE]
//! ```
use refinery_engine::poly::parse_poly;
use refinery_engine::{Encroachment, Params, QueueOrder, Refiner, Stop, TerminatorOptions};

fn count(pslg: &refinery_engine::Pslg, p: Params) -> String {
    match Refiner::new(pslg, p) {
        Err(e) => format!("error: {e}"),
        Ok(mut r) => {
            let s = r.run();
            if let Err(e) = r.check() {
                return format!("INVALID: {e}");
            }
            match s.stop {
                Stop::Converged => s.triangles.to_string(),
                Stop::SteinerBudget => format!("{}*", s.triangles),
                _ => format!("{}!", s.triangles),
            }
        }
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let dir = args
        .get(1)
        .cloned()
        .unwrap_or_else(|| concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/cases").into());
    let angle: f64 = args.get(2).and_then(|a| a.parse().ok()).unwrap_or(25.0);
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{dir}: {e}"))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "poly"))
        .collect();
    files.sort();
    let base = Params {
        min_angle: angle,
        max_steiner: Some(200_000),
        ..Params::default()
    };
    let term = Some(TerminatorOptions::default());
    let variants: Vec<(&str, Params)> = vec![
        ("ruppert", base.clone()),
        (
            "chew",
            Params {
                encroachment: Encroachment::Chew,
                ..base.clone()
            },
        ),
        (
            "term",
            Params {
                terminator: term,
                ..base.clone()
            },
        ),
        (
            "term+lens",
            Params {
                terminator: term,
                encroachment: Encroachment::DiametralLens,
                ..base.clone()
            },
        ),
        (
            "corner-lop",
            Params {
                corner_lop: true,
                ..base.clone()
            },
        ),
        (
            "term+offc",
            Params {
                terminator: term,
                offcenter: true,
                ..base.clone()
            },
        ),
        (
            "term+fifo",
            Params {
                terminator: term,
                queue: QueueOrder::Fifo,
                ..base.clone()
            },
        ),
        (
            "term+heap",
            Params {
                terminator: term,
                queue: QueueOrder::Heap,
                ..base.clone()
            },
        ),
    ];
    println!("triangles at {angle}° (* = Steiner budget hit, ! = precision floor)");
    print!("{:<28}", "case");
    for (n, _) in &variants {
        print!("{n:>11}");
    }
    println!();
    let mut totals = vec![0u64; variants.len()];
    let mut complete_rows = 0;
    let mut rows: Vec<Vec<Option<u64>>> = Vec::new();
    for f in files {
        let Ok(text) = std::fs::read_to_string(&f) else {
            continue;
        };
        let Ok(parsed) = parse_poly(&text, None) else {
            continue;
        };
        let name = f
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let row: Vec<String> = variants
            .iter()
            .map(|(_, p)| count(&parsed.pslg, p.clone()))
            .collect();
        print!("{name:<28}");
        for c in &row {
            print!("{c:>11}");
        }
        println!();
        rows.push(row.iter().map(|c| c.parse::<u64>().ok()).collect());
        if row.iter().all(|c| c.parse::<u64>().is_ok()) {
            complete_rows += 1;
            for (t, c) in totals.iter_mut().zip(&row) {
                *t += c.parse::<u64>().unwrap_or(0);
            }
        }
    }
    print!("{:<28}", format!("total ({complete_rows} rows)"));
    for t in &totals {
        print!("{t:>11}");
    }
    println!();
    // Geometric mean of the per-case ratios, over the cases where both variants converged.
    let r = |a: usize, b: usize| {
        let logs: Vec<f64> = rows
            .iter()
            .filter_map(|row| match (row[a], row[b]) {
                (Some(x), Some(y)) if x > 0 && y > 0 => Some((x as f64 / y as f64).ln()),
                _ => None,
            })
            .collect();
        (
            (logs.iter().sum::<f64>() / logs.len().max(1) as f64).exp(),
            logs.len(),
        )
    };
    println!("geometric mean of per-case ratios (cases where both converged):");
    for (label, a, b) in [
        ("chew / ruppert", 1, 0),
        ("term+lens / term", 3, 2),
        ("term / corner-lop", 2, 4),
        ("term+offc / term", 5, 2),
        ("term+heap / term+fifo", 7, 6),
    ] {
        let (x, n) = r(a, b);
        println!(
            "  {label:<24} {x:.3} over {n} cases ({:+.1}%)",
            100.0 * (x - 1.0)
        );
    }
}
