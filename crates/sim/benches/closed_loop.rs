//! Issue 6 bench 6: one closed-loop simulation of the built-in 2 s PUMA-560 scenario: the
//! optimal controller (precomputed gains, eq. 38/41) at 1 kHz with zero-order hold, the plant
//! (the "nominal" plant: a separate copy of the control model) integrated by RK4 with the
//! scenario's per-period step selection (2 smooth substeps, 10 across a Coulomb switch), from the disturbed start `q0 + 0.1 direction`. Also the same loop on
//! the "friction" plant.

mod common;

use criterion::{Criterion, criterion_group, criterion_main};
use dualtrack_sim as sim;
use sim::closed_loop::{LoopOptions, simulate};
use sim::controller::Optimal;
use sim::model_dynamics::ModelDynamics;
use sim::provider::RobotProvider;
use std::hint::black_box;

fn benches(c: &mut Criterion) {
    let s = common::setup();
    let n = s.nominal.n;
    let gains = s
        .robot
        .optimal_gains(&s.scenario, &s.nominal)
        .expect("gains")
        .gains;
    let d: f64 = 0.1;
    let x0: Vec<f64> = (0..2 * n)
        .map(|i| {
            if i < n {
                d.mul_add(
                    s.scenario.disturbances.direction[i],
                    s.scenario.trajectory.q0[i],
                )
            } else {
                0.0
            }
        })
        .collect();
    let opts = LoopOptions {
        substeps: s.scenario.timing.substeps,
        smooth_substeps: s.scenario.timing.smooth_substeps,
        saturation: s.scenario.timing.saturation,
        ..LoopOptions::default()
    };
    let mut g = c.benchmark_group("closed_loop_2s");
    g.sample_size(10);
    for (k, spec) in s.scenario.plants.iter().enumerate() {
        let mut plant = ModelDynamics::new(s.robot.plant_model(spec, Some(k)).expect("plant"));
        let mut ctrl = Optimal::new("optimal", s.nominal.clone(), gains.clone()).expect("ctrl");
        // Sanity (untimed): the loop runs to the end.
        let tr = simulate(&mut plant, &mut ctrl, &s.nominal, &x0, &opts).expect("simulate");
        assert_eq!(tr.t.len(), s.nominal.intervals + 1);
        g.bench_function(format!("optimal_{}_plant", spec.name), |b| {
            b.iter(|| {
                let tr = simulate(
                    &mut plant,
                    &mut ctrl,
                    black_box(&s.nominal),
                    black_box(&x0),
                    &opts,
                )
                .expect("simulate");
                black_box(tr);
            })
        });
    }
    g.finish();
}

criterion_group!(closed_loop_benches, benches);
criterion_main!(closed_loop_benches);
