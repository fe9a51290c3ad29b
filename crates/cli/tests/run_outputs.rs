//! `dualtrack run`'s output set on a two-joint study of closed-form pendulums: every file is
//! there (metrics, one CSV per run with a row per tick, every figure as PNG and SVG), and no
//! temporary file is left behind.

use std::sync::Arc;

use dualtrack_cli::output;
use dualtrack_sim::Result;
use dualtrack_sim::controller::ConstantGains;
use dualtrack_sim::metrics::MetricsFile;
use dualtrack_sim::nominal::Nominal;
use dualtrack_sim::provider::{OptimalGains, RobotProvider};
use dualtrack_sim::robot::{Pendulums, RobotDynamics};
use dualtrack_sim::scenario::{PlantSpec, Scenario};
use dualtrack_sim::study::run_study;

struct TwoPendulums;

impl RobotProvider for TwoPendulums {
    fn dof(&self) -> usize {
        2
    }
    fn position_limits(&self) -> Vec<(f64, f64)> {
        vec![(-3.0, 3.0); 2]
    }
    fn torque_limits(&self) -> Vec<f64> {
        vec![20.0, 20.0]
    }
    fn control_model(&self) -> Result<Box<dyn RobotDynamics>> {
        Ok(Box::new(Pendulums {
            m: vec![1.0, 0.5],
            b: vec![0.0, 0.0],
            k: vec![2.0, 1.0],
            limits: self.torque_limits(),
        }))
    }
    fn plant(&self, spec: &PlantSpec) -> Result<Box<dyn RobotDynamics>> {
        let f = if spec.friction { 0.3 } else { 0.0 };
        Ok(Box::new(Pendulums {
            m: vec![spec.mass_scale, 0.5 * spec.mass_scale],
            b: vec![f, f],
            k: vec![2.0 * spec.mass_scale, spec.mass_scale],
            limits: self.torque_limits(),
        }))
    }
    fn optimal_gains(&self, _s: &Scenario, _n: &Nominal) -> Result<OptimalGains> {
        let k = vec![60.0, 0.0, 12.0, 0.0, 0.0, 30.0, 0.0, 6.0];
        Ok(OptimalGains {
            gains: Arc::new(ConstantGains { k, m: 2 }),
            wall_time: 0.0,
            method: None,
            note: None,
        })
    }
}

const TWO_JOINTS: &str = r#"
name = "two_pendulums"
[robot]
name = "test"
[trajectory]
q0 = [0.0, 0.5]
qf = [1.0, -0.5]
tf = 1.0
[timing]
rate_hz = 200.0
substeps = 4
[cost]
q_diag = [1.0, 1.0, 1.0, 1.0]
r_diag = [1.0, 1.0]
[disturbances]
magnitudes = [0.1, 0.3]
direction = [1.0, -1.0]
[[plants]]
name = "nominal"
[[plants]]
name = "friction"
friction = true
[[controllers]]
kind = "feedforward"
name = "ff"
[[controllers]]
kind = "pd"
name = "pd"
kp = [60.0, 30.0]
kd = [12.0, 6.0]
[[controllers]]
kind = "computed_torque"
name = "ct"
omega = [8.0, 8.0]
zeta = [1.0, 1.0]
[[controllers]]
kind = "optimal"
name = "opt"
"#;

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
