//! Discrete (sampled, ZOH) sweep: exactness of the sampled closed loop, convergence to the
//! continuous gains as h → 0, backend agreement.

mod common;

use common::{Ltv, Rng, closed_loop, grid, rel_diff};
use dualtrack_sweep::{
    Backend, FnModel, Stage, SweepError, SweepOptions, Terminal, sweep_continuous, sweep_discrete,
};
use nalgebra::{DMatrix, DVector};

/// The sampled controller with discrete gains meets ψ on the continuous plant (the ZOH
/// discretization is exact up to RK4 error), including p = n > m where Q_k is singular in the
/// last period (pseudo-inverse window).
#[test]
fn sampled_closed_loop_meets_constraint() {
    let (n, m, tf) = (4, 2, 1.0);
    let sys = Ltv::random(n, m, 21);
    let mut r = Rng::new(5);
    for p in [2, 4] {
        let psi_x = r.mat(p, n, 0.3) + DMatrix::identity(p, n);
        let term = Terminal {
            s_f: r.spd(n, 0.1),
            psi_x: psi_x.clone(),
        };
        let ts = grid(0.0, tf, 100);
        let gs = sweep_discrete(&mut sys.model(), &term, &ts, &SweepOptions::default()).unwrap();
        let gf = sweep_discrete(
            &mut sys.model(),
            &term,
            &ts,
            &SweepOptions {
                backend: Backend::Faer,
                ..SweepOptions::default()
            },
        )
        .unwrap();
        let mut worst: f64 = 0.0;
        for k in 0..ts.len() {
            worst = worst.max(rel_diff(&gs.k1[k], &gf.k1[k]));
        }
        // Round-off differences grow with cond(-Q_k) at the last knots.
        eprintln!("discrete p = {p}: nalgebra vs faer K1 rel diff {worst:e}");
        assert!(worst < 1e-8, "discrete nalgebra vs faer {worst:e}");
        let x0 = DVector::from_fn(n, |_, _| r.sym());
        let dpsi = DVector::from_fn(p, |_, _| 0.5 * r.sym());
        let xf = closed_loop(|t| sys.f(t), |t| sys.g(t), &gs, &x0, &dpsi, 16);
        let miss = (&psi_x * &xf - &dpsi).amax();
        eprintln!("discrete p = {p}, h = 10 ms: sampled closed-loop constraint miss {miss:e}");
        assert!(miss < 1e-8, "p = {p}: miss {miss:e}");
        assert!(gs.k1.iter().all(|k| k.iter().all(|v| v.is_finite())));
    }
}

/// Double integrator, sampled minimum energy to a fixed state: exact in N steps.
#[test]
fn sampled_double_integrator_reaches_target() {
    let mut model = FnModel::new(2, 1, |_t, s: &mut Stage| {
        s.f[(0, 1)] = 1.0;
        s.g[(1, 0)] = 1.0;
        s.huu[(0, 0)] = 1.0;
        Ok(())
    });
    let term = Terminal::full_state(DMatrix::zeros(2, 2));
    let ts = grid(0.0, 1.0, 20);
    let gs = sweep_discrete(&mut model, &term, &ts, &SweepOptions::default()).unwrap();
    let target = DVector::from_vec(vec![0.3, -0.2]);
    let x0 = DVector::from_vec(vec![1.0, 0.5]);
    let f = |_t: f64| DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
    let g = |_t: f64| DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
    let xf = closed_loop(f, g, &gs, &x0, &target, 4);
    assert!((&xf - &target).amax() < 1e-10, "{xf:?}");
}

/// Discrete gains converge to the continuous ones as h → 0 (first order in h).
#[test]
fn discrete_converges_to_continuous() {
    let (n, m, tf) = (4, 2, 1.0);
    let sys = Ltv::random(n, m, 33);
    let term = Terminal {
        s_f: DMatrix::identity(n, n),
        psi_x: DMatrix::identity(2, n),
    };
    let fine = grid(0.0, tf, 4000);
    let gc = sweep_continuous(&mut sys.model(), &term, &fine, &SweepOptions::default()).unwrap();
    let mut diffs = Vec::new();
    for nk in [50, 100, 200] {
        let ts = grid(0.0, tf, nk);
        let gd = sweep_discrete(&mut sys.model(), &term, &ts, &SweepOptions::default()).unwrap();
        let mut worst: f64 = 0.0;
        for (k, &t) in ts.iter().enumerate() {
            if t <= 0.8 {
                let kc = gc.index_at(t + 1e-12);
                assert!((gc.t[kc] - t).abs() < 1e-9);
                worst = worst.max(rel_diff(&gd.k1[k], &gc.k1[kc]));
            }
        }
        diffs.push(worst);
    }
    eprintln!("discrete vs continuous K1 (t <= 0.8), h = 20, 10, 5 ms: {diffs:?}");
    assert!(
        diffs[2] < 0.6 * diffs[1] && diffs[1] < 0.6 * diffs[0],
        "{diffs:?}"
    );
    assert!(diffs[2] < 0.05, "{diffs:?}");
}

#[test]
fn discrete_needs_uniform_grid_and_controllability() {
    let sys = Ltv::random(2, 1, 1);
    let term = Terminal::free(DMatrix::zeros(2, 2));
    let e = sweep_discrete(
        &mut sys.model(),
        &term,
        &[0.0, 0.1, 0.3],
        &SweepOptions::default(),
    )
    .unwrap_err();
    assert!(matches!(e, SweepError::InvalidGrid(_)), "{e}");
    // x2 uncontrollable, full-state constraint: singular beyond the terminal window.
    let mut model = FnModel::new(2, 1, |_t, s: &mut Stage| {
        s.g[(0, 0)] = 1.0;
        s.huu[(0, 0)] = 1.0;
        Ok(())
    });
    let e = sweep_discrete(
        &mut model,
        &Terminal::full_state(DMatrix::zeros(2, 2)),
        &grid(0.0, 1.0, 10),
        &SweepOptions::default(),
    )
    .unwrap_err();
    assert!(
        matches!(e, SweepError::QSingular { t, .. } if t < 0.85),
        "{e}"
    );
}

/// PUMA-size discrete sweep at 1 ms (n = 12, m = 6, full-state constraint: Q singular in the last
/// period only): finite gains, and the sampled closed loop meets the constraint.
#[test]
fn puma_like_discrete_at_1ms() {
    let ts = grid(0.0, 0.5, 500);
    let term = Terminal::full_state(DMatrix::zeros(12, 12));
    let gs = sweep_discrete(
        &mut FnModel::new(12, 6, common::puma_like_fill(5)),
        &term,
        &ts,
        &SweepOptions::default(),
    )
    .unwrap();
    assert!(gs.k1.iter().all(|k| k.iter().all(|v| v.is_finite())));
    let fill = std::cell::RefCell::new(common::puma_like_fill(5));
    let st = |t: f64| {
        let mut s = Stage::zeros(12, 6);
        (fill.borrow_mut())(t, &mut s).unwrap();
        s
    };
    let x0 = DVector::from_fn(12, |i, _| 0.01 * (i as f64 + 1.0));
    let dpsi = DVector::zeros(12);
    let xf = closed_loop(|t| st(t).f, |t| st(t).g, &gs, &x0, &dpsi, 4);
    eprintln!(
        "PUMA-like discrete 1 ms: |x(t_f)| = {:e} from |x0| = {:e}",
        xf.amax(),
        x0.amax()
    );
    assert!(xf.amax() < 1e-8, "{:e}", xf.amax());
}
