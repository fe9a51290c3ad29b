//! Issue 24: fully actuated problems on which the sweep once reported a reachable terminal
//! constraint unreachable. A light body (`ẍ = b u` with a large `b`, as a light distal link's
//! `A⁻¹`) makes the Riccati equation stiff on the knot grid; states in very different units give
//! `P` near `t_f` a diagonal spread of many decades. Neither may change the answer.

mod common;

use common::{grid, rel_diff};
use dualtrack_sweep::{
    FnModel, Formulation, GainSchedule, Stage, SweepOptions, Terminal, sweep_continuous,
    sweep_discrete,
};
use nalgebra::DMatrix;

/// `ẍ = b u`, cost `½∫(q₁x² + q₂ẋ² + r u²)` with `q₁ = 1e4`, `q₂ = r = 1`, position scaled:
/// the state is `(x / unit, ẋ)`.
fn light_body(
    b: f64,
    unit: f64,
) -> FnModel<impl FnMut(f64, &mut Stage) -> Result<(), dualtrack_sweep::BoxError>> {
    let (q1, q2, r) = (1e4, 1.0, 1.0);
    FnModel::new(2, 1, move |_t, s: &mut Stage| {
        s.f[(0, 1)] = 1.0 / unit;
        s.g[(1, 0)] = b;
        s.hxx[(0, 0)] = q1 * unit * unit;
        s.hxx[(1, 1)] = q2;
        s.huu[(0, 0)] = r;
        Ok(())
    })
}

/// The steady-state gain of `ẍ = w` with weights `q₁, q₂` and `ρ = r / b²` on `w = b u`:
/// `K_w = [sqrt(q₁/ρ), sqrt(q₂/ρ + 2 sqrt(q₁/ρ))]`, and `K_u = K_w / b`. For `b = 1e4` the closed
/// loop `s² + K_w2 s + K_w1` has poles near -100 and -1e4 /s: the slow one sets how fast the
/// terminal constraint's influence dies out backward from `t_f` (`e^{-200 (t_f - t)}`).
fn steady_gain(b: f64) -> [f64; 2] {
    let (q1, q2, rho) = (1e4, 1.0, 1.0 / (b * b));
    let k1 = (q1 / rho).sqrt();
    [k1 / b, (q2 / rho + 2.0 * k1).sqrt() / b]
}

fn finite(g: &GainSchedule) -> bool {
    g.k1.iter()
        .chain(&g.k2)
        .all(|k| k.iter().all(|v| v.is_finite()))
}

/// `b = 1e4` puts a closed-loop pole at 1e4 /s, ten times the 1 ms knot rate: the stiffness
/// bound shortens the RK4 steps, both formulations reach `t = 0`, and far from `t_f` the gain is
/// the algebraic Riccati equation's. The discrete sweep on the same grid gives finite gains.
#[test]
fn a_light_body_is_swept_on_a_coarse_grid() {
    let b = 1e4;
    let ts = grid(0.0, 1.0, 1000);
    let term = Terminal::full_state(DMatrix::zeros(2, 2));
    let want = steady_gain(b);
    for formulation in [Formulation::Inverse, Formulation::Srq] {
        let opts = SweepOptions {
            formulation,
            ..SweepOptions::default()
        };
        let g = sweep_continuous(&mut light_body(b, 1.0), &term, &ts, &opts).unwrap();
        assert!(finite(&g), "{formulation:?}");
        for k in [0, 500] {
            for j in 0..2 {
                let e = (g.k1[k][(0, j)] - want[j]).abs() / want[j];
                assert!(
                    e < 1e-9,
                    "{formulation:?} t = {}: K1[{j}] off by {e:e}",
                    ts[k]
                );
            }
        }
    }
    let g = sweep_discrete(
        &mut light_body(b, 1.0),
        &term,
        &ts,
        &SweepOptions::default(),
    )
    .unwrap();
    assert!(finite(&g));
}

/// A light body with its position in units of 1e6 (`x̃ = 1e-6 x`): the gains transform as
/// `K̃1 = K1 T⁻¹` and nothing else changes. The spread of `P`'s diagonal at the last knot is
/// then about 1e-18 (`3e-19` against `0.9`), which the reciprocal-condition estimate
/// `(min Lᵢᵢ / max Lᵢᵢ)²` read as a singular `P`.
#[test]
fn units_of_the_state_do_not_change_the_gains() {
    let b = 30.0;
    let ts = grid(0.0, 1.0, 1000);
    let term = Terminal::full_state(DMatrix::zeros(2, 2));
    let unit = 1e6;
    let opts = SweepOptions::default();
    for discrete in [false, true] {
        let run = |unit: f64| {
            let mut m = light_body(b, unit);
            if discrete {
                sweep_discrete(&mut m, &term, &ts, &opts)
            } else {
                sweep_continuous(&mut m, &term, &ts, &opts)
            }
        };
        let plain = run(1.0).unwrap();
        let scaled = run(unit).unwrap_or_else(|e| panic!("discrete {discrete}: {e}"));
        // The discrete sweep's last period (one input, two constraints: `Q_{N-1}` has rank one)
        // takes a pseudo-inverse, a least-squares miss in the constraint's own units: that knot
        // depends on the units by design.
        let last = if discrete { ts.len() - 2 } else { ts.len() - 1 };
        for k in 0..last {
            let mut back = scaled.k1[k].clone();
            back[(0, 0)] /= unit;
            let e = rel_diff(&back, &plain.k1[k]);
            assert!(e < 1e-8, "discrete {discrete}, t = {}: {e:e}", ts[k]);
        }
    }
}
