//! The regimes of the report's nonlinear headlines (docs/model.md §9), with the study
//! engine's regime tools (`cosim_study::regimes`): continuation sweeps of the wave
//! amplitude up and back down in one run (the state carried from level to level), the
//! branches and jumps they find; finite-time Lyapunov estimates, window statistics and
//! the response's power by band for the PR roll; and the headlines at 0.9× and 1.1× the
//! calibrated amplitude.

mod outputs;
mod runs;
mod study;
mod text;
mod types;

pub(crate) use outputs::*;
pub(crate) use runs::*;
pub(crate) use study::*;
pub(crate) use text::*;
pub(crate) use types::*;
