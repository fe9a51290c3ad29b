//! Continuous sweep against closed forms and independent solvers.

mod common;

use common::{Ltv, Rng, closed_loop, grid, rel_diff};
use dualtrack_sweep::{
    Backend, FnModel, Formulation, Stage, SweepOptions, Terminal, sweep_continuous,
    sweep_continuous_traced,
};
use nalgebra::{DMatrix, DVector};

fn opts(backend: Backend) -> SweepOptions {
    SweepOptions {
        backend,
        ..SweepOptions::default()
    }
}

/// Scalar `ẋ = a x + b u`, cost `½∫(q x² + r u²) + ½ s_f x(t_f)²`: closed-form Riccati solution.
#[test]
fn scalar_riccati_closed_form() {
    let (a, b, q, r, s_f, tf): (f64, f64, f64, f64, f64, f64) = (0.7, 1.3, 2.0, 0.5, 0.3, 2.0);
    let mut model = FnModel::new(1, 1, move |_t, s: &mut Stage| {
        s.f[(0, 0)] = a;
        s.g[(0, 0)] = b;
        s.hxx[(0, 0)] = q;
        s.huu[(0, 0)] = r;
        Ok(())
    });
    let ts = grid(0.0, tf, 200);
    let term = Terminal::free(DMatrix::from_element(1, 1, s_f));
    let (gs, tr) =
        sweep_continuous_traced(&mut model, &term, &ts, &SweepOptions::default(), true).unwrap();
    let tr = tr.unwrap();
    // dS/dτ = -c (S - s₊)(S - s₋), τ = t_f - t, c = b²/r.
    let c = b * b / r;
    let beta = (a * a + q * c).sqrt();
    let (sp, sm) = ((a + beta) / c, (a - beta) / c);
    let kappa = (s_f - sp) / (s_f - sm);
    let mut worst: f64 = 0.0;
    for (k, &t) in ts.iter().enumerate() {
        let e = kappa * (-2.0 * beta * (tf - t)).exp();
        let s_exact = (sp - sm * e) / (1.0 - e);
        let k_exact = b * s_exact / r;
        worst = worst.max((tr.s[k][(0, 0)] - s_exact).abs() / s_exact.abs());
        worst = worst.max((gs.k1[k][(0, 0)] - k_exact).abs() / k_exact.abs());
    }
    assert!(worst < 1e-10, "scalar Riccati rel error {worst:e}");
}

/// Newton-Kleinman for `MᵀS + SM - S D S + E = 0` (independent of the sweep): each step solves
/// the Lyapunov equation `A_kᵀ S + S A_k = -(E + S_k D S_k)`, `A_k = M - D S_k`, by Kronecker.
fn newton_kleinman(mm: &DMatrix<f64>, d: &DMatrix<f64>, e: &DMatrix<f64>) -> DMatrix<f64> {
    let n = mm.nrows();
    let id = DMatrix::<f64>::identity(n, n);
    let mut s = DMatrix::<f64>::zeros(n, n); // M is stable: S₀ = 0 is stabilizing.
    for _ in 0..60 {
        let ak = mm - d * &s;
        let rhs = -(e + &s * d * &s);
        // vec(AᵀS + SA) = (I ⊗ Aᵀ + Aᵀ ⊗ I) vec(S).
        let kron = id.kronecker(&ak.transpose()) + ak.transpose().kronecker(&id);
        let v = kron
            .lu()
            .solve(&DVector::from_column_slice(rhs.as_slice()))
            .unwrap();
        let s_new = DMatrix::from_column_slice(n, n, v.as_slice());
        let done = (&s_new - &s).amax() < 1e-14 * s_new.amax();
        s = s_new;
        if done {
            break;
        }
    }
    s
}

type Lti = [DMatrix<f64>; 5];

