//! Issue 24 part 5: a study survives a diverging controller. On the rigid PUMA-560 the paper's
//! PD gains diverge at 1 kHz on the light wrist (`kd h / m` far above 2 on joint 6); the run
//! is recorded as diverged (time, joint) in metrics.json, metrics.md, run_info.json and the
//! plots' legends, every other run completes, and no number in the JSON is null. The same for
//! `dualtrack study`'s cases and statistics.

use dualtrack_cli::{output, study_output};
use dualtrack_sim::metrics::MetricsFile;
use dualtrack_sim::montecarlo::{self, StudyOptions};
use dualtrack_sim::robots::ModelRobot;
use dualtrack_sim::scenario::{ControllerSpec, MethodChoice, Scenario};
use dualtrack_sim::study::run_study;

/// The rigid PUMA-560 with the built-in PD, computed torque and optimal (discrete) controllers,
/// on the nominal plant, from a 0.05 rad disturbance.
fn rigid_puma_with_pd() -> (Scenario, ModelRobot) {
    let mut s = Scenario::builtin().unwrap();
    s.robot.armature = false;
    s.cost.method = MethodChoice::Discrete;
    s.plants.retain(|p| p.name == "nominal");
    s.disturbances.magnitudes = vec![0.05];
    s.disturbances.plot_magnitude = None;
    s.controllers.retain(|c| {
        !matches!(
            c,
            ControllerSpec::Feedforward { .. } | ControllerSpec::Mpc { .. }
        )
    });
    let robot = ModelRobot::from_spec(&s.robot).unwrap();
    (s, robot)
}

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("dualtrack-div-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

#[test]
fn a_diverging_controller_is_recorded_and_the_other_runs_complete() {
    let (s, robot) = rigid_puma_with_pd();
    let res = run_study(&s, &robot, false).unwrap();
    assert_eq!(res.runs.len(), 3);
    let run = |name: &str| {
        &res.runs
            .iter()
            .find(|r| r.metrics.controller == name)
            .unwrap()
            .metrics
    };
    let pd = run("pd").diverged.clone().expect("the PD run diverges");
    assert_eq!(pd.joint, 6, "{pd:?}");
    assert!(pd.t > 0.0 && pd.t < 0.01, "{pd:?}");
    assert!(run("computed_torque").diverged.is_none());
    let opt = run("optimal");
    assert!(opt.diverged.is_none());
    assert!(opt.final_position_error < 1e-6, "{opt:?}");

    let dir = tmp("run");
    output::write_all(&res, &dir).unwrap();
    let json = std::fs::read_to_string(dir.join("metrics.json")).unwrap();
    assert!(!json.contains("null"), "{json}");
    let back: MetricsFile = serde_json::from_str(&json).unwrap();
    let d = back
        .runs
        .iter()
        .find(|r| r.controller == "pd")
        .and_then(|r| r.diverged.clone())
        .unwrap();
    assert_eq!((d.t, d.joint), (pd.t, 6));
    let info: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("run_info.json")).unwrap()).unwrap();
    assert_eq!(info["diverged_runs"], 1);
    let line = format!("diverged at t = {} s, joint 6", pd.t);
    let md = std::fs::read_to_string(dir.join("metrics.md")).unwrap();
    assert!(
        md.contains(&format!("| pd | nominal | 0.05 | {line}")),
        "{md}"
    );
    for plot in ["position", "error_norm"] {
        let svg = std::fs::read_to_string(dir.join("plots").join(format!("{plot}.svg"))).unwrap();
        assert!(svg.contains(&format!("pd ({line})")), "{plot}.svg");
    }
    // The diverged run's time series ends at the last tick before the divergence.
    let csv = std::fs::read_to_string(dir.join("timeseries/nominal_d0.05_pd.csv")).unwrap();
    let rows = csv.lines().count() - 1;
    assert_eq!(rows, (pd.t * 1000.0).floor() as usize + 1, "{csv}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_monte_carlo_study_counts_diverged_cases_without_null() {
    let (s, robot) = rigid_puma_with_pd();
    let opts = StudyOptions {
        samples: 2,
        disturbance_cells: 1,
        mass_cells: 1,
        max_disturbance: 0.1,
        max_mass_error: 0.05,
        max_payload: 0.1,
        progress: false,
        ..StudyOptions::default()
    };
    let report = montecarlo::run(&s, &robot, &opts).unwrap();
    let stats = |name: &str| {
        report
            .stats
            .iter()
            .find(|c| c.controller == name && !c.saturation)
            .unwrap()
    };
    assert_eq!(stats("pd").diverged, 2);
    assert_eq!(stats("pd").median_final_error, None);
    assert_eq!(stats("optimal").diverged, 0);
    assert!(
        stats("optimal")
            .median_final_error
            .is_some_and(f64::is_finite)
    );
    // With the linear drive (the clipping one bounds the torque of the light wrist).
    for o in report
        .outcomes
        .iter()
        .filter(|o| o.controller == "pd" && !o.saturation)
    {
        let d = o.diverged.as_ref().unwrap();
        assert_eq!(d.joint, 6);
        assert!(o.final_position_error.is_none() && !o.success);
    }
    let dir = tmp("study");
    study_output::write(&report, &dir).unwrap();
    let json = std::fs::read_to_string(dir.join("study.json")).unwrap();
    assert!(!json.contains("null"), "{json}");
    assert!(json.contains("\"diverged\""));
    let md = std::fs::read_to_string(dir.join("study.md")).unwrap();
    assert!(md.contains("| diverged |"), "{md}");
    let _ = std::fs::remove_dir_all(&dir);
}
