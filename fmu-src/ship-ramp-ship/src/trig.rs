//! Sine and cosine over arrays, written so that the compiler vectorises the loop: a
//! three-part Cody–Waite reduction by π/2 and Taylor polynomials on |r| ≤ π/4, without
//! branches. The spectral sea's per-step terms (see `loads::Expansion`) use it; the result
//! agrees with the standard library's `sin_cos` to a few units in the last place.

use std::f64::consts::FRAC_2_PI;

/// π/2 split into pieces whose products with a quadrant count below 2^20 are exact
/// (each of the first two has 33 significant bits).
const PIO2_1: f64 = 1.570_796_326_734_125_6;
const PIO2_2: f64 = 6.077_100_506_303_966e-11;
const PIO2_3: f64 = 2.022_266_248_795_950_6e-21;
/// 1.5 · 2^52: adding and subtracting it rounds to the nearest integer.
const ROUNDER: f64 = 6_755_399_441_055_744.0;
/// Largest |x| the reduction handles exactly; larger arguments take the standard library.
pub const MAX_ARGUMENT: f64 = 1.0e6;

/// Taylor coefficients (−1)^k / (2k+1)! and (−1)^k / (2k)!, highest last.
const SIN: [f64; 8] = [
    1.0,
    -1.0 / 6.0,
    1.0 / 120.0,
    -1.0 / 5040.0,
    1.0 / 362_880.0,
    -1.0 / 39_916_800.0,
    1.0 / 6_227_020_800.0,
    -1.0 / 1_307_674_368_000.0,
];
const COS: [f64; 9] = [
    1.0,
    -1.0 / 2.0,
    1.0 / 24.0,
    -1.0 / 720.0,
    1.0 / 40_320.0,
    -1.0 / 3_628_800.0,
    1.0 / 479_001_600.0,
    -1.0 / 87_178_291_200.0,
    1.0 / 20_922_789_888_000.0,
];

/// (sin x, cos x) for |x| ≤ [`MAX_ARGUMENT`] without branches.
#[inline(always)]
fn kernel(x: f64) -> (f64, f64) {
    // The quadrant count n sits in the low bits of the rounded sum's mantissa.
    let sum = x * FRAC_2_PI + ROUNDER;
    let bits = sum.to_bits();
    let n = sum - ROUNDER;
    let r = ((x - n * PIO2_1) - n * PIO2_2) - n * PIO2_3;
    let r2 = r * r;
    let mut s = SIN[7];
    for c in SIN[..7].iter().rev() {
        s = s * r2 + c;
    }
    let s = s * r;
    let mut c = COS[8];
    for k in COS[..8].iter().rev() {
        c = c * r2 + k;
    }
    // Quadrant q = n mod 4: odd q swaps (s, c) → (c, s); the signs of sin and cos flip
    // for q in {2, 3} and {1, 2}. Bit masks keep the loop free of branches.
    let odd = (bits & 1).wrapping_neg();
    let (sb, cb) = (s.to_bits(), c.to_bits());
    let a = (sb & !odd) | (cb & odd);
    let b = (cb & !odd) | (sb & odd);
    let sign_s = (bits & 2) << 62;
    let sign_c = ((bits + 1) & 2) << 62;
    (f64::from_bits(a ^ sign_s), f64::from_bits(b ^ sign_c))
}

/// sin and cos of every element of `x` into `s` and `c` (all of one length).
pub fn sin_cos_into(x: &[f64], s: &mut [f64], c: &mut [f64]) {
    let n = x.len().min(s.len()).min(c.len());
    let (x, s, c) = (&x[..n], &mut s[..n], &mut c[..n]);
    if x.iter().all(|v| v.abs() <= MAX_ARGUMENT) {
        for i in 0..n {
            (s[i], c[i]) = kernel(x[i]);
        }
    } else {
        for i in 0..n {
            (s[i], c[i]) = x[i].sin_cos();
        }
    }
}

/// (sin x, cos x) of one value, with the same kernel.
pub fn sin_cos(x: f64) -> (f64, f64) {
    if x.abs() <= MAX_ARGUMENT {
        kernel(x)
    } else {
        x.sin_cos()
    }
}

/// Largest |θ| for which [`small_rotation`] is (sin θ, cos θ) to rounding.
pub const SMALL_ANGLE: f64 = 0.1;

/// (sin θ, cos θ) for |θ| ≤ [`SMALL_ANGLE`] by Taylor terms through θ⁹ and θ¹⁰: the first
/// terms left out, θ¹¹/11! and θ¹²/12!, are below 3e-19 there.
#[inline(always)]
pub fn small_rotation(t: f64) -> (f64, f64) {
    let t2 = t * t;
    let s = t
        * (1.0
            + t2 * (-1.0 / 6.0
                + t2 * (1.0 / 120.0 + t2 * (-1.0 / 5040.0 + t2 * (1.0 / 362_880.0)))));
    let c = 1.0
        + t2 * (-0.5
            + t2 * (1.0 / 24.0
                + t2 * (-1.0 / 720.0 + t2 * (1.0 / 40_320.0 + t2 * (-1.0 / 3_628_800.0)))));
    (s, c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn agrees_with_the_standard_library_over_the_range() {
        let mut worst = 0.0f64;
        let mut x = -MAX_ARGUMENT;
        let mut i = 0u64;
        while x <= MAX_ARGUMENT {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            worst = worst.max((s - s0).abs()).max((c - c0).abs());
            // An irrational stride visits every quadrant and many reductions.
            x += 0.618_033_988_749_894_9
                * (1.0 + (i % 7) as f64)
                * if x.abs() < 10.0 { 1e-3 } else { 37.0 };
            i += 1;
        }
        assert!(i > 10_000);
        assert!(worst < 4e-16, "largest difference {worst:e}");
        for &x in &[
            0.0,
            -0.0,
            1e-300,
            std::f64::consts::FRAC_PI_4,
            std::f64::consts::PI,
            -std::f64::consts::FRAC_PI_2,
            2e6,
            -3e7,
        ] {
            let ((s, c), (s0, c0)) = (sin_cos(x), x.sin_cos());
            assert!(
                (s - s0).abs() < 4e-16 && (c - c0).abs() < 4e-16,
                "x = {x}: {s} {c} vs {s0} {c0}"
            );
        }
    }

    #[test]
    fn arrays_take_the_standard_library_beyond_the_range() {
        let x = [0.3, 1.7, 2.5e6, -4.0];
        let (mut s, mut c) = ([0.0; 4], [0.0; 4]);
        sin_cos_into(&x, &mut s, &mut c);
        for i in 0..4 {
            assert!((s[i] - x[i].sin()).abs() < 4e-16 && (c[i] - x[i].cos()).abs() < 4e-16);
        }
    }

    #[test]
    fn small_rotations_are_exact_to_rounding() {
        for i in -1000..=1000 {
            let t = SMALL_ANGLE * i as f64 / 1000.0;
            let (s, c) = small_rotation(t);
            assert!((s - t.sin()).abs() < 3e-16 && (c - t.cos()).abs() < 3e-16, "θ = {t}");
        }
    }
}
