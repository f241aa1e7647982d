//! Divergence: the ways a step can fail, detected after every internal step and reported
//! through the FMI status and log, never as NaN outputs (docs/model.md §6).

use super::bodies::rots;
use super::{Plant, RAMP, SB, TC};
use crate::joints::euler_zyx;

/// Why a step failed. Angles in degrees, times in seconds.
#[derive(Clone, Debug, PartialEq)]
pub enum Divergence {
    /// A body's state holds NaN or infinity.
    NonFinite { body: &'static str, t: f64 },
    /// The Schur complement of the constraints is not positive definite.
    Singular { t: f64 },
    /// The joint constraints fail by more than the tolerance after the projection \[m\].
    Constraints { error: f64, t: f64 },
    /// A vessel rolls or pitches beyond `max_angle`.
    Capsize { vessel: &'static str, t: f64, roll: f64, pitch: f64, limit: f64 },
    /// The ramp turns beyond the fold angle relative to a vessel.
    FoldOver { vessel: &'static str, t: f64, roll: f64, pitch: f64, yaw: f64 },
    /// The T-Craft's bow comes within the minimum gap of the Sea Base's stern \[m\].
    Crash { t: f64, gap: f64 },
}

impl std::fmt::Display for Divergence {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Divergence::NonFinite { body, t } => {
                write!(f, "the state of the {body} is no longer finite at t = {t:.3} s")
            }
            Divergence::Singular { t } => {
                write!(f, "the constraint system became singular at t = {t:.3} s")
            }
            Divergence::Constraints { error, t } => {
                write!(f, "the joint constraints fail by {error:.3e} m at t = {t:.3} s")
            }
            Divergence::Capsize { vessel, t, roll, pitch, limit } => {
                write!(f, "the {vessel} capsizes at t = {t:.3} s (roll {roll:.1} deg, pitch {pitch:.1} deg, limit {limit:.0} deg)")
            }
            Divergence::FoldOver { vessel, t, roll, pitch, yaw } => {
                write!(f, "the ramp folds over at the {vessel} joint at t = {t:.3} s (relative roll {roll:.1}, pitch {pitch:.1}, yaw {yaw:.1} deg)")
            }
            Divergence::Crash { t, gap } => {
                write!(f, "the ships crash at t = {t:.3} s (gap {gap:.2} m)")
            }
        }
    }
}

impl std::error::Error for Divergence {}

impl Plant {
    /// Checks a plant restored from bytes before it is used: a finite state on the
    /// constraints, a sea within its bounds. `Err` says what is wrong.
    pub fn check_restored(&self) -> Result<(), String> {
        self.check().map_err(|e| e.to_string())?;
        if let Some(dbs) = &self.hydro {
            let mut n = 0;
            for db in dbs.iter() {
                db.check()?;
                n += db.states();
            }
            if self.rad.len() != n {
                return Err(format!(
                    "the plant has {} radiation states, its databases need {n}",
                    self.rad.len()
                ));
            }
        } else if !self.rad.is_empty() {
            return Err("the plant has radiation states but no hydrodynamic database".into());
        }
        self.check_derived()?;
        self.check_drift_cells()?;
        if self.point_acc.is_some_and(|(t, a)| !(t.is_finite() && a.iter().all(|x| x.is_finite())))
        {
            return Err("the plant's joint-point accelerations are not finite".into());
        }
        if self.end_length_acc.is_some_and(|(t, a)| !(t.is_finite() && a.is_finite())) {
            return Err("the plant's end-of-step ramp-length acceleration is not finite".into());
        }
        let scalars = [self.t, self.length, self.heading, self.length_rate, self.design_amplitude];
        if scalars.iter().any(|x| !x.is_finite()) || !(self.params.max_step > 0.0) {
            return Err("the plant's time, ramp length, heading or step is not finite".into());
        }
        match &self.sea {
            crate::waves::Sea::Regular => Ok(()),
            crate::waves::Sea::Saelid(s) => s.check(self.t),
            crate::waves::Sea::Spectrum(s) => {
                if s.comps.len() > crate::waves::MAX_COMPONENTS
                    || s.comps
                        .iter()
                        .any(|c| !(c.0.is_finite() && c.1.is_finite() && c.2.is_finite()))
                {
                    Err(format!(
                        "the spectrum has {} components (at most {}) or non-finite ones",
                        s.comps.len(),
                        crate::waves::MAX_COMPONENTS
                    ))
                } else if !(s.dirs.is_empty() || s.dirs.len() == s.comps.len())
                    || s.dirs.iter().any(|d| !(d.is_finite() && d.abs() <= std::f64::consts::PI))
                {
                    Err(format!(
                        "the spectrum's {} directions are neither one per component ({}) nor all in [-pi, pi]",
                        s.dirs.len(),
                        s.comps.len()
                    ))
                } else {
                    Ok(())
                }
            }
        }
    }

    pub(super) fn check(&self) -> Result<(), Divergence> {
        let t = self.t;
        let tol = self.params.tolerances;
        if self.rad.iter().any(|x| !x.is_finite()) {
            return Err(Divergence::NonFinite { body: "radiation states", t });
        }
        for (body, b) in ["Sea Base", "ramp", "T-Craft"].into_iter().zip(&self.bodies) {
            let ok = b.p.iter().chain(b.u.iter()).chain(b.w.iter()).all(|x| x.is_finite())
                && b.q.coords.iter().all(|x| x.is_finite());
            if !ok {
                return Err(Divergence::NonFinite { body, t });
            }
        }
        if !(self.constraint_error < tol.constraint_limit) {
            return Err(Divergence::Constraints { error: self.constraint_error, t });
        }
        let lim = self.params.max_angle;
        for (vessel, v) in [("Sea Base", SB), ("T-Craft", TC)] {
            let e = euler_zyx(&self.bodies[v].rot());
            if e[0].abs() > lim || e[1].abs() > lim {
                return Err(Divergence::Capsize {
                    vessel,
                    t,
                    roll: e[0].to_degrees(),
                    pitch: e[1].to_degrees(),
                    limit: lim.to_degrees(),
                });
            }
        }
        let rots = rots(&self.bodies);
        for (vessel, v) in [("T-Craft", TC), ("Sea Base", SB)] {
            let e = euler_zyx(&(rots[v].transpose() * rots[RAMP]));
            if e.iter().any(|a| a.abs() > lim.max(tol.fold_angle)) {
                return Err(Divergence::FoldOver {
                    vessel,
                    t,
                    roll: e[0].to_degrees(),
                    pitch: e[1].to_degrees(),
                    yaw: e[2].to_degrees(),
                });
            }
        }
        if self.params.detached {
            return Ok(());
        }
        // The T-Craft's bow must stay astern of the Sea Base's stern, measured along the
        // Sea Base's own x axis (so that a yaw of the whole system is no crash).
        let bow =
            self.bodies[TC].p + rots[TC] * nalgebra::Vector3::new(self.tc.p.length / 2.0, 0.0, 0.0);
        let gap = -self.sb.p.length / 2.0 - (rots[SB].transpose() * (bow - self.bodies[SB].p)).x;
        if gap < tol.min_gap {
            return Err(Divergence::Crash { t, gap });
        }
        Ok(())
    }
}
