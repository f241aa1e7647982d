//! What the report is written from: every study's result.

use crate::studies::{AbsorberEs, DiagRow, EsResult, FinsResult, PassiveRow, SeaChoice};

/// "matches" within this relative difference (issue: 25 %).
pub(crate) const MATCH_TOL: f64 = 0.25;

/// Everything the studies produced.
pub struct Studies {
    pub sea: SeaChoice,
    pub es: EsResult,
    pub es_half_hs: EsResult,
    pub passive: Vec<PassiveRow>,
    pub passive_half_hs: Vec<PassiveRow>,
    pub diagnosis: Vec<DiagRow>,
    pub fins: FinsResult,
    pub absorber: AbsorberEs,
    pub hydro: crate::hydro::HydroStudy,
    pub frequency: crate::frequency::FrequencyStudy,
    pub regimes: crate::regimes::RegimesStudy,
    /// The 3-D replays of the runs the report discusses.
    pub replays: Vec<crate::replays::ReplayRun>,
    pub times: Vec<(&'static str, f64)>,
}

impl Studies {
    pub(crate) fn row<'a>(rows: &'a [PassiveRow], case: &str, arr: &str) -> Option<&'a PassiveRow> {
        rows.iter().find(|r| r.case == case && r.absorbers == arr)
    }
    pub(crate) fn p(&self, case: &str, arr: &str) -> Option<&PassiveRow> {
        Self::row(&self.passive, case, arr)
    }
    pub(crate) fn h(&self, case: &str, arr: &str) -> Option<&PassiveRow> {
        Self::row(&self.passive_half_hs, case, arr)
    }
    pub(crate) fn diag(&self, case: &str) -> impl Iterator<Item = &DiagRow> {
        let c = case.to_string();
        self.diagnosis.iter().filter(move |d| d.case == c)
    }
}
