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

/// `plan_friction = true`: the MPC plans on the control model with the robot's friction, the
/// Coulomb step smoothed (`friction_eps`); on the friction plant it stays within the limits and
/// reaches the target, like the MPC that leaves the friction to its disturbance estimate.
#[test]
fn mpc_planning_with_smooth_friction_on_the_friction_plant() {
    use dualtrack_sim::provider::RobotProvider as _;
    use dualtrack_sim::scenario::ControllerSpec;
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/puma560_limits.toml"
    );
    let mut s = Scenario::from_file(std::path::Path::new(path)).unwrap();
    s.plants.retain(|p| p.name == "friction");
    s.disturbances.magnitudes = vec![0.4];
    s.disturbances.plot_magnitude = Some(0.4);
    s.disturbances.plot_plant = Some("friction".into());
    s.controllers.retain(|c| c.name() == "mpc");
    let mut with = s.controllers[0].clone();
    if let ControllerSpec::Mpc {
        name,
        plan_friction,
        ..
    } = &mut with
    {
        *name = "mpc_friction".into();
        *plan_friction = true;
    }
    s.controllers.push(with);
    let robot = ModelRobot::from_spec(&s.robot).unwrap();
    // The planning model: the friction plant's coefficients, the smooth Coulomb form.
    let plan = robot.planning_model_with_friction(0.5).unwrap().unwrap();
    assert_eq!(
        plan.coulomb_mode(),
        dynamics::CoulombMode::Smooth { eps: 0.5 }
    );
    // ... and it is not the control model: friction torque at a moving joint.
    let (mut a, mut b) = (
        dynamics::Workspace::new(&plan),
        dynamics::Workspace::new(&robot.control),
    );
    let (q, qd, qdd) = (puma560::QN, [0.3; 6], [0.0; 6]);
    let ta = a.inverse_dynamics(&plan, &q, &qd, &qdd).unwrap().to_vec();
    let tb = b
        .inverse_dynamics(&robot.control, &q, &qd, &qdd)
        .unwrap()
        .to_vec();
    assert!(
        ta.iter().zip(&tb).any(|(x, y)| (x - y).abs() > 1.0),
        "{ta:?} {tb:?}"
    );
    let r = run_study(&s, &robot, false).unwrap();
    let m = |c: &str| {
        &r.runs
            .iter()
            .find(|x| x.metrics.controller == c)
            .unwrap()
            .metrics
    };
    for c in ["mpc", "mpc_friction"] {
        let m = m(c);
        eprintln!(
            "{c}: rms {:.4e} final {:.3e} peak {:?}",
            m.rms_position_error, m.final_position_error, m.peak_torque_ratio
        );
        assert!(m.diverged.is_none() && m.saturated_samples == 0, "{m:?}");
        assert!(m.final_position_error < 1e-3, "{m:?}");
    }
}
