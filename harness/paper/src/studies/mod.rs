//! The paper's studies (Krstic et al.): the calibrated sea, extremum seeking (§3), passive
//! absorbers (§4), the runs that isolate the causes of the PR roll and PRY yaw, fins (§5)
//! over several seeds, and extremum seeking on the absorbers (the paper's future work).

mod absorber;
mod es;
mod fin_runs;
mod passive_rows;
mod sea;

pub(crate) use absorber::*;
pub(crate) use es::*;
pub(crate) use fin_runs::*;
pub(crate) use passive_rows::*;
pub(crate) use sea::*;
