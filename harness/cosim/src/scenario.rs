//! Scenarios: timed events on any instance's Real variable, as modifiers between the FMUs
//! (libcosim's semantics): a modifier on an output changes the value every reader sees
//! (connections and the recorded columns; the FMU itself goes on as before, a sensor fault),
//! a modifier on an input changes the value its connection sets (an input no connection
//! feeds is modified from its value when the event fires). An event takes effect at the
//! first communication point at or after its time: an input is modified from the step that
//! starts there, an output from the values read at that step's end (which the recorded row
//! and the next step's connections see), as libcosim's scenario manager does; it lasts
//! until a `reset` event on the same variable or the scenario's `end` (libcosim's JSON
//! scenarios without an end stop one step after their last event, as libcosim stops them).
//!
//! Actions: `override` (`set`, the same: the value), `bias` (+ value), `scale` (× value),
//! `ramp` (from the value at the event to `value` over `duration` seconds, then held),
//! `stuck` (the value at the event, held), `drop` (0), `noise` (+ a normal deviate of
//! standard deviation `sigma` per communication step, from `seed`), `reset`.
//!
//! Files: TOML with `[[event]]` tables (`time`, `instance`, `variable`, `action`, `value`,
//! `duration`, `sigma`, `seed`) and an optional `end`; or libcosim's JSON scenario
//! (`events` with `time`, `model`, `variable`, `action` of override, bias or reset, and
//! `value`; `defaults` for those keys; `end`), read as libcosim reads it.

use crate::error::{io, Error, Result};
use serde::Deserialize;
use std::path::Path;

/// What an event does to its variable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Action {
    /// The value, whatever the original.
    Override(f64),
    /// The original plus the value.
    Bias(f64),
    /// The original times the value.
    Scale(f64),
    /// From the value at the event to `to` over `duration` seconds, then `to`.
    Ramp {
        /// The value reached.
        to: f64,
        /// The time it takes \[s\].
        duration: f64,
    },
    /// The value at the event, held.
    Stuck,
    /// The original plus a normal deviate of standard deviation `sigma` each step.
    Noise {
        /// The standard deviation.
        sigma: f64,
        /// The random sequence's seed.
        seed: u64,
    },
    /// Removes the variable's modifier.
    Reset,
}

/// One timed event.
#[derive(Debug, Clone, PartialEq)]
pub struct Event {
    /// When it takes effect \[s\] (at the first communication point at or after it).
    pub time: f64,
    /// The instance.
    pub instance: String,
    /// The variable (a Real input or output).
    pub variable: String,
    /// What it does.
    pub action: Action,
}

