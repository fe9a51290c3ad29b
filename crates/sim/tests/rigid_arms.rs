//! Issue 24's sweep on rigid arms (no motor armature): the rigid PUMA-560, and random arms with
//! light distal links and wide inertia spreads. There the optimal closed loop has poles far
//! above the controller rate (the rigid PUMA-560's wrist: about 4e4 /s), the continuous Riccati
//! equation is stiff, and `P` near `t_f` has a diagonal spread of many decades; a reachable
//! terminal constraint must still never be reported unreachable.

use std::sync::Arc;

use dualtrack_sim::gains::{
    gain_schedule, gain_schedule_with, sampled_stability, scenario_schedule, sweep_options,
};
use dualtrack_sim::nominal::Nominal;
use dualtrack_sim::robots::ModelRobot;
use dualtrack_sim::scenario::{ControllerSpec, MethodChoice, Scenario, SweepMethod};
use dualtrack_sim::study::{prepare, run_study};
use dynamics::spatial::Transform;
use dynamics::{BodySpec, JointKind, Model, ModelBuilder};
use nalgebra::DMatrix;
use proptest::prelude::*;
use sweep::{GainSchedule, SweepOptions};

/// The scenario with only the nominal plant and the optimal controller, by `method`.
fn optimal_only(mut s: Scenario, method: SweepMethod) -> Scenario {
    s.plants.retain(|p| p.name == "nominal");
    s.controllers
        .retain(|c| matches!(c, ControllerSpec::Optimal { .. }));
    s.cost.method = method.into();
    s
}

fn rigid_puma() -> (Scenario, ModelRobot, Arc<Nominal>) {
    let mut s = Scenario::builtin().unwrap();
    s.robot.armature = false;
    let robot = ModelRobot::from_spec(&s.robot).unwrap();
    let nominal = prepare(&s, &robot).unwrap();
    (s, robot, nominal)
}

fn all_finite(g: &GainSchedule) -> bool {
    g.k1.iter()
        .chain(&g.k2)
        .all(|k| k.iter().all(|v| v.is_finite()))
}

/// Largest relative K1 difference at the knots `t <= t_max`.
fn k1_difference(a: &GainSchedule, b: &GainSchedule, t_max: f64) -> f64 {
    let mut worst = 0.0_f64;
    for k in (0..b.t.len()).filter(|&k| b.t[k] <= t_max) {
        let scale = b.k1[k].amax().max(1e-300);
        worst = worst.max((&a.k1[k] - &b.k1[k]).amax() / scale);
    }
    worst
}

/// The reproduction (`armature = false` on the built-in scenario): both sweeps give
/// finite gains at every knot, the continuous ones converged in the stiffness bound; the
/// sampled (discrete) gains, which the default `auto` method takes, bring the 1 kHz closed loop
/// on the nominal plant to the final state.
#[test]
fn rigid_puma_gains_succeed_and_the_sampled_loop_reaches_the_final_state() {
    let (s, robot, nominal) = rigid_puma();
    let cont = gain_schedule(&robot.control, &s, &nominal, SweepMethod::Continuous).unwrap();
    assert!(all_finite(&cont));
    let half = SweepOptions {
        stiff_step: 0.5,
        ..sweep_options(SweepMethod::Continuous)
    };
    let cont_half =
        gain_schedule_with(&robot.control, &s, &nominal, SweepMethod::Continuous, &half).unwrap();
    let d = k1_difference(&cont, &cont_half, s.trajectory.tf - 0.05);
    assert!(
        d < 1e-7,
        "continuous K1 changed by {d:e} with half the stiff step"
    );
    // Right for a continuous loop, they diverge under the 1 kHz zero-order hold (the wrist's
    // optimal poles near 4e4 /s): the sampled closed loop's spectral radius is about 42.
    let w = sampled_stability(&robot.control, &nominal, &cont).unwrap();
    assert!(w.unstable() && w.radius > 10.0, "{w:?}");
    let disc = gain_schedule(&robot.control, &s, &nominal, SweepMethod::Discrete).unwrap();
    assert!(all_finite(&disc));
    let w = sampled_stability(&robot.control, &nominal, &disc).unwrap();
    assert!(!w.unstable(), "{w:?}");
    // The default method, auto, takes the discrete sweep and says so, naming the key.
    let mut auto = optimal_only(s, SweepMethod::Discrete);
    auto.cost.method = MethodChoice::Auto;
    let res = run_study(&auto, &robot, false).unwrap();
    let g = res.gains.as_ref().unwrap();
    assert_eq!(g.method, Some(SweepMethod::Discrete));
    let note = g.note.as_deref().unwrap_or_default();
    assert!(note.contains("cost.method = \"auto\""), "{note}");
    assert_eq!(res.runs.len(), 4);
    for r in &res.runs {
        let m = &r.metrics;
        assert!(
            m.final_position_error < 1e-6,
            "d = {}: final position error {:e}",
            m.disturbance,
            m.final_position_error
        );
    }
}