fn lti(n: usize, m: usize, seed: u64) -> Lti {
    let mut r = Rng::new(seed);
    let mut a = r.mat(n, n, 1.0);
    let shift = a
        .complex_eigenvalues()
        .iter()
        .map(|z| z.re)
        .fold(f64::MIN, f64::max);
    a -= DMatrix::identity(n, n) * (shift + 0.3);
    let b = r.mat(n, m, 1.0);
    let q = r.spd(n, 0.5);
    let nn = r.mat(n, m, 0.05);
    let rr = r.spd(m, 1.0);
    [a, b, q, nn, rr]
}

/// Long horizon: S(t0) converges to the algebraic Riccati solution, on every backend.
#[test]
fn long_horizon_matches_algebraic_riccati() {
    for (n, m, seed) in [(4, 2, 1), (14, 3, 2)] {
        let [a, b, q, nn, rr] = lti(n, m, seed);
        let rinv = rr.clone().try_inverse().unwrap();
        let mm = &a - &b * &rinv * nn.transpose();
        let d = &b * &rinv * b.transpose();
        let e = &q - &nn * &rinv * nn.transpose();
        let s_are = newton_kleinman(&mm, &d, &e);
        let k_are = &rinv * (nn.transpose() + b.transpose() * &s_are);
        let mut results = Vec::new();
        for backend in [Backend::Nalgebra, Backend::Faer, Backend::Auto] {
            let (a, b, q, nn, rr) = (a.clone(), b.clone(), q.clone(), nn.clone(), rr.clone());
            let mut model = FnModel::new(n, m, move |_t, s: &mut Stage| {
                s.f.copy_from(&a);
                s.g.copy_from(&b);
                s.hxx.copy_from(&q);
                s.hxu.copy_from(&nn);
                s.huu.copy_from(&rr);
                Ok(())
            });
            let ts = grid(0.0, 30.0, 600);
            let term = Terminal::free(DMatrix::zeros(n, n));
            let (gs, tr) =
                sweep_continuous_traced(&mut model, &term, &ts, &opts(backend), true).unwrap();
            let s0 = &tr.unwrap().s[0];
            let err_s = rel_diff(s0, &s_are);
            let err_k = rel_diff(&gs.k1[0], &k_are);
            assert!(
                err_s < 1e-9 && err_k < 1e-9,
                "n={n} {backend:?}: S {err_s:e} K {err_k:e}"
            );
            results.push(gs);
        }
        // Both paths give the same answer.
        for k in 0..results[0].len() {
            assert!(rel_diff(&results[0].k1[k], &results[1].k1[k]) < 1e-12);
        }
    }
}

fn double_integrator()
-> FnModel<impl FnMut(f64, &mut Stage) -> Result<(), dualtrack_sweep::BoxError>> {
    FnModel::new(2, 1, |_t, s: &mut Stage| {
        s.f[(0, 1)] = 1.0;
        s.g[(1, 0)] = 1.0;
        s.huu[(0, 0)] = 1.0;
        Ok(())
    })
}

