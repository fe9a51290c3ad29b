//! Files written by `dualtrack study`: `study.json` (the report), `study.md` (its table) and
//! `plots/robustness.{png,svg}` (a success-rate heat map per controller and drive), all or
//! nothing ([`OutputSet`]).

use std::path::Path;

use dualtrack_sim::montecarlo::{StudyReport, drive_label, markdown};

use crate::atomic::{self, Kind, OutputSet};
use crate::error::{CliError, Result};
use crate::heatmap::{self, HeatPanel};

/// The top-level entries of `study`'s output set.
pub const STUDY_ENTRIES: [(&str, Kind); 3] = [
    ("study.json", Kind::File),
    ("study.md", Kind::File),
    ("plots", Kind::Dir),
];

/// Refuses, before the study, an output folder that cannot take its files.
pub fn check_outputs(dir: &Path) -> Result<()> {
    atomic::check_set_target("--out", dir, &STUDY_ENTRIES)
}

/// The first `null` in a JSON tree, as a path (serde writes a non-finite number as `null`).
fn first_null(v: &serde_json::Value, at: &str) -> Option<String> {
    match v {
        serde_json::Value::Null => Some(at.to_string()),
        serde_json::Value::Array(a) => a
            .iter()
            .enumerate()
            .find_map(|(i, x)| first_null(x, &format!("{at}[{i}]"))),
        serde_json::Value::Object(o) => o
            .iter()
            .find_map(|(k, x)| first_null(x, &format!("{at}.{k}"))),
        _ => None,
    }
}

/// Writes `study.json`, `study.md` and `plots/robustness.{png,svg}` into `dir`, all or nothing
/// ([`OutputSet`]).
pub fn write(r: &StudyReport, dir: &Path) -> Result<()> {
    let path = dir.join("study.json").display().to_string();
    let fail = |source| CliError::Json {
        path: path.clone(),
        source,
    };
    // The check runs on a tree of the report; the file keeps the fields in struct order.
    let value = serde_json::to_value(r).map_err(fail)?;
    if let Some(at) = first_null(&value, "study") {
        return Err(CliError::NotFinite { path, at });
    }
    let mut json = serde_json::to_string_pretty(r).map_err(fail)?;
    json.push('\n');
    let md = markdown(r);
    let panels: Vec<HeatPanel> = r
        .stats
        .iter()
        .map(|c| HeatPanel {
            title: format!(
                "{}, drive {} ({:.0}% overall)",
                c.controller,
                drive_label(c.saturation),
                100.0 * c.success_rate
            ),
            x_label: "initial disturbance d (rad)".into(),
            y_label: "link mass factor".into(),
            x_edges: r.disturbance_edges.clone(),
            y_edges: r.mass_edges.clone(),
            values: c.cell_success.clone(),
        })
        .collect();
    let set = OutputSet::begin("--out", dir, &STUDY_ENTRIES)?;
    set.build(|set| {
        atomic::write(&set.path("study.json"), json.as_bytes())?;
        atomic::write(&set.path("study.md"), md.as_bytes())?;
        heatmap::save(
            &set.path("plots").join("robustness"),
            &format!(
                "{}: success rate (payload 0-{} kg, friction random)",
                r.scenario, 2
            ),
            &panels,
        )
    })?;
    set.commit()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_null_is_found_where_it_is() {
        let v = serde_json::json!({"a": [1.0, {"b": null}]});
        assert_eq!(first_null(&v, "x").as_deref(), Some("x.a[1].b"));
        assert_eq!(first_null(&serde_json::json!([1, "s"]), "x"), None);
    }
}