/// An explicitly continuous method on the rigid PUMA-560 is a warning naming `cost.method`; on
/// the PUMA-560 with armature, auto keeps the paper's continuous sweep, without a note.
#[test]
fn the_method_choice_names_cost_method() {
    let (mut s, robot, nominal) = rigid_puma();
    s.cost.method = MethodChoice::Continuous;
    let c = scenario_schedule(&robot.control, &s, &nominal).unwrap();
    assert_eq!(c.method, SweepMethod::Continuous);
    let note = c.note.unwrap_or_default();
    assert!(
        note.starts_with("warning: cost.method = \"continuous\"") && note.contains("1000 Hz"),
        "{note}"
    );
    let s = Scenario::builtin().unwrap();
    assert_eq!(s.cost.method, MethodChoice::Auto);
    let robot = ModelRobot::from_spec(&s.robot).unwrap();
    let nominal = prepare(&s, &robot).unwrap();
    let c = scenario_schedule(&robot.control, &s, &nominal).unwrap();
    assert_eq!((c.method, c.note), (SweepMethod::Continuous, None));
}

/// A random fixed-base arm of 3 revolute joints: a heavy first link, a light last one, inertias
/// spread over three to five decades, axes along x, y or z, no armature, no friction.
fn arm(axes: [usize; 3], masses: [f64; 3], inertias: [f64; 3], lengths: [f64; 3]) -> Model {
    let mut b = ModelBuilder::new().gravity([0.0, 0.0, -9.81]);
    for i in 0..3 {
        let mut spec = BodySpec::new(format!("l{i}"));
        spec.joint_name = format!("j{i}");
        spec.parent = (i > 0).then(|| format!("l{}", i - 1));
        spec.kind = JointKind::Revolute;
        let mut axis = [0.0; 3];
        axis[axes[i]] = 1.0;
        spec.axis = axis;
        let offset = if i == 0 { 0.0 } else { lengths[i - 1] };
        spec.placement = Transform::from_rpy_xyz([0.3 * i as f64, 0.0, 0.0], [0.0, 0.0, offset]);
        spec.mass = masses[i];
        spec.com = [0.02, 0.0, 0.5 * lengths[i]];
        // Principal moments (I, 0.8 I, 0.5 I): the triangle inequality holds.
        let j = inertias[i];
        spec.inertia = [[j, 0.0, 0.0], [0.0, 0.8 * j, 0.0], [0.0, 0.0, 0.5 * j]];
        b = b.body(spec);
    }
    b.build().unwrap()
}

/// The built-in scenario moved to a 3-joint arm: `tf`, the rate, and the paper's weights of the
/// first three joints.
fn scenario_for(tf: f64, rate_hz: f64, method: SweepMethod) -> Scenario {
    let mut s = optimal_only(Scenario::builtin().unwrap(), method);
    s.robot.armature = false;
    s.trajectory.q0 = vec![0.0, 0.5, -0.4];
    s.trajectory.qf = vec![0.6, -0.2, 0.5];
    s.trajectory.tf = tf;
    s.timing.rate_hz = rate_hz;
    s.cost.q_diag = Some(vec![580.0, 100.0, 35.0, 30.0, 3.5, 1.5]);
    s.cost.r_diag = Some(vec![0.1, 0.04, 0.1]);
    s.disturbances.magnitudes = vec![0.05];
    s.disturbances.plot_magnitude = None;
    s.disturbances.direction = vec![1.0, -1.0, 1.0];
    s
}

fn robot(model: &Model) -> ModelRobot {
    ModelRobot {
        full: model.clone(),
        control: model.clone(),
    }
}

