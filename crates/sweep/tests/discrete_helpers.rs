//! The discrete sweep with helper threads (`sweep_discrete_with_helpers`) gives the schedule of
//! the sweep on one thread, bit for bit, for any number of helpers, on every backend, with a
//! helper that stalls, and reports the same errors.

mod common;

use common::{Ltv, grid};
use dualtrack_sweep::{
    Backend, FnModel, GainSchedule, Stage, SweepError, SweepOptions, Terminal, sweep_discrete,
    sweep_discrete_with_helpers,
};
use nalgebra::DMatrix;
use std::time::Duration;

fn assert_same(a: &GainSchedule, b: &GainSchedule, what: &str) {
    assert_eq!(a.t, b.t, "{what}");
    for k in 0..a.t.len() {
        assert_eq!(a.k1[k], b.k1[k], "{what}: K1 at knot {k}");
        assert_eq!(a.k2[k], b.k2[k], "{what}: K2 at knot {k}");
    }
}

/// PUMA-sized (the compile-time-sized backend, 500 periods: many times the helpers' board) and
/// a small random system with a full-state constraint (stack and faer backends; the last
/// periods take the pseudo-inverse).
#[test]
fn helpers_give_the_one_thread_schedule_bit_for_bit() {
    let ts = grid(0.0, 0.5, 500);
    let term = Terminal::full_state(DMatrix::zeros(12, 12));
    let opts = SweepOptions::default();
    let fill = common::puma_like_fill(5);
    let alone = sweep_discrete(&mut FnModel::new(12, 6, fill.clone()), &term, &ts, &opts).unwrap();
    for helpers in 1..=3 {
        let mut hs: Vec<_> = (0..helpers)
            .map(|_| FnModel::new(12, 6, fill.clone()))
            .collect();
        let gs = sweep_discrete_with_helpers(
            &mut FnModel::new(12, 6, fill.clone()),
            &mut hs,
            &term,
            &ts,
            &opts,
        )
        .unwrap();
        assert_same(&gs, &alone, &format!("PUMA-like, {helpers} helpers"));
    }

    let sys = Ltv::random(4, 2, 21);
    let term = Terminal::full_state(DMatrix::identity(4, 4) * 0.1);
    let ts = grid(0.0, 1.0, 100);
    for backend in [Backend::Auto, Backend::Faer] {
        let opts = SweepOptions {
            backend,
            ..SweepOptions::default()
        };
        let alone = sweep_discrete(&mut sys.model(), &term, &ts, &opts).unwrap();
        let mut hs = vec![sys.model(), sys.model()];
        let gs = sweep_discrete_with_helpers(&mut sys.model(), &mut hs, &term, &ts, &opts).unwrap();
        assert_same(&gs, &alone, &format!("LTV, {backend:?}"));
    }
}

/// A helper that sleeps 200 µs in every stage evaluation (longer than the recursion waits for a
/// claimed period): the recursion's thread computes those periods too; same schedule.
#[test]
fn a_stalling_helper_changes_nothing() {
    let ts = grid(0.0, 0.1, 100);
    let term = Terminal::full_state(DMatrix::zeros(12, 12));
    let opts = SweepOptions::default();
    let fill = common::puma_like_fill(7);
    let alone = sweep_discrete(&mut FnModel::new(12, 6, fill.clone()), &term, &ts, &opts).unwrap();
    let mut slow = fill.clone();
    let mut hs = vec![FnModel::new(12, 6, move |t, s: &mut Stage| {
        std::thread::sleep(Duration::from_micros(200));
        slow(t, s)
    })];
    let gs =
        sweep_discrete_with_helpers(&mut FnModel::new(12, 6, fill), &mut hs, &term, &ts, &opts)
            .unwrap();
    assert_same(&gs, &alone, "stalling helper");
}

/// A stage evaluation that fails on `[0.3, 0.31]` ends both sweeps with the same error, whichever
/// thread met it first, and so does a blow-up of the recursion; helper dims that differ from the
/// model's are an error.
#[test]
fn errors_are_those_of_the_one_thread_sweep() {
    let sys = Ltv::random(4, 2, 3);
    let failing = || {
        FnModel::new(4, 2, |t: f64, s: &mut Stage| {
            if (0.3..=0.31).contains(&t) {
                return Err(format!("no stage at t = {t}").into());
            }
            sys.fill(t, s);
            Ok(())
        })
    };
    let term = Terminal::full_state(DMatrix::zeros(4, 4));
    let ts = grid(0.0, 1.0, 200);
    let opts = SweepOptions::default();
    let alone = sweep_discrete(&mut failing(), &term, &ts, &opts).unwrap_err();
    assert!(matches!(alone, SweepError::Model { .. }), "{alone}");
    for helpers in 1..=2 {
        let mut hs: Vec<_> = (0..helpers).map(|_| failing()).collect();
        let e =
            sweep_discrete_with_helpers(&mut failing(), &mut hs, &term, &ts, &opts).unwrap_err();
        assert_eq!(e.to_string(), alone.to_string(), "{helpers} helpers");
    }
    // An error of the recursion itself (a blow-up bound below the terminal weight's size).
    let tight = SweepOptions {
        blowup_bound: 1e-3,
        ..SweepOptions::default()
    };
    let big = Terminal::free(DMatrix::identity(4, 4));
    let alone = sweep_discrete(&mut sys.model(), &big, &ts, &tight).unwrap_err();
    assert!(matches!(alone, SweepError::BlowUp { .. }), "{alone}");
    let mut hs = vec![sys.model()];
    let e = sweep_discrete_with_helpers(&mut sys.model(), &mut hs, &big, &ts, &tight).unwrap_err();
    assert_eq!(e.to_string(), alone.to_string());
    let mut wrong = vec![FnModel::new(2, 1, |_t, _s: &mut Stage| Ok(()))];
    let e =
        sweep_discrete_with_helpers(&mut sys.model(), &mut wrong, &term, &ts, &opts).unwrap_err();
    assert!(matches!(e, SweepError::InvalidOptions(_)), "{e}");
}
