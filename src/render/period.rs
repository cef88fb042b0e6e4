//! The result of `period`: small-angle and exact periods, for a terminal
//! and as JSON.

use crate::numeric::period::PeriodReport;
use crate::ode::steps::significant;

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

/// The table for a terminal. `g_is_default` adds a note that g was not
/// given.
pub fn text(reports: &[PeriodReport], length: f64, g: f64, g_is_default: bool) -> String {
    let g_note = if g_is_default {
        " (default; set it with --g)"
    } else {
        ""
    };
    let mut out = format!("l = {length}, g = {g}{g_note}\n");
    out.push_str(&format!(
        "{:>14}  {:>16}  {:>16}  {:>12}\n",
        "amplitude α", "small-angle T", "exact T", "difference"
    ));
    for r in reports {
        out.push_str(&format!(
            "{:>14}  {:>16}  {:>16}  {:>11.6}%\n",
            significant(r.amplitude),
            significant(r.small_angle),
            significant(r.exact),
            r.relative_difference * 100.0
        ));
    }
    out
}
