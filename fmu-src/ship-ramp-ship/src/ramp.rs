//! The ramp plate and the rate-limited first-order actuators of ramp length and heading
//! (docs/model.md §5).

use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RampParams {
    /// Width \[m\].
    pub width: f64,
    /// Mass per metre of length [kg/m].
    pub mass_per_length: f64,
    /// Thickness \[m\].
    pub thickness: f64,
}

impl Default for RampParams {
    fn default() -> Self {
        RampParams { width: 6.0, mass_per_length: 2000.0, thickness: 0.5 }
    }
}

impl RampParams {
    /// Mass \[kg\] and principal inertia about the centre (I_x, I_y, I_z) [kg m²] of a
    /// uniform plate of length `r` along its x axis.
    pub fn mass_inertia(&self, r: f64) -> (f64, [f64; 3]) {
        let m = self.mass_per_length * r;
        let (w, t) = (self.width, self.thickness);
        (m, [m * (w * w + t * t) / 12.0, m * (r * r + t * t) / 12.0, m * (r * r + w * w) / 12.0])
    }
}

/// ẋ = clamp((x_cmd − x)/τ, ±v_max), with x_cmd held within [min, max].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Actuator {
    pub tau: f64,
    pub max_rate: f64,
    pub min: f64,
    pub max: f64,
}

impl Actuator {
    /// Exact solution after `dt` from `x0` toward `cmd`: (x, ẋ, ẍ).
    pub fn advance(&self, x0: f64, cmd: f64, dt: f64) -> (f64, f64, f64) {
        let cmd = cmd.clamp(self.min, self.max);
        let e0 = cmd - x0;
        let sgn = e0.signum();
        let band = self.max_rate * self.tau;
        if e0.abs() > band {
            // Rate-limited until the error falls to v_max·τ, then exponential.
            let t1 = (e0.abs() - band) / self.max_rate;
            if dt <= t1 {
                return (x0 + sgn * self.max_rate * dt, sgn * self.max_rate, 0.0);
            }
            let e = sgn * band * (-(dt - t1) / self.tau).exp();
            return (cmd - e, e / self.tau, -e / (self.tau * self.tau));
        }
        let e = e0 * (-dt / self.tau).exp();
        (cmd - e, e / self.tau, -e / (self.tau * self.tau))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn actuator_is_rate_limited_then_first_order_and_continuous() {
        let a = Actuator { tau: 5.0, max_rate: 0.5, min: 2.0, max: 30.0 };
        // 10 m away: 0.5 m/s until 2.5 m remain (after 15 s), then e^{-t/5}.
        let (x, v, _) = a.advance(5.0, 15.0, 10.0);
        assert!((x - 10.0).abs() < 1e-12 && (v - 0.5).abs() < 1e-12);
        let (x, v, _) = a.advance(5.0, 15.0, 15.0 + 5.0);
        assert!((x - (15.0 - 2.5 * (-1f64).exp())).abs() < 1e-12, "{x}");
        assert!(v <= 0.5);
        // Composition: two half steps equal one step.
        let (x1, _, _) = a.advance(5.0, 15.0, 9.0);
        let (x2, _, _) = a.advance(x1, 15.0, 9.0);
        let (x3, _, _) = a.advance(5.0, 15.0, 18.0);
        assert!((x2 - x3).abs() < 1e-12);
        // Commands beyond the range are held at the range.
        assert!(a.advance(29.0, 100.0, 1e4).0 <= 30.0);
    }

    #[test]
    fn plate_inertia() {
        let (m, i) = RampParams::default().mass_inertia(10.0);
        assert_eq!(m, 20_000.0);
        assert!((i[1] - 20_000.0 * (100.0 + 0.25) / 12.0).abs() < 1e-9);
    }
}
