//! The box-DDP MPC controller (issue 26) on `scenarios/puma560_limits.toml`'s hardest case:
//! the plant with friction, 20 % heavier links and a 1.5 kg payload, the start 1 rad off, the
//! drive clipping at the limits. It must stay inside the torque limits at every tick (no
//! saturated sample, peak ratio at most 1) and end within 1e-3 rad of qf.

use dualtrack_sim::robots::ModelRobot;
use dualtrack_sim::scenario::Scenario;
use dualtrack_sim::study::run_study;

#[test]
fn mpc_within_limits_reaches_the_target_under_model_error() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/puma560_limits.toml"
    );
    let mut s = Scenario::from_file(std::path::Path::new(path)).unwrap();
    s.plants.retain(|p| p.name == "all_errors");
    s.disturbances.magnitudes = vec![1.0];
    s.disturbances.plot_magnitude = Some(1.0);
    s.controllers.retain(|c| c.name() == "mpc");
    assert_eq!((s.plants.len(), s.controllers.len()), (1, 1));
    let robot = ModelRobot::from_spec(&s.robot).unwrap();
    let r = run_study(&s, &robot, false).unwrap();
    let m = &r.runs[0].metrics;
    assert!(m.diverged.is_none(), "{m:?}");
    assert_eq!(m.saturated_samples, 0, "{m:?}");
    assert!(m.peak_torque_ratio.iter().all(|&p| p <= 1.0), "{m:?}");
    assert!(m.final_position_error < 1e-3, "{m:?}");
}