/// x'' = u, ½∫u², x(t_f) fixed: `K1 = [6/T², 4/T]`, `K2 = [-6/T², 2/T]`, `T = t_f - t`, checked
/// at every knot including the last one before t_f; the closed loop reaches the target.
#[test]
fn double_integrator_minimum_energy_gains() {
    let tf = 1.0;
    let ts = grid(0.0, tf, 1000);
    let term = Terminal::full_state(DMatrix::zeros(2, 2));
    let cases = [
        (Backend::Nalgebra, Formulation::Srq),
        (Backend::Faer, Formulation::Srq),
        (Backend::Nalgebra, Formulation::Inverse),
        (Backend::Faer, Formulation::Inverse),
    ];
    for (backend, formulation) in cases {
        let o = SweepOptions {
            backend,
            formulation,
            ..SweepOptions::default()
        };
        let gs = sweep_continuous(&mut double_integrator(), &term, &ts, &o).unwrap();
        let mut worst: f64 = 0.0;
        for k in 0..ts.len() - 1 {
            let tg = tf - ts[k];
            let exact1 = [6.0 / (tg * tg), 4.0 / tg];
            let exact2 = [-6.0 / (tg * tg), 2.0 / tg];
            for j in 0..2 {
                worst = worst.max((gs.k1[k][(0, j)] - exact1[j]).abs() / exact1[j].abs());
                worst = worst.max((gs.k2[k][(0, j)] - exact2[j]).abs() / exact2[j].abs());
            }
            assert!(gs.k1[k].iter().all(|v| v.is_finite()));
        }
        eprintln!("double integrator {backend:?} {formulation:?}: worst rel gain error {worst:e}");
        assert!(
            worst < 1e-9,
            "{backend:?} {formulation:?}: worst rel error {worst:e}"
        );
        // Gains at t_f are held from the last knot before t_f.
        assert_eq!(gs.k1[1000], gs.k1[999]);
    }
    // Closed loop to a target: terminal miss shrinks linearly with the knot spacing
    // (gains interpolated linearly, held on the last interval where K ~ 1/T).
    let target = DVector::from_vec(vec![0.3, -0.2]);
    let x0 = DVector::from_vec(vec![1.0, 0.5]);
    let mut misses = Vec::new();
    for nk in [500, 1000, 2000] {
        let ts = grid(0.0, tf, nk);
        let gs = sweep_continuous(
            &mut double_integrator(),
            &term,
            &ts,
            &SweepOptions::default(),
        )
        .unwrap();
        let f = |_t: f64| DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let g = |_t: f64| DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let xf = closed_loop(f, g, &gs, &x0, &target, 4);
        eprintln!("knots {nk}: x(t_f) = {:?}", xf.as_slice());
        misses.push((&xf - &target).amax());
    }
    // Sampled exact gains steer the double integrator exactly (up to round-off).
    assert!(misses.iter().all(|&m| m < 1e-9), "terminal miss {misses:?}");
}

/// Random controllable LTV: closed loop meets ψ; S symmetric PSD; backends agree.
#[test]
fn random_ltv_closed_loop_meets_constraint() {
    let (n, m, tf) = (4, 2, 2.0);
    let sys = Ltv::random(n, m, 7);
    let mut r = Rng::new(99);
    for p in [2, 4] {
        // Well-conditioned constraint rows: [I_p 0] plus noise.
        let psi_x = r.mat(p, n, 0.3) + DMatrix::identity(p, n);
        let s_f = r.spd(n, 0.1);
        let term = Terminal {
            s_f,
            psi_x: psi_x.clone(),
        };
        let ts = grid(0.0, tf, 2000);
        let (gs, tr) =
            sweep_continuous_traced(&mut sys.model(), &term, &ts, &SweepOptions::default(), true)
                .unwrap();
        let tr = tr.unwrap();
        // p < n: S of eq. (34); p = n (inverse formulation by default): P = (S - RQ⁻¹Rᵀ)⁻¹.
        for s in &tr.s {
            assert_eq!(s, &s.transpose(), "S (or P) must be exactly symmetric");
            let min_eig = s.clone().symmetric_eigen().eigenvalues.min();
            assert!(min_eig >= -1e-12 * s.amax(), "S (or P) not PSD: {min_eig}");
        }
        let gf = sweep_continuous(&mut sys.model(), &term, &ts, &opts(Backend::Faer)).unwrap();
        // K1 relative per knot; K2 decays backward from t_f (the constraint's influence fades),
        // so it is compared relative to its largest value over the schedule. Round-off
        // differences are amplified by the conditioning (~(t_f - t)^-2) at the last knots.
        let k2_scale = gs.k2.iter().map(|k| k.amax()).fold(0.0, f64::max);
        let (mut away, mut near) = (0.0_f64, 0.0_f64);
        for k in 0..ts.len() {
            let d1 = rel_diff(&gs.k1[k], &gf.k1[k]);
            let d2 = (&gs.k2[k] - &gf.k2[k]).amax() / k2_scale;
            if ts[k] <= tf - 0.1 {
                away = away.max(d1.max(d2));
            } else {
                near = near.max(d1.max(d2));
            }
        }
        eprintln!(
            "p = {p}: nalgebra vs faer rel diff {away:e} (t <= t_f - 0.1), {near:e} (last 0.1 s, K1 ~ 1/(t_f - t)^2)"
        );
        assert!(
            away < 1e-10 && near < 1e-5,
            "backends differ: {away:e} {near:e}"
        );
        let x0 = r.mat(n, 1, 1.0).column(0).into_owned();
        let dpsi = r.mat(p, 1, 0.5).column(0).into_owned();
        let xf = closed_loop(|t| sys.f(t), |t| sys.g(t), &gs, &x0, &dpsi, 4);
        let miss = (&psi_x * &xf - &dpsi).amax();
        eprintln!("p = {p}: closed-loop constraint miss {miss:e} (2 ms knots, sampled control)");
        assert!(miss < 1e-2, "p = {p}: constraint miss {miss:e}");
    }
}

