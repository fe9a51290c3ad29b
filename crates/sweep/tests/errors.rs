//! Every error is provoked and asserted, with the time it names.

mod common;

use common::grid;
use dualtrack_sweep::{
    FnModel, Formulation, Stage, SweepError, SweepOptions, Terminal, sweep_continuous,
};
use nalgebra::DMatrix;

fn di_fill(s: &mut Stage) {
    s.f[(0, 1)] = 1.0;
    s.g[(1, 0)] = 1.0;
    s.huu[(0, 0)] = 1.0;
}

fn run(
    fill: impl FnMut(f64, &mut Stage) -> Result<(), dualtrack_sweep::BoxError>,
    term: &Terminal,
    opts: &SweepOptions,
) -> SweepError {
    let ts = grid(0.0, 1.0, 100);
    let mut model = FnModel::new(2, 1, fill);
    sweep_continuous(&mut model, term, &ts, opts).expect_err("must fail")
}

fn full() -> Terminal {
    Terminal::full_state(DMatrix::zeros(2, 2))
}

#[test]
fn huu_not_positive_definite_names_time() {
    let e = run(
        |t, s| {
            di_fill(s);
            s.huu[(0, 0)] = if t < 0.5 { -1.0 } else { 1.0 };
            Ok(())
        },
        &full(),
        &SweepOptions::default(),
    );
    match e {
        SweepError::NotPositiveDefinite { t, what } => {
            assert_eq!(what, "H_tautau");
            assert!(t < 0.5 && t > 0.48, "t = {t}");
        }
        other => panic!("wrong error {other}"),
    }
}

#[test]
fn dimension_mismatch_names_time() {
    let e = run(
        |t, s| {
            di_fill(s);
            if t < 0.3 {
                s.g = DMatrix::zeros(3, 1);
            }
            Ok(())
        },
        &full(),
        &SweepOptions::default(),
    );
    assert!(
        matches!(e, SweepError::DimensionMismatch { t, what: "G", expected: (2, 1), got: (3, 1) } if t < 0.3 && t > 0.28),
        "{e}"
    );
    // Terminal data of the wrong size is reported at t_f.
    let ts = grid(0.0, 1.0, 10);
    let mut model = FnModel::new(2, 1, |_t, s: &mut Stage| {
        di_fill(s);
        Ok(())
    });
    let e = sweep_continuous(
        &mut model,
        &Terminal::free(DMatrix::zeros(3, 3)),
        &ts,
        &SweepOptions::default(),
    )
    .unwrap_err();
    assert!(
        matches!(e, SweepError::DimensionMismatch { t, what: "S_f", .. } if t == 1.0),
        "{e}"
    );
}

#[test]
fn non_finite_input_names_time() {
    let e = run(
        |t, s| {
            di_fill(s);
            if t < 0.7 {
                s.f[(1, 0)] = f64::NAN;
            }
            Ok(())
        },
        &full(),
        &SweepOptions::default(),
    );
    assert!(
        matches!(e, SweepError::NonFinite { t, what: "F" } if t < 0.7 && t > 0.68),
        "{e}"
    );
}

#[test]
fn blow_up_names_time() {
    // Scalar ẋ = u, ½∫u², S_f = -1: S(t) = -1/(1 - (t_f - t)) escapes at t = t_f - 1.
    let ts = grid(0.0, 2.0, 200);
    let mut model = FnModel::new(1, 1, |_t, s: &mut Stage| {
        s.g[(0, 0)] = 1.0;
        s.huu[(0, 0)] = 1.0;
        Ok(())
    });
    let opts = SweepOptions {
        blowup_bound: 1e6,
        ..SweepOptions::default()
    };
    let e = sweep_continuous(
        &mut model,
        &Terminal::free(DMatrix::from_element(1, 1, -1.0)),
        &ts,
        &opts,
    )
    .unwrap_err();
    match e {
        SweepError::BlowUp { t, norm, bound } => {
            assert!(t > 0.95 && t < 1.01, "t = {t}");
            assert!(norm.is_nan() || norm > bound);
        }
        other => panic!("wrong error {other}"),
    }
}

#[test]
fn q_singular_before_tf_when_uncontrollable() {
    // x2 is not controllable: the full-state constraint is unreachable from any t < t_f.
    for formulation in [Formulation::Srq, Formulation::Inverse] {
        let opts = SweepOptions {
            formulation,
            ..SweepOptions::default()
        };
        let e = run(
            |_t, s| {
                s.g[(0, 0)] = 1.0;
                s.huu[(0, 0)] = 1.0;
                Ok(())
            },
            &full(),
            &opts,
        );
        assert!(
            matches!(e, SweepError::QSingular { t, .. } if (t - 0.99).abs() < 1e-12),
            "{formulation:?}: {e}"
        );
    }
    // Controllable only on [0, 0.5]: the constraint cannot be reached from t > 0.5.
    let e = run(
        |t, s| {
            di_fill(s);
            if t > 0.5 {
                s.g[(1, 0)] = 0.0;
            }
            Ok(())
        },
        &full(),
        &SweepOptions::default(),
    );
    assert!(
        matches!(e, SweepError::QSingular { t, .. } if t > 0.5),
        "{e}"
    );
    // A single constraint on the uncontrollable state (p = 1 < n, S,R,Q route).
    let term = Terminal {
        s_f: DMatrix::zeros(2, 2),
        psi_x: DMatrix::from_row_slice(1, 2, &[0.0, 1.0]),
    };
    let e = run(
        |_t, s| {
            s.g[(0, 0)] = 1.0;
            s.huu[(0, 0)] = 1.0;
            Ok(())
        },
        &term,
        &SweepOptions::default(),
    );
    assert!(matches!(e, SweepError::QSingular { .. }), "{e}");
}

#[test]
fn model_error_grid_and_option_errors() {
    let e = run(
        |t, s| {
            di_fill(s);
            if t < 0.2 {
                return Err("joint limit table ends".into());
            }
            Ok(())
        },
        &full(),
        &SweepOptions::default(),
    );
    assert!(matches!(e, SweepError::Model { t, .. } if t < 0.2), "{e}");
    let mut model = FnModel::new(2, 1, |_t, s: &mut Stage| {
        di_fill(s);
        Ok(())
    });
    let e = sweep_continuous(
        &mut model,
        &full(),
        &[0.0, 0.5, 0.5, 1.0],
        &SweepOptions::default(),
    )
    .unwrap_err();
    assert!(matches!(e, SweepError::InvalidGrid(_)), "{e}");
    let bad = SweepOptions {
        substeps: 0,
        ..SweepOptions::default()
    };
    let e = sweep_continuous(&mut model, &full(), &grid(0.0, 1.0, 4), &bad).unwrap_err();
    assert!(matches!(e, SweepError::InvalidOptions(_)), "{e}");
    // Asymmetric H_xx.
    let mut model = FnModel::new(2, 1, |_t, s: &mut Stage| {
        di_fill(s);
        s.hxx[(0, 1)] = 1.0;
        Ok(())
    });
    let e = sweep_continuous(
        &mut model,
        &full(),
        &grid(0.0, 1.0, 4),
        &SweepOptions::default(),
    )
    .unwrap_err();
    assert!(
        matches!(e, SweepError::NotSymmetric { what: "H_xx", .. }),
        "{e}"
    );
}
