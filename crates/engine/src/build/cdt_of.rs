//! spade's constrained Delaunay triangulation of the cleaned input, its vertices inserted in
//! BRIO order (a deterministic shuffle in rounds, each along the Hilbert curve).

use super::*;

/// Phase 3: spade's CDT of the vertices (inserted in BRIO order) and the segments (those
/// that cross nothing first, then the others split where they cross). Returns the CDT and
/// each vertex's handle.
pub(super) fn spade_cdt(
    points: &[Point],
    vertex_input: &[u32],
    segs: &[[usize; 2]],
) -> Result<(Cdt, Vec<FixedVertexHandle>), InputError> {
    let verts: Vec<Point2<f64>> = points.iter().map(|p| Point2::new(p.x, p.y)).collect();
    for (index, p) in points.iter().enumerate() {
        let tiny = |c: f64| c != 0.0 && c.abs() < spade::MIN_ALLOWED_VALUE;
        if tiny(p.x) || tiny(p.y) {
            return Err(InputError::CoordinateRange {
                span: p.x.abs().max(p.y.abs()),
            });
        }
        if p.x.abs() > spade::MAX_ALLOWED_VALUE || p.y.abs() > spade::MAX_ALLOWED_VALUE {
            return Err(InputError::NonFiniteVertex {
                index: vertex_input[index] as usize,
                x: p.x,
                y: p.y,
            });
        }
    }
    // Vertices go in one at a time in a biased randomized insertion order (BRIO: random
    // rounds of doubling size, each sorted along a Hilbert curve), each located from the last
    // (spade's default hint). spade's bulk loader sweeps radially and degrades badly on
    // vertices along a closed curve, i.e. on every polygon (measured: 3.3 s for a smooth
    // 30,000-gon), and a plain Hilbert order is slow there too (every new vertex lands
    // outside the hull of the previous ones); randomized rounds keep insertion O(n log n).
    let order = brio_order(points);
    // Room for the vertices' triangulation (about 3n edges and 2n faces): spade's arrays do
    // not grow on the way (splits of crossing segments may still add a little).
    let n = points.len();
    let mut cdt: Cdt = Cdt::with_capacity(n, 3 * n, 2 * n);
    let mut handle = vec![FixedVertexHandle::from_index(0); points.len()];
    // spade's insertion can fail an internal assertion on vertices a hair apart at extreme
    // magnitudes (found by the fuzzer: triangulation_ext.rs:425): caught here, as the
    // splitting below, so that the input is refused with a message instead of a crash.
    let inserted = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        for &i in &order {
            handle[i] = cdt
                .insert(verts[i])
                .map_err(|e| InputError::Triangulation(format!("{e:?}")))?;
        }
        Ok::<_, InputError>(cdt)
    }));
    let mut cdt = match inserted {
        Ok(r) => r?,
        Err(_) => {
            return Err(InputError::Triangulation(
                "the vertices could not be triangulated in double precision (some lie too \
                 close together for the coordinates' magnitude)"
                    .into(),
            ))
        }
    };
    if cdt.num_vertices() != points.len() {
        return Err(InputError::Triangulation(format!(
            "spade merged vertices ({} of {})",
            cdt.num_vertices(),
            points.len()
        )));
    }
    // Segments: those that cross nothing first; the others split where they cross.
    let mut conflicts: Vec<[usize; 2]> = Vec::new();
    for &[a, b] in segs {
        let added = cdt.try_add_constraint(handle[a], handle[b]);
        if added.is_empty() && !cdt.exists_constraint(handle[a], handle[b]) {
            conflicts.push([a, b]);
        }
    }
    // spade's splitting path can fail an internal assertion when the split points it rounds
    // land badly (seen at coordinates near 1e9 with features near 1e-4, found by the
    // robustness tests). Natively that panic is caught and the input refused with a message;
    // in wasm panics abort, and the app's crash screen keeps the drawing (it is saved first).
    let split_all = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        for [a, b] in conflicts {
            cdt.add_constraint_and_split(handle[a], handle[b], |p| p);
        }
        cdt
    }));
    let cdt = split_all.map_err(|_| {
        InputError::Triangulation(
            "crossing segments could not be split in double precision (the crossings are \
             too close to each other for the coordinates' magnitude)"
                .into(),
        )
    })?;
    if cdt.num_inner_faces() == 0 {
        return Err(InputError::AllCollinear {
            count: points.len(),
        });
    }
    Ok((cdt, handle))
}

/// BRIO (Amenta, Choi, Rote): a deterministic shuffle split into rounds of doubling size, each
/// round sorted along the Hilbert curve.
fn brio_order(points: &[Point]) -> Vec<usize> {
    let n = points.len();
    let mut idx: Vec<usize> = (0..n).collect();
    // Fisher–Yates with SplitMix64, seeded by the size: deterministic for replay.
    let mut state = 0x9E37_79B9_7F4A_7C15u64 ^ n as u64;
    let mut next = || {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    };
    for i in (1..n).rev() {
        let j = (next() % (i as u64 + 1)) as usize;
        idx.swap(i, j);
    }
    let keys = hilbert_keys(points);
    let mut out = Vec::with_capacity(n);
    let mut start = 0;
    let mut size = 64.min(n);
    while start < n {
        let end = (start + size).min(n);
        let mut round: Vec<usize> = idx[start..end].to_vec();
        round.sort_unstable_by_key(|&i| (keys[i], i));
        out.extend(round);
        start = end;
        size *= 2;
    }
    out
}

/// Hilbert-curve keys of the points over their bounding box.
fn hilbert_keys(points: &[Point]) -> Vec<u64> {
    let (mut lo, mut hi) = (points[0], points[0]);
    for p in points {
        lo.x = lo.x.min(p.x);
        lo.y = lo.y.min(p.y);
        hi.x = hi.x.max(p.x);
        hi.y = hi.y.max(p.y);
    }
    let span = (hi.x - lo.x).max(hi.y - lo.y).max(f64::MIN_POSITIVE);
    const N: u32 = 1 << 16;
    let key = |p: &Point| -> u64 {
        let mut x = (((p.x - lo.x) / span) * (N - 1) as f64) as u32;
        let mut y = (((p.y - lo.y) / span) * (N - 1) as f64) as u32;
        let mut d: u64 = 0;
        let mut s = N / 2;
        while s > 0 {
            let rx = u32::from(x & s > 0);
            let ry = u32::from(y & s > 0);
            d += s as u64 * s as u64 * ((3 * rx) ^ ry) as u64;
            if ry == 0 {
                if rx == 1 {
                    x = N - 1 - x;
                    y = N - 1 - y;
                }
                std::mem::swap(&mut x, &mut y);
            }
            s /= 2;
        }
        d
    };
    points.iter().map(key).collect()
}
