//! Issue 6 bench 5: one control tick of the optimal controller for the PUMA-560 (6 joints, 12
//! states): gain lookup plus `tau = tau0 - K1 dx` (eq. 38 with `dpsi = 0`, eq. 41). This is what
//! runs in real time, so it must not allocate: a counting global allocator (`stats_alloc`)
//! checks every tick of two full passes over the 2000 ticks before timing, and the bench aborts
//! if any allocation happened.
//!
//! - `optimal_controller`: `Controller::torque` of `sim::controller::Optimal` with the
//!   scenario's `ScheduleGains`: desired `x0(t)` from the analytic path, `tau0(t)` interpolated,
//!   zero-order-hold `K1` lookup (`GainSchedule::index_at`), the 6 x 12 product;
//! - `schedule_lookup`: the bare `GainSchedule` path: `index_at(t)`, then
//!   `tau0[k] - K1[k] (x - x0[k])` on the knot values.
//!
//! Each iteration advances to the next tick (cycling through the 2 s), with a measured state
//! off the nominal.

mod common;

use criterion::{Criterion, criterion_group, criterion_main};
use dualtrack_sim as sim;
use sim::controller::{Controller, Optimal};
use sim::provider::RobotProvider;
use sim::scenario::SweepMethod;
use stats_alloc::{INSTRUMENTED_SYSTEM, Region, StatsAlloc};
use std::alloc::System;
use std::hint::black_box;
use sweep::GainSchedule;

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

const N: usize = 6;

/// `tau = tau0[k] - K1[k] (x - x0[k])` at the knot at or before `t`.
#[inline]
fn schedule_tick(gs: &GainSchedule, t: f64, x: &[f64; 2 * N], tau: &mut [f64; N]) {
    let k = gs.index_at(t);
    let (k1, x0, tau0) = (&gs.k1[k], &gs.x0[k], &gs.tau0[k]);
    let mut dx = [0.0; 2 * N];
    for j in 0..2 * N {
        dx[j] = x[j] - x0[j];
    }
    for i in 0..N {
        // Plain multiply-add: `f64::mul_add` is a libm call on the baseline x86-64 target.
        let mut fb = 0.0f64;
        for j in 0..2 * N {
            fb += k1[(i, j)] * dx[j];
        }
        tau[i] = tau0[i] - fb;
    }
}

fn benches(c: &mut Criterion) {
    let s = common::setup();
    let nominal = &s.nominal;
    assert_eq!(nominal.n, N);
    let ticks = nominal.intervals;
    let h = nominal.h;
    let times: Vec<f64> = (0..ticks).map(|k| k as f64 * h).collect();
    // Measured states: the nominal plus a fixed offset (0.01 rad, 0.02 rad/s, alternating signs).
    let states: Vec<[f64; 2 * N]> = (0..ticks)
        .map(|k| {
            let (q, qd) = (nominal.row(&nominal.q, k), nominal.row(&nominal.qd, k));
            core::array::from_fn(|j| {
                let sign = if j % 2 == 0 { 1.0 } else { -1.0 };
                if j < N {
                    0.01f64.mul_add(sign, q[j])
                } else {
                    0.02f64.mul_add(sign, qd[j - N])
                }
            })
        })
        .collect();
    let gains = s
        .robot
        .optimal_gains(&s.scenario, nominal)
        .expect("gains")
        .gains;
    let mut ctrl = Optimal::new("optimal", nominal.clone(), gains).expect("controller");
    let gs = sim::gains::gain_schedule(
        &s.robot.control,
        &s.scenario,
        nominal,
        SweepMethod::Continuous,
    )
    .expect("schedule");

    // The counter works: one deliberate allocation is seen.
    let probe = Region::new(GLOBAL);
    black_box(Vec::<f64>::with_capacity(black_box(16)));
    let seen = probe.change().allocations;
    assert!(seen >= 1, "the counting allocator missed an allocation");

    // Untimed checks: both paths agree at the knots, and no tick allocates.
    let (mut ta, mut tb) = ([0.0; N], [0.0; N]);
    let mut worst = 0.0f64;
    let region = Region::new(GLOBAL);
    for _ in 0..2 {
        for (t, x) in times.iter().zip(&states) {
            ctrl.torque(*t, x, &mut ta).expect("tick");
            schedule_tick(&gs, *t, x, &mut tb);
            for i in 0..N {
                worst = worst.max((ta[i] - tb[i]).abs());
            }
        }
    }
    let stats = region.change();
    println!(
        "[alloc] {} ticks x 2 paths: {} allocations, {} reallocations, {} bytes",
        2 * ticks,
        stats.allocations,
        stats.reallocations,
        stats.bytes_allocated
    );
    assert_eq!(
        stats.allocations + stats.reallocations,
        0,
        "a tick allocated"
    );
    println!("[check] optimal_controller vs schedule_lookup at the knots: max |dtau| {worst:.2e}");
    assert!(worst < 1e-6, "the two tick paths disagree by {worst:e}");

    let mut g = c.benchmark_group("control_tick");
    let mut k = 0usize;
    g.bench_function("optimal_controller", |b| {
        b.iter(|| {
            k = if k + 1 == ticks { 0 } else { k + 1 };
            ctrl.torque(black_box(times[k]), black_box(&states[k]), &mut ta)
                .expect("tick");
            black_box(&ta);
        })
    });
    g.bench_function("schedule_lookup", |b| {
        b.iter(|| {
            k = if k + 1 == ticks { 0 } else { k + 1 };
            schedule_tick(&gs, black_box(times[k]), black_box(&states[k]), &mut tb);
            black_box(&tb);
        })
    });
    g.finish();
}

criterion_group!(tick_benches, benches);
criterion_main!(tick_benches);