/// A bound on the fastest optimal closed-loop pole at the last knot: `sqrt(max eig D_vv · max
/// E)`, `D_vv = A⁻¹ R⁻¹ A⁻¹`.
fn fastest_pole(model: &Model, s: &Scenario) -> f64 {
    let mut ws = dynamics::Workspace::new(model);
    let a = ws.mass_matrix(model, &s.trajectory.qf).unwrap().clone();
    let ainv = a.try_inverse().unwrap();
    let r = s.cost.r_diag.clone().unwrap();
    let rinv = DMatrix::from_fn(3, 3, |i, j| if i == j { 1.0 / r[i] } else { 0.0 });
    let d = &ainv * rinv * &ainv;
    let e_max = s.cost.q_diag.as_ref().unwrap()[3..]
        .iter()
        .fold(0.0_f64, |m, v| m.max(*v));
    (d.symmetric_eigen().eigenvalues.max() * e_max).sqrt()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(6))]

    /// On a 1 kHz grid, whatever the distal lightness: both sweeps give finite gains at every
    /// knot (never "unreachable"), and the sampled gains on the nominal plant remove a 0.05 rad
    /// disturbance from the final state to 1e-6 rad (the linear design leaves the
    /// disturbance's second-order effect, 1e-7 for the lightest tips). At rest, on a grid fine against the fastest pole (`h λ ≈ 0.01`), the sampled
    /// gains approach the continuous ones: within 5 % at `t = 0`, and closer on a grid twice
    /// as fine (the zero-order-hold design differs from the continuous one by `O(h λ)`).
    #[test]
    fn light_distal_links_sweep_on_rigid_arms(
        axes in prop::array::uniform3(0usize..3),
        heavy in 2.0..12.0f64,
        light in 0.05..0.3f64,
        inertia_exp in prop::array::uniform3(0.0..1.0f64),
        lengths in prop::array::uniform3(0.15..0.45f64),
    ) {
        // Inertias: 1e-2..1e-1 at the base, 1e-3.5..1e-2.5 in the middle, 1e-5..1e-4 at the tip.
        let inertias = [
            10f64.powf(-2.0 + inertia_exp[0]),
            10f64.powf(-3.5 + inertia_exp[1]),
            10f64.powf(-5.0 + inertia_exp[2]),
        ];
        let model = arm(axes, [heavy, 0.3 * heavy.sqrt(), light], inertias, lengths);
        let rb = robot(&model);
        let s = scenario_for(0.3, 1000.0, SweepMethod::Discrete);
        let nominal = prepare(&s, &rb).unwrap();
        let cont = gain_schedule(&model, &s, &nominal, SweepMethod::Continuous).unwrap();
        prop_assert!(all_finite(&cont));
        let disc = gain_schedule(&model, &s, &nominal, SweepMethod::Discrete).unwrap();
        prop_assert!(all_finite(&disc));
        let mut s0 = s.clone();
        s0.disturbances.magnitudes = vec![0.0, 0.05];
        let res = run_study(&s0, &rb, false).unwrap();
        let (undisturbed, disturbed) = (
            res.runs[0].metrics.final_position_error,
            res.runs[1].metrics.final_position_error,
        );
        // The undisturbed run's miss is the feedforward's: tau0 held over each period instead
        // of followed, which no feedback corrects within the last period (about 1e-6 rad for
        // the lightest tips at 1 kHz). The feedback removes the 0.05 rad disturbance from it.
        prop_assert!(undisturbed < 1e-5, "undisturbed final position error {undisturbed:e}");
        prop_assert!(
            (disturbed - undisturbed).abs() < 1e-6,
            "a 0.05 rad disturbance changes the final position error by {:e}",
            disturbed - undisturbed
        );

        let lambda = fastest_pole(&model, &s);
        let compare = |intervals: f64| {
            let h = 0.01 / lambda / (intervals / 100.0);
            // At rest at q0 (a path over so short a horizon would be all Coriolis terms).
            let mut sc = scenario_for(h * intervals, 1.0 / h, SweepMethod::Continuous);
            sc.trajectory.qf = sc.trajectory.q0.clone();
            let nom = prepare(&sc, &rb).unwrap();
            let c = gain_schedule(&model, &sc, &nom, SweepMethod::Continuous).unwrap();
            let d = gain_schedule(&model, &sc, &nom, SweepMethod::Discrete).unwrap();
            (&d.k1[0] - &c.k1[0]).amax() / c.k1[0].amax()
        };
        let (coarse, fine) = (compare(100.0), compare(200.0));
        prop_assert!(coarse < 0.05, "h lambda = 0.01: discrete vs continuous {coarse:e}");
        prop_assert!(fine < 0.7 * coarse, "halving h: {coarse:e} -> {fine:e}");
    }
}
