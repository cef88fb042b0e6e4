//! The JSON of `period`: one report as an object, several as an array. (The
//! text table is the CLI's, which aligns its columns for a terminal.)

use crate::numeric::period::PeriodReport;

/// One report as an object, several as an array (the CLI prints an object
/// for a single amplitude).
pub fn json(reports: &[PeriodReport]) -> serde_json::Value {
    let value = if reports.len() == 1 {
        serde_json::to_value(&reports[0])
    } else {
        serde_json::to_value(reports)
    };
    value.unwrap_or_default()
}