/// Accuracy: halving the RK4 step changes K1 by < 1e-9 relative on a 12-state, 6-input LTV
/// stand-in for the PUMA-560 (second-order mechanical structure, paper weights) at 1 ms knots,
/// away from t_f (t ≤ t_f - 50 ms).
#[test]
fn halving_step_changes_k1_below_1e9() {
    let fill = common::puma_like_fill(5);
    let tf = 1.0;
    let ts = grid(0.0, tf, 1000);
    let term = Terminal::full_state(DMatrix::zeros(12, 12));
    let run = |sub: usize| {
        let o = SweepOptions {
            substeps: sub,
            ..SweepOptions::default()
        };
        sweep_continuous(&mut FnModel::new(12, 6, fill.clone()), &term, &ts, &o).unwrap()
    };
    let runs: Vec<_> = [1, 2, 4, 8].into_iter().map(|s| (s, run(s))).collect();
    let mut worst_default = f64::NAN;
    for w in runs.windows(2) {
        let (mut away, mut near) = (0.0_f64, 0.0_f64);
        for k in 0..ts.len() - 1 {
            let d = rel_diff(&w[0].1.k1[k], &w[1].1.k1[k]);
            if ts[k] <= tf - 0.05 {
                away = away.max(d);
            } else {
                near = near.max(d);
            }
        }
        eprintln!(
            "substeps {} -> {} at 1 ms knots: max rel change of K1 away from t_f {away:e}, last 50 ms {near:e}",
            w[0].0, w[1].0
        );
        if w[0].0 == SweepOptions::default().substeps {
            worst_default = away;
        }
    }
    assert!(
        worst_default < 1e-9,
        "halving the default step changes K1 by {worst_default:e}"
    );
}

/// The S, R, Q route and the inverse route agree where both are well conditioned (moderate
/// horizon, away from t_f), on a random LTV with a full-state constraint.
#[test]
fn srq_and_inverse_formulations_agree() {
    let (n, m, tf) = (4, 2, 0.5);
    let sys = Ltv::random(n, m, 11);
    let mut r = Rng::new(3);
    let term = Terminal {
        s_f: r.spd(n, 0.1),
        psi_x: r.mat(n, n, 1.0) + DMatrix::identity(n, n) * 2.0,
    };
    let ts = grid(0.0, tf, 500);
    let run = |formulation| {
        let o = SweepOptions {
            formulation,
            ..SweepOptions::default()
        };
        sweep_continuous(&mut sys.model(), &term, &ts, &o).unwrap()
    };
    let (a, b) = (run(Formulation::Srq), run(Formulation::Inverse));
    let (mut away, mut near) = (0.0_f64, 0.0_f64);
    for k in 0..ts.len() - 1 {
        let d = rel_diff(&a.k1[k], &b.k1[k]).max(rel_diff(&a.k2[k], &b.k2[k]));
        if ts[k] <= tf - 0.05 {
            away = away.max(d);
        } else {
            near = near.max(d);
        }
    }
    eprintln!("Srq vs Inverse: rel diff {away:e} (t <= t_f - 50 ms), {near:e} (last 50 ms)");
    assert!(
        away < 1e-9 && near < 1e-6,
        "formulations differ: {away:e} {near:e}"
    );
}
