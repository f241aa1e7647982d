//! Wave (Froude–Krylov) loads on a hull: the hydrostatic spring to the moving surface,
//! integrated in closed form over the rectangular waterplane L × B (physics.md §4).

use crate::hull::{Hull, G};
use crate::waves::Field;

/// sin u / u, with S(0) = 1.
pub fn sinc(u: f64) -> f64 {
    if u.abs() < 1e-4 {
        1.0 - u * u / 6.0
    } else {
        u.sin() / u
    }
}

/// 3 (sin u − u cos u) / u³, with Φ(0) = 1.
pub fn phi(u: f64) -> f64 {
    if u.abs() < 1e-3 {
        1.0 - u * u / 10.0
    } else {
        3.0 * (u.sin() - u * u.cos()) / (u * u * u)
    }
}

/// Wave excitation of a hull whose centre is at world (x, y) with yaw ψ, for waves
/// travelling at heading β: heave force along world z [N], roll and pitch moments about
/// the body x and y axes [N m]. Signs follow physics.md §2: a wave crest under the bow
/// pushes the bow up (negative pitch moment).
pub fn excitation(h: &Hull, field: &Field, x: f64, y: f64, yaw: f64, beta: f64) -> [f64; 3] {
    let (l, b) = (h.p.length, h.beam());
    let rho_g = h.p.density * G;
    let (sb, cb) = beta.sin_cos();
    let (sr, cr) = (beta - yaw).sin_cos();
    let mut out = [0.0; 3];
    for q in field.components() {
        let k = q.k;
        let u = k * cr * l / 2.0;
        let v = k * sr * b / 2.0;
        let kappa = (-k * h.volume / h.waterplane).exp();
        let (sp, cp) = (k * (x * cb + y * sb)).sin_cos();
        let a_cos = q.c * cp + q.s * sp;
        let a_sin = q.s * cp - q.c * sp;
        let (su, sv) = (sinc(u), sinc(v));
        out[0] += rho_g * kappa * l * b * su * sv * a_cos;
        out[1] += rho_g * kappa * (l * b * b * b / 12.0) * k * sr * phi(v) * su * a_sin;
        out[2] -= rho_g * kappa * (b * l * l * l / 12.0) * k * cr * phi(u) * sv * a_sin;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hull::HullParams;
    use crate::waves::{Component, Field};

    const QUADRATURE_TOL: f64 = 1e-6; // relative (issue requirement)

    fn regular(a: f64, w: f64, t: f64) -> Field {
        let mut f = Field { n: 1, ..Field::default() };
        f.comps[0] = Component { k: w * w / G, c: a * (w * t).cos(), s: a * (w * t).sin() };
        f
    }

    /// ρ g κ ∫∫ η dA, ρ g κ ∫∫ y' η dA, −ρ g κ ∫∫ x' η dA over the waterplane in body
    /// coordinates (x', y'), by Gauss–Legendre quadrature.
    fn quadrature(h: &Hull, f: &Field, x: f64, y: f64, yaw: f64, beta: f64) -> [f64; 3] {
        // 48-point Gauss–Legendre on [-1, 1], nodes and weights computed by Newton.
        let n = 48;
        let mut nodes = vec![0.0; n];
        let mut weights = vec![0.0; n];
        for i in 0..n {
            let mut z = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            loop {
                let (mut p0, mut p1) = (1.0, 0.0);
                for j in 0..n {
                    let p2 = p1;
                    p1 = p0;
                    p0 = ((2 * j + 1) as f64 * z * p1 - j as f64 * p2) / (j + 1) as f64;
                }
                let dp = n as f64 * (z * p0 - p1) / (z * z - 1.0);
                let dz = p0 / dp;
                z -= dz;
                if dz.abs() < 1e-15 {
                    nodes[i] = z;
                    weights[i] = 2.0 / ((1.0 - z * z) * dp * dp);
                    break;
                }
            }
        }
        let (l, b) = (h.p.length, h.beam());
        let kappa = (-f.comps[0].k * h.volume / h.waterplane).exp();
        let rho_g = h.p.density * G * kappa;
        let (sy, cy) = yaw.sin_cos();
        let mut out = [0.0; 3];
        // Split the length into panels so the oscillation is resolved.
        let panels = 40;
        for p in 0..panels {
            let x0 = -l / 2.0 + l * p as f64 / panels as f64;
            let hx = l / panels as f64 / 2.0;
            for i in 0..n {
                let xb = x0 + hx * (1.0 + nodes[i]);
                for j in 0..n {
                    let yb = b / 2.0 * nodes[j];
                    let w = weights[i] * hx * weights[j] * b / 2.0;
                    let (xw, yw) = (x + cy * xb - sy * yb, y + sy * xb + cy * yb);
                    let eta = f.elevation(xw, yw, beta);
                    out[0] += rho_g * w * eta;
                    out[1] += rho_g * w * yb * eta;
                    out[2] -= rho_g * w * xb * eta;
                }
            }
        }
        out
    }

    #[test]
    fn closed_forms_agree_with_quadrature_over_the_waterplane() {
        for hp in [HullParams::sea_base(), HullParams::t_craft()] {
            let h = Hull::new(hp);
            for &(w, beta, yaw, x, y, t) in &[
                (0.714, 0.0, 0.0, -100.0, 0.0, 3.0),
                (0.714, 0.5, 0.0, -140.0, 2.0, 7.1),
                (1.1, 1.2, 0.1, 30.0, -5.0, 1.3),
                (0.5, std::f64::consts::FRAC_PI_2, -0.05, 0.0, 0.0, 11.0),
                (2.0, 0.3, 0.02, -125.0, 1.0, 0.2),
            ] {
                let f = regular(0.94, w, t);
                let c = excitation(&h, &f, x, y, yaw, beta);
                let q = quadrature(&h, &f, x, y, yaw, beta);
                // Relative to each load's own scale (its value for a crest over the whole
                // waterplane), so that loads that vanish by symmetry compare too.
                let (l, b, k) = (h.p.length, h.beam(), f.comps[0].k);
                let base = h.p.density * G * (-k * h.volume / h.waterplane).exp() * 0.94;
                let scale = [base * l * b, base * l * b.powi(3) / 12.0 * k, base * b * l.powi(3) / 12.0 * k];
                for i in 0..3 {
                    assert!(
                        (c[i] - q[i]).abs() / scale[i] < QUADRATURE_TOL,
                        "component {i}: closed form {} vs quadrature {} (w {w}, beta {beta})",
                        c[i],
                        q[i]
                    );
                }
            }
        }
    }

    #[test]
    fn head_seas_give_no_roll_and_beam_seas_no_pitch() {
        let h = Hull::new(HullParams::t_craft());
        for t in [0.0, 1.0, 2.5, 4.0] {
            let f = regular(0.94, 0.714, t);
            assert_eq!(excitation(&h, &f, -130.0, 0.0, 0.0, 0.0)[1], 0.0);
            let p = excitation(&h, &f, -130.0, 0.0, 0.0, std::f64::consts::FRAC_PI_2)[2];
            assert!(p.abs() < 1e-9 * h.c55, "{p}");
        }
    }

    #[test]
    fn long_waves_give_the_static_spring_and_the_slope_moment() {
        // k → 0: F_z → C33 η(centre), M_y → −ρ g B L³/12 · ∂η/∂x (physics.md §4).
        let h = Hull::new(HullParams::sea_base());
        let w = 0.01;
        let k = w * w / G;
        let (a, t) = (0.94, 30.0);
        let f = regular(a, w, t);
        let out = excitation(&h, &f, 0.0, 0.0, 0.0, 0.0);
        let eta = a * (w * t).cos();
        let slope = a * k * (w * t).sin();
        let rel = |x: f64, y: f64| ((x - y) / y).abs();
        assert!(rel(out[0], h.c33 * eta) < 1e-3, "{} vs {}", out[0], h.c33 * eta);
        let want = -h.p.density * G * h.beam() * h.p.length.powi(3) / 12.0 * slope;
        assert!(rel(out[2], want) < 1e-3, "{} vs {want}", out[2]);
    }

    #[test]
    fn sinc_factors_make_the_long_sea_base_barely_heave_in_a_121_m_wave() {
        let sb = Hull::new(HullParams::sea_base());
        let tc = Hull::new(HullParams::t_craft());
        let k = 0.714f64.powi(2) / G; // λ = 2π/k ≈ 121 m
        assert!((2.0 * std::f64::consts::PI / k - 121.0).abs() < 1.0);
        let sb_factor = sinc(k * sb.p.length / 2.0).abs();
        let tc_factor = sinc(k * tc.p.length / 2.0).abs();
        assert!(sb_factor < 0.2 && tc_factor > 0.8, "{sb_factor} {tc_factor}");
    }
}
