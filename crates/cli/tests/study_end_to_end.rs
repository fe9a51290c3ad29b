//! End to end: a shortened PUMA-560 scenario (the paper's, with tf = 0.5 s and fewer cases)
//! through nominal, dual-number linearization, sweep, closed loop and every output file.
//! Asserts convergence of the optimal controller and the outputs' schema.

use std::collections::BTreeSet;

use dualtrack_cli::output;
use dualtrack_sim::robots::ModelRobot;
use dualtrack_sim::scenario::{ControllerSpec, Scenario};
use dualtrack_sim::study::run_study;
use serde_json::Value;

fn short_scenario() -> Scenario {
    let mut s = Scenario::builtin().unwrap();
    s.name = "puma560_short".into();
    s.trajectory.tf = 0.5;
    s.timing.substeps = 4;
    s.disturbances.magnitudes = vec![0.05, 0.2];
    s.disturbances.plot_magnitude = Some(0.2);
    s.plants.truncate(1); // nominal
    s.controllers.retain(|c| {
        matches!(
            c,
            ControllerSpec::Pd { .. } | ControllerSpec::Optimal { .. }
        )
    });
    s
}

#[test]
fn short_study_converges_and_writes_every_output() {
    let s = short_scenario();
    let robot = ModelRobot::from_spec(&s.robot).unwrap();
    let res = run_study(&s, &robot, false).unwrap();
    assert_eq!(res.runs.len(), 2 * 2);
    for r in &res.runs {
        let m = &r.metrics;
        let peak = m.peak_torque_ratio.iter().cloned().fold(0.0, f64::max);
        eprintln!(
            "{} d={} final q err {:e} qd err {:e} peak {peak}",
            m.controller, m.disturbance, m.final_position_error, m.final_velocity_error
        );
        if m.controller == "optimal" {
            // The terminal constraint is met on the nominal plant, within the torque limits.
            assert!(m.final_position_error < 1e-6, "{m:?}");
            assert!(m.final_velocity_error < 1e-4, "{m:?}");
            assert!(peak < 1.0, "{m:?}");
            assert!(
                m.max_position_error <= m.disturbance * (1.0 + 1e-12),
                "{m:?}"
            );
        }
        assert!(m.rms_position_error < m.disturbance, "{m:?}");
        assert_eq!(m.saturated_samples, 0);
        assert!(m.effort > 0.0);
    }

    let dir = std::env::temp_dir().join(format!("dualtrack-e2e-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    output::write_all(&res, &dir).unwrap();

    // metrics.json: exactly the documented schema.
    let v: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("metrics.json")).unwrap()).unwrap();
    let top: BTreeSet<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
    assert_eq!(top, BTreeSet::from(["runs"]));
    let expected: BTreeSet<&str> = BTreeSet::from([
        "controller",
        "plant",
        "disturbance",
        "rms_position_error",
        "max_position_error",
        "final_position_error",
        "final_velocity_error",
        "peak_torque_ratio",
        "saturated_samples",
        "effort",
    ]);
    let runs = v["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 4);
    for r in runs {
        let keys: BTreeSet<&str> = r.as_object().unwrap().keys().map(String::as_str).collect();
        assert_eq!(keys, expected);
        assert_eq!(r["peak_torque_ratio"].as_array().unwrap().len(), 6);
        assert!(r["saturated_samples"].is_u64());
        for k in [
            "disturbance",
            "rms_position_error",
            "effort",
            "final_position_error",
        ] {
            assert!(r[k].as_f64().unwrap().is_finite(), "{k}");
        }
    }
    let md = std::fs::read_to_string(dir.join("metrics.md")).unwrap();
    assert!(md.contains("| controller | plant |") && md.contains("optimal"));
    for f in ["position", "velocity", "torque", "error_norm", "gains_k1"] {
        let png = std::fs::read(dir.join("plots").join(format!("{f}.png"))).unwrap();
        assert_eq!(&png[1..4], b"PNG", "{f}");
        let svg = std::fs::read_to_string(dir.join("plots").join(format!("{f}.svg"))).unwrap();
        assert!(svg.contains("t (s)"), "{f}: axis label missing");
    }
    let csv = std::fs::read_to_string(dir.join("timeseries/nominal_d0.2_optimal.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(header.starts_with("t,q1,q2,q3,q4,q5,q6,qd1") && header.ends_with("tau0_6"));
    assert_eq!(header.split(',').count(), 1 + 6 * 6);
    let gains = std::fs::read_to_string(dir.join("timeseries/gains_K1.csv")).unwrap();
    assert_eq!(gains.lines().next().unwrap().split(',').count(), 1 + 6 * 12);
    let info: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("run_info.json")).unwrap()).unwrap();
    assert!(info["precompute_wall_time"].as_f64().unwrap() > 0.0);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn discrete_sweep_gains_also_meet_the_terminal_constraint() {
    let mut s = short_scenario();
    s.cost.method = dualtrack_sim::scenario::MethodChoice::Discrete;
    s.disturbances.magnitudes = vec![0.2];
    s.controllers
        .retain(|c| matches!(c, ControllerSpec::Optimal { .. }));
    let robot = ModelRobot::from_spec(&s.robot).unwrap();
    let res = run_study(&s, &robot, false).unwrap();
    let m = &res.runs[0].metrics;
    assert!(m.final_position_error < 1e-6, "{m:?}");
    assert!(m.peak_torque_ratio.iter().all(|p| *p < 1.0), "{m:?}");
}
