//! Where a subsegment is split: concentric shells (§6.2, Fig. 25) and range-restricted
//! lengths (§7.3, Fig. 36). Pure functions of lengths, so they are tested on their own.

/// The distance from an apex at which a subsegment of length `len` is split on a
/// concentric shell: the power of two that splits it most evenly, between a third and two
/// thirds of its length (§6.2: "in the worst case, the shorter resulting subsegment is
/// one-third the length of the split subsegment"). When two powers qualify (`len` exactly
/// 3·2^k or 1.5·2^k), the nearer the apex, a third of the length, as Triangle chooses: the
/// rest, two thirds, is the piece that is split again. (On outlines in whole units, where
/// such lengths are common, the other choice cost 5% more triangles: dtjl_tasmania at 30°,
/// 46,160 against Triangle's 43,919.) The comparisons are exact: `1.5·r` and `3·r` of a
/// power of two are.
pub fn shell_distance(len: f64) -> f64 {
    let mut r = 2f64.powi(len.log2().floor() as i32);
    while 1.5 * r >= len {
        r /= 2.0;
    }
    while 3.0 * r < len {
        r *= 2.0;
    }
    r
}

/// The width of the legal ranges of §7.3: lengths `c·2^x` with `c` in `[1, √2)` for
/// Ruppert's diametral circles, `[1, √3)` for diametral lenses and Chew's rule (Lemma 5:
/// a midpoint's insertion radius is at least its parent's times `cos θ`, §7.3).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LegalRange {
    Sqrt2,
    Sqrt3,
}

impl LegalRange {
    pub fn upper(self) -> f64 {
        match self {
            LegalRange::Sqrt2 => std::f64::consts::SQRT_2,
            LegalRange::Sqrt3 => 3f64.sqrt(),
        }
    }
}

/// `len = c·2^x` with `c` in `[1, 2)`. A length a few units in the last place below a power
/// of two (a piece meant to be exactly `2^x`, computed in floating point) counts as `2^x`.
pub fn mantissa(len: f64) -> (f64, i32) {
    let x = len.log2().floor() as i32;
    let mut p = 2f64.powi(x);
    let mut c = len / p;
    // log2 may round across an integer.
    if c >= 2.0 {
        c /= 2.0;
        p *= 2.0;
    } else if c < 1.0 {
        c *= 2.0;
        p /= 2.0;
    }
    if c > 2.0 * (1.0 - 1e-9) {
        c = 1.0;
        p *= 2.0;
    }
    (c, p.log2().round() as i32)
}

/// Is `len` a legal subsegment length (Fig. 36)?
pub fn is_legal(len: f64, range: LegalRange) -> bool {
    mantissa(len).0 < range.upper()
}

/// The length of the first piece when a subsegment of illegal length `len` is split so that
/// both pieces are legal (§7.3's recipes), or `None` if `len` is legal (then it is bisected,
/// and bisection keeps legal lengths legal).
///
/// Circles (`[1, √2)` legal): for `c` in `[√2, 3/2)` the first piece is `√2/4 − ε`, in
/// `[3/2, 1 + √2/2)` it is `1`, in `[1 + √2/2, 2)` it is `√2/2 − ε` (times `2^x`).
/// Lenses and Chew (`[1, √3)` legal): for `c` in `[√3, 1 + √3/2)` the first piece is `1`,
/// in `[1 + √3/2, 2)` it is `√3/2 − ε`. (The paper prints the first interval's end as
/// `1 + √3/3`, which is below `√3`; `1 + √3/2` is where the second recipe starts, and with
/// it both pieces are legal, which the tests check.)
pub fn range_restricted_piece(len: f64, range: LegalRange) -> Option<f64> {
    let (c, x) = mantissa(len);
    if c < range.upper() {
        return None;
    }
    let p = 2f64.powi(x);
    let below = |v: f64| v * (1.0 - 1e-9); // "the largest number less than": a safe ε
    let c1 = match range {
        LegalRange::Sqrt2 => {
            let s = std::f64::consts::SQRT_2;
            if c < 1.5 {
                below(s / 4.0)
            } else if c < 1.0 + s / 2.0 {
                1.0
            } else {
                below(s / 2.0)
            }
        }
        LegalRange::Sqrt3 => {
            let s = 3f64.sqrt();
            if c < 1.0 + s / 2.0 {
                1.0
            } else {
                below(s / 2.0)
            }
        }
    };
    Some(c1 * p)
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn shells_split_between_a_third_and_two_thirds_at_a_power_of_two() {
        for i in 0..2000 {
            let len = 1e-3 * 1.0037f64.powi(i);
            let r = shell_distance(len);
            assert!(
                r >= len / 3.0 - 1e-15 && r <= len * 2.0 / 3.0 + 1e-15,
                "{len} {r}"
            );
            assert_eq!(r, 2f64.powi(r.log2().round() as i32));
        }
        // Ties (3·2^k, 1.5·2^k): the third nearer the apex, as Triangle.
        for (len, r) in [
            (3.0, 1.0),
            (6.0, 2.0),
            (1.5, 0.5),
            (3.0 / 1024.0, 1.0 / 1024.0),
        ] {
            assert_eq!(shell_distance(len), r, "{len}");
        }
    }

    #[test]
    fn range_restricted_pieces_are_legal() {
        for range in [LegalRange::Sqrt2, LegalRange::Sqrt3] {
            let mut illegal = 0;
            for i in 0..5000 {
                let len = 0.01 * 1.001f64.powi(i);
                match range_restricted_piece(len, range) {
                    None => assert!(is_legal(len, range)),
                    Some(a) => {
                        illegal += 1;
                        let b = len - a;
                        assert!(a > 0.0 && b > 0.0);
                        assert!(is_legal(a, range), "{range:?} {len}: {a}");
                        assert!(is_legal(b, range), "{range:?} {len}: {b}");
                        // The worst split is about 0.2357 (circles) or 0.4226 (lenses).
                        let worst = a.min(b) / len;
                        let bound = match range {
                            LegalRange::Sqrt2 => 0.235,
                            LegalRange::Sqrt3 => 0.42,
                        };
                        assert!(worst >= bound, "{range:?} {len}: {worst}");
                    }
                }
            }
            assert!(illegal > 500, "{range:?}: {illegal}");
        }
    }

    #[test]
    fn bisection_keeps_legal_lengths_legal() {
        for i in 0..3000 {
            let len = 0.01 * 1.0013f64.powi(i);
            for range in [LegalRange::Sqrt2, LegalRange::Sqrt3] {
                if is_legal(len, range) {
                    assert!(is_legal(len / 2.0, range));
                }
            }
        }
    }
}
