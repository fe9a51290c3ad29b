//! The compile-time-sized backend ([`crate::linalg::Fixed`]) against the packed-buffer nalgebra
//! path it replaces for these sizes and against faer, on a PUMA-560-sized problem (n = 12,
//! m = 6), for every formulation, p ∈ {0, 3, 6, 12} (3 exercises the dynamic fallback of the
//! product) and the discrete sweep.

#[path = "../benches/support/puma_problem.rs"]
mod puma_problem;

use crate::linalg::{Faer, Fixed, NalgebraStack};
use crate::{
    Formulation, GainSchedule, Stage, SweepOptions, Tabulated, Terminal, continuous, discrete,
};
use nalgebra::DMatrix;

/// Max relative difference of K1 and K2 over the knots `t ≤ t_f - 50 ms` and over the rest
/// (where a full-state constraint amplifies round-off by the conditioning of `Q` or `P`).
fn max_rel(a: &GainSchedule, b: &GainSchedule) -> (f64, f64) {
    let rel = |x: &DMatrix<f64>, y: &DMatrix<f64>| {
        if x.is_empty() {
            0.0
        } else {
            (x - y).amax() / x.amax().max(1e-300)
        }
    };
    let tf = a.t[a.t.len() - 1];
    let (mut away, mut near) = (0.0_f64, 0.0_f64);
    for k in 0..a.t.len() {
        let d = rel(&a.k1[k], &b.k1[k]).max(rel(&a.k2[k], &b.k2[k]));
        if a.t[k] <= tf - 0.05 {
            away = away.max(d);
        } else {
            near = near.max(d);
        }
    }
    (away, near)
}

fn check(what: &str, fx: &GainSchedule, old: &GainSchedule, fa: &GainSchedule) {
    let (d_old, n_old) = max_rel(fx, old);
    let (d_faer, n_faer) = max_rel(fx, fa);
    let (d_ref, n_ref) = max_rel(old, fa);
    eprintln!(
        "{what}: fixed vs packed {d_old:.1e} (last 50 ms {n_old:.1e}), fixed vs faer {d_faer:.1e} \
         ({n_faer:.1e}); packed vs faer {d_ref:.1e} ({n_ref:.1e})"
    );
    assert!(
        d_old < 1e-10 && d_faer < 1e-10,
        "{what}: {d_old:e} {d_faer:e}"
    );
    assert!(
        n_old < 1e-7 && n_faer < 1e-7,
        "{what}: {n_old:e} {n_faer:e}"
    );
    assert!(fx.k1.iter().all(|k| k.iter().all(|v| v.is_finite())));
}

fn terminal(p: usize) -> Terminal {
    let n = 12;
    let psi_x = DMatrix::from_fn(p, n, |i, j| {
        if i == j {
            1.0
        } else {
            0.1 * ((i * 7 + j * 3) % 5) as f64 - 0.2
        }
    });
    Terminal {
        s_f: DMatrix::identity(n, n) * 0.5,
        psi_x,
    }
}

#[test]
fn fixed_backend_agrees_with_packed_nalgebra_and_faer() {
    let (grid, stages) = puma_problem::stages(200);
    let table = Tabulated::new(grid.clone(), stages).unwrap();
    let cases = [
        (0, Formulation::Srq),
        (3, Formulation::Srq),
        (6, Formulation::Srq),
        (12, Formulation::Srq),
        (12, Formulation::Inverse),
    ];
    for (p, formulation) in cases {
        let term = terminal(p);
        let opts = SweepOptions {
            formulation,
            ..SweepOptions::default()
        };
        let run = |which: u8| {
            let mut model = table.clone();
            let r = match which {
                0 => continuous::run::<Fixed<12, 6>, _>(&mut model, &term, &grid, &opts, false),
                1 => continuous::run::<NalgebraStack, _>(&mut model, &term, &grid, &opts, false),
                _ => continuous::run::<Faer, _>(&mut model, &term, &grid, &opts, false),
            };
            r.unwrap().0
        };
        let (fx, old, fa) = (run(0), run(1), run(2));
        check(
            &format!("continuous p = {p} {formulation:?}"),
            &fx,
            &old,
            &fa,
        );
    }
    for p in [0, 12] {
        let term = terminal(p);
        let opts = SweepOptions::default();
        let run = |which: u8| {
            let mut model = table.clone();
            let r = match which {
                0 => discrete::run::<Fixed<12, 6>, _>(&mut model, &term, &grid, &opts, false),
                1 => discrete::run::<NalgebraStack, _>(&mut model, &term, &grid, &opts, false),
                _ => discrete::run::<Faer, _>(&mut model, &term, &grid, &opts, false),
            };
            r.unwrap().0
        };
        let (fx, old, fa) = (run(0), run(1), run(2));
        check(&format!("discrete p = {p}"), &fx, &old, &fa);
    }
}

/// The public entry point picks the fixed backend for (12, 6) and gives its results.
#[test]
fn public_entry_uses_fixed_path() {
    let (grid, stages) = puma_problem::stages(40);
    let table = Tabulated::new(grid.clone(), stages).unwrap();
    let term = terminal(12);
    let opts = SweepOptions::default();
    let direct = continuous::run::<Fixed<12, 6>, _>(&mut table.clone(), &term, &grid, &opts, false)
        .unwrap()
        .0;
    let public = crate::sweep_continuous(&mut table.clone(), &term, &grid, &opts).unwrap();
    assert_eq!(direct.k1, public.k1);
    assert_eq!(direct.k2, public.k2);
}