/// A scenario: events in time order, and when every modifier ends.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Scenario {
    /// The events, sorted by time (stable: events at one time apply in file order).
    pub events: Vec<Event>,
    /// From this time on, once no event is left, every modifier is removed (libcosim's
    /// `end`).
    pub end: Option<f64>,
    /// Without an end, the modifiers are removed at the first communication point after
    /// the last event fired, as libcosim ends its scenarios (its JSON files); rampsim's
    /// own scenarios keep them to the end of the run.
    pub ends_after_last_event: bool,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TomlFile {
    #[serde(default)]
    end: Option<f64>,
    #[serde(default)]
    event: Vec<TomlEvent>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TomlEvent {
    time: f64,
    instance: String,
    variable: String,
    action: String,
    #[serde(default)]
    value: Option<f64>,
    #[serde(default)]
    duration: Option<f64>,
    #[serde(default)]
    sigma: Option<f64>,
    #[serde(default)]
    seed: Option<u64>,
}

/// The longest scenario file read.
const MAX_FILE: u64 = 64 << 20;

impl Scenario {
    /// Reads a scenario file: TOML, or libcosim's JSON (by the file's extension).
    pub fn read(path: &Path) -> Result<Self> {
        let text = fmi_import::archive::read_text(path, MAX_FILE, "scenario file")
            .map_err(io(format!("reading {}", path.display())))?;
        let bad = |msg: String| Error::System(format!("{}: {msg}", path.display()));
        let ext = path.extension().map(|e| e.to_string_lossy().to_lowercase()).unwrap_or_default();
        let mut s = match ext.as_str() {
            "json" => Self::from_libcosim_json(&text).map_err(bad)?,
            "yaml" | "yml" => {
                return Err(bad(
                    "a YAML scenario: rampsim reads libcosim's scenarios as JSON (the same keys) or its own TOML".into(),
                ))
            }
            _ => Self::from_toml(&text).map_err(bad)?,
        };
        s.check().map_err(bad)?;
        s.events.sort_by(|a, b| a.time.total_cmp(&b.time));
        Ok(s)
    }

    fn from_toml(text: &str) -> std::result::Result<Self, String> {
        let f: TomlFile = toml::from_str(text).map_err(|e| e.to_string())?;
        let mut events = Vec::new();
        for (k, e) in f.event.into_iter().enumerate() {
            let at = format!("event {} ({}.{} at t = {})", k + 1, e.instance, e.variable, e.time);
            let value = |what: &str| {
                e.value.ok_or_else(|| format!("{at}: action \"{what}\" needs a value"))
            };
            let action = match e.action.trim().to_ascii_lowercase().as_str() {
                "override" | "set" => Action::Override(value("override")?),
                "bias" => Action::Bias(value("bias")?),
                "scale" => Action::Scale(value("scale")?),
                "ramp" => Action::Ramp {
                    to: value("ramp")?,
                    duration: e
                        .duration
                        .ok_or_else(|| format!("{at}: action \"ramp\" needs a duration"))?,
                },
                "stuck" => Action::Stuck,
                "drop" => Action::Override(0.0),
                "noise" => Action::Noise {
                    sigma: e.sigma.ok_or_else(|| format!("{at}: action \"noise\" needs a sigma"))?,
                    seed: e.seed.unwrap_or(1),
                },
                "reset" => Action::Reset,
                other => {
                    return Err(format!(
                        "{at}: action \"{other}\" is none of override, set, bias, scale, ramp, stuck, drop, noise, reset"
                    ))
                }
            };
            events.push(Event { time: e.time, instance: e.instance, variable: e.variable, action });
        }
        Ok(Scenario { events, end: f.end, ends_after_last_event: false })
    }

    /// libcosim's scenario: `events` (`time`, `model`, `variable`, `action`, `value`, each
    /// but the time also from `defaults`) and `end`.
    pub fn from_libcosim_json(text: &str) -> std::result::Result<Self, String> {
        let j: serde_json::Value = serde_json::from_str(text).map_err(|e| e.to_string())?;
        let defaults = j.get("defaults");
        let key = |e: &serde_json::Value, k: &str| -> Option<serde_json::Value> {
            e.get(k).or_else(|| defaults.and_then(|d| d.get(k))).cloned()
        };
        let text_of =
            |e: &serde_json::Value, k: &str, n: usize| -> std::result::Result<String, String> {
                key(e, k)
                    .and_then(|v| v.as_str().map(str::to_string))
                    .ok_or_else(|| format!("event {n}: no \"{k}\" (in the event or the defaults)"))
            };
        let mut events = Vec::new();
        let list = j.get("events").and_then(|e| e.as_array()).ok_or("no \"events\" list")?;
        for (k, e) in list.iter().enumerate() {
            let n = k + 1;
            let time = e
                .get("time")
                .and_then(|t| t.as_f64())
                .ok_or_else(|| format!("event {n}: no numeric \"time\""))?;
            let action = text_of(e, "action", n)?;
            let value = || {
                key(e, "value").and_then(|v| v.as_f64()).ok_or_else(|| {
                    format!("event {n}: action \"{action}\" needs a numeric \"value\"")
                })
            };
            let action = match action.as_str() {
                "override" => Action::Override(value()?),
                "bias" => Action::Bias(value()?),
                "reset" => Action::Reset,
                other => {
                    return Err(format!(
                    "event {n}: action \"{other}\" is none of override, bias, reset (libcosim's)"
                ))
                }
            };
            events.push(Event {
                time,
                instance: text_of(e, "model", n)?,
                variable: text_of(e, "variable", n)?,
                action,
            });
        }
        let end = j.get("end").and_then(|v| v.as_f64());
        Ok(Scenario { events, end, ends_after_last_event: true })
    }

    fn check(&self) -> std::result::Result<(), String> {
        const MAX_EVENTS: usize = 1_000_000;
        if self.events.len() > MAX_EVENTS {
            return Err(format!("{} events: more than {MAX_EVENTS}", self.events.len()));
        }
        for (k, e) in self.events.iter().enumerate() {
            let at = format!("event {} ({}.{})", k + 1, e.instance, e.variable);
            if !e.time.is_finite() {
                return Err(format!("{at}: time {} is not a finite number", e.time));
            }
            let finite = |x: f64, what: &str| {
                if x.is_finite() {
                    Ok(())
                } else {
                    Err(format!("{at}: {what} {x} is not a finite number"))
                }
            };
            match e.action {
                Action::Override(v) | Action::Bias(v) | Action::Scale(v) => finite(v, "value")?,
                Action::Ramp { to, duration } => {
                    finite(to, "value")?;
                    if !(duration.is_finite() && duration > 0.0) {
                        return Err(format!(
                            "{at}: ramp duration {duration} is not a positive number"
                        ));
                    }
                }
                Action::Noise { sigma, .. } => {
                    if !(sigma.is_finite() && sigma >= 0.0) {
                        return Err(format!("{at}: noise sigma {sigma} is not a number >= 0"));
                    }
                }
                Action::Stuck | Action::Reset => {}
            }
        }
        if let Some(t) = self.end.filter(|t| !t.is_finite()) {
            return Err(format!("end {t} is not a finite number"));
        }
        Ok(())
    }
}

/// A modifier in force: its action and what it holds.
#[derive(Debug, Clone)]
pub(crate) struct Modifier {
    action: Action,
    /// When it took effect, and the variable's value then.
    t0: f64,
    v0: f64,
    /// The noise's random state.
    rng: u64,
}

impl Modifier {
    pub(crate) fn new(action: Action, t0: f64, v0: f64) -> Self {
        let rng = match action {
            Action::Noise { seed, .. } => seed ^ 0x9e37_79b9_7f4a_7c15,
            _ => 0,
        };
        Modifier { action, t0, v0, rng }
    }

    /// SplitMix64: the next uniform deviate in (0, 1).
    fn uniform(&mut self) -> f64 {
        self.rng = self.rng.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.rng;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        ((z >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    /// The modified value of `x` at time `t`; `fresh` draws a new noise deviate (once per
    /// communication step and variable).
    pub(crate) fn apply(&mut self, x: f64, t: f64, fresh: bool) -> f64 {
        match self.action {
            Action::Override(v) => v,
            Action::Bias(b) => x + b,
            Action::Scale(k) => x * k,
            Action::Ramp { to, duration } => {
                let f = ((t - self.t0) / duration).clamp(0.0, 1.0);
                self.v0 + (to - self.v0) * f
            }
            Action::Stuck => self.v0,
            Action::Noise { sigma, .. } => {
                if fresh {
                    // Box–Muller: one normal deviate from two uniform ones.
                    let (u1, u2) = (self.uniform(), self.uniform());
                    self.v0 =
                        sigma * (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos();
                }
                x + self.v0
            }
            Action::Reset => x,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn toml_and_libcosim_json_scenarios_read_to_events_in_time_order() {
        let s = Scenario::from_toml(
            r#"end = 100.0
[[event]]
time = 30.0
instance = "lqr"
variable = "fin.torque"
action = "stuck"
[[event]]
time = 10.0
instance = "plant"
variable = "cmd.heading"
action = "ramp"
value = 1.0
duration = 5.0
"#,
        )
        .unwrap();
        assert_eq!(s.events.len(), 2);
        assert_eq!(s.events[1].action, Action::Ramp { to: 1.0, duration: 5.0 });
        let j = Scenario::from_libcosim_json(
            r#"{"defaults": {"model": "a", "variable": "u", "action": "override"},
                "events": [{"time": 1.0, "value": 2.0}, {"time": 2.0, "action": "bias", "value": -1}],
                "end": 5.0}"#,
        )
        .unwrap();
        assert_eq!(
            j.events[0],
            Event {
                time: 1.0,
                instance: "a".into(),
                variable: "u".into(),
                action: Action::Override(2.0)
            }
        );
        assert_eq!(j.events[1].action, Action::Bias(-1.0));
        assert_eq!(j.end, Some(5.0));
        let e = Scenario::from_toml(
            "[[event]]\ntime = 1.0\ninstance = \"a\"\nvariable = \"u\"\naction = \"wobble\"\n",
        )
        .unwrap_err();
        assert!(e.contains("action \"wobble\" is none of"), "{e}");
        let e = Scenario::from_toml(
            "[[event]]\ntime = 1.0\ninstance = \"a\"\nvariable = \"u\"\naction = \"bias\"\n",
        )
        .unwrap_err();
        assert!(e.contains("action \"bias\" needs a value"), "{e}");
        let bad = Scenario {
            events: vec![Event {
                time: f64::NAN,
                instance: "a".into(),
                variable: "u".into(),
                action: Action::Stuck,
            }],
            ..Default::default()
        };
        assert!(bad.check().unwrap_err().contains("time NaN is not a finite number"));
    }

    #[test]
    fn modifiers_compute_what_their_actions_say() {
        let mut ramp = Modifier::new(Action::Ramp { to: 3.0, duration: 2.0 }, 10.0, 1.0);
        assert_eq!(
            [ramp.apply(9.0, 10.0, true), ramp.apply(9.0, 11.0, true), ramp.apply(9.0, 20.0, true)],
            [1.0, 2.0, 3.0]
        );
        let mut stuck = Modifier::new(Action::Stuck, 0.0, 0.25);
        assert_eq!(stuck.apply(7.0, 5.0, true), 0.25);
        let mut noise = Modifier::new(Action::Noise { sigma: 2.0, seed: 7 }, 0.0, 0.0);
        let draws: Vec<f64> = (0..20000).map(|_| noise.apply(1.0, 0.0, true) - 1.0).collect();
        let mean = draws.iter().sum::<f64>() / draws.len() as f64;
        let sd =
            (draws.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / draws.len() as f64).sqrt();
        assert!(mean.abs() < 0.05 && (sd - 2.0).abs() < 0.05, "{mean} {sd}");
        // The same deviate until a new step asks for another; the same seed, the same run.
        let held = noise.apply(1.0, 0.0, false);
        assert_eq!(held, noise.apply(1.0, 0.0, false));
        let mut again = Modifier::new(Action::Noise { sigma: 2.0, seed: 7 }, 0.0, 0.0);
        assert_eq!(again.apply(1.0, 0.0, true) - 1.0, draws[0]);
    }
}
