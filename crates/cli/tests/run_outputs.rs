//! `dualtrack run`'s output set on a two-joint study of closed-form pendulums: every file is
//! there (metrics, one CSV per run with a row per tick, every figure as PNG and SVG), and no
//! temporary file is left behind.

use dualtrack_cli::output;
use dualtrack_sim::metrics::MetricsFile;
use dualtrack_sim::scenario::Scenario;
use dualtrack_sim::study::run_study;
use dualtrack_sim::testing::{TWO_JOINTS, TwoPendulums};

#[test]
fn a_study_writes_every_output() {
    let s = Scenario::from_toml(TWO_JOINTS).unwrap();
    let res = run_study(&s, &TwoPendulums, false).unwrap();
    assert_eq!(res.runs.len(), 2 * 2 * 4);
    let dir = std::env::temp_dir().join(format!("dualtrack-study-{}", std::process::id()));
    output::write_all(&res, &dir).unwrap();
    let text = std::fs::read_to_string(dir.join("metrics.json")).unwrap();
    let back: MetricsFile = serde_json::from_str(&text).unwrap();
    assert_eq!(back.runs.len(), 16);
    for f in ["position", "velocity", "torque", "error_norm", "gains_k1"] {
        assert!(dir.join("plots").join(format!("{f}.png")).is_file(), "{f}");
        assert!(dir.join("plots").join(format!("{f}.svg")).is_file(), "{f}");
    }
    let csv = std::fs::read_to_string(dir.join("timeseries/nominal_d0.3_opt.csv")).unwrap();
    assert!(csv.starts_with("t,q1,q2,qd1,qd2,q_des1"));
    assert_eq!(csv.lines().count(), 1 + 201);
    // No temporary files are left behind.
    let leftovers = std::fs::read_dir(dir.join("plots"))
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .file_name()
                .to_string_lossy()
                .starts_with(".tmp")
        })
        .count();
    assert_eq!(leftovers, 0);
    if std::env::var_os("DUALTRACK_KEEP_TEST_OUTPUT").is_none() {
        let _ = std::fs::remove_dir_all(&dir);
    }
}
