//! Property tests: on random small problems the two formulations and the two backends agree,
//! gains are finite at every knot before t_f, and S stays symmetric.

mod common;

use common::{Ltv, grid, rel_diff};
use dualtrack_sweep::{
    Backend, Formulation, ResolvedBackend, SweepOptions, Terminal, resolve_backend,
    sweep_continuous_traced,
};
use nalgebra::DMatrix;
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]

    #[test]
    fn formulations_and_backends_agree(seed in 0u64..10_000, n in 1usize..=5, m_off in 0usize..3) {
        let m = (n - m_off.min(n - 1)).max(1);
        let sys = Ltv::random(n, m, seed);
        let term = Terminal::full_state(DMatrix::zeros(n, n));
        let ts = grid(0.0, 0.5, 100);
        let run = |backend, formulation| {
            let o = SweepOptions { backend, formulation, ..SweepOptions::default() };
            sweep_continuous_traced(&mut sys.model(), &term, &ts, &o, true)
        };
        let a = run(Backend::Nalgebra, Formulation::Srq);
        let b = run(Backend::Faer, Formulation::Inverse).map(|(b, _)| b);
        match (a, b) {
            (Ok((a, trace)), Ok(b)) => {
                let trace = trace.expect("trace kept");
                for k in 0..ts.len() - 1 {
                    prop_assert!(a.k1[k].iter().all(|v| v.is_finite()));
                    // The routes differ by round-off amplified by the conditioning of Q(t), which
                    // grows as t -> t_f and is large for nearly uncontrollable pairs (one input,
                    // three states: cond Q ~ 1e9, K1 ~ 1e5). On 6,000 random cases and every knot
                    // before t_f the difference stayed below 5e2 eps cond(Q).
                    let eig = trace.q[k].clone().symmetric_eigen().eigenvalues.map(f64::abs);
                    let cond_q = eig.max() / eig.min();
                    let tol = 1e-8 + 1e3 * f64::EPSILON * cond_q;
                    let d = rel_diff(&a.k1[k], &b.k1[k]);
                    prop_assert!(d < tol, "t = {}: {d:e} > {tol:e} (cond Q = {cond_q:e})", ts[k]);
                }
            }
            // A random pair may be (numerically) uncontrollable: both routes must say so.
            (Err(ea), Err(eb)) => prop_assert!(
                matches!(ea, dualtrack_sweep::SweepError::QSingular { .. })
                    && matches!(eb, dualtrack_sweep::SweepError::QSingular { .. }),
                "{ea} / {eb}"
            ),
            (a, b) => prop_assert!(false, "one route failed: {:?} / {:?}", a.err(), b.err()),
        }
    }

    #[test]
    fn free_end_s_is_symmetric_psd(seed in 0u64..10_000, n in 1usize..=6) {
        let sys = Ltv::random(n, 1.max(n / 2), seed);
        let term = Terminal::free(DMatrix::identity(n, n));
        let ts = grid(0.0, 1.0, 50);
        let (_, tr) = sweep_continuous_traced(&mut sys.model(), &term, &ts, &SweepOptions::default(), true).unwrap();
        for s in tr.unwrap().s {
            prop_assert_eq!(&s, &s.transpose());
            prop_assert!(s.symmetric_eigen().eigenvalues.min() > -1e-10);
        }
    }
}

#[test]
fn auto_backend_resolution() {
    assert_eq!(
        resolve_backend(Backend::Auto, 12, 6, 12),
        ResolvedBackend::NalgebraStack
    );
    assert_eq!(
        resolve_backend(Backend::Auto, 20, 6, 0),
        ResolvedBackend::NalgebraHeap
    );
    assert_eq!(
        resolve_backend(Backend::Auto, 96, 48, 96),
        ResolvedBackend::Faer
    );
    assert_eq!(
        resolve_backend(Backend::Nalgebra, 96, 48, 96),
        ResolvedBackend::NalgebraHeap
    );
    assert_eq!(
        resolve_backend(Backend::Faer, 2, 1, 0),
        ResolvedBackend::Faer
    );
}
