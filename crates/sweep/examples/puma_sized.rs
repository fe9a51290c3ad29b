//! One continuous sweep of a PUMA-560-sized problem (n = 12, m = 6, full-state constraint,
//! 2000 knots at 1 ms, tabulated stage matrices from a fixed seed), for profiling:
//!
//! `valgrind --tool=callgrind target/release/examples/puma_sized [knots] [substeps] [backend]`
//! with backend one of `auto` (default), `nalgebra`, `faer`; a fourth argument `halve` also runs
//! with twice the substeps and prints the max relative change of K1 (knots `t ≤ t_f - 50 ms`).

use dualtrack_sweep::{Backend, Stage, SweepOptions, Tabulated, Terminal, sweep_continuous};
use nalgebra::DMatrix;

#[path = "../benches/support/puma_problem.rs"]
mod puma_problem;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let knots: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(2000);
    let substeps: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(4);
    let backend = match args.get(3).map(String::as_str) {
        Some("nalgebra") => Backend::Nalgebra,
        Some("faer") => Backend::Faer,
        _ => Backend::Auto,
    };
    let (grid, stages): (Vec<f64>, Vec<Stage>) = puma_problem::stages(knots);
    let mut model = Tabulated::new(grid.clone(), stages).expect("valid table");
    let term = Terminal::full_state(DMatrix::zeros(12, 12));
    let opts = SweepOptions {
        backend,
        substeps,
        ..SweepOptions::default()
    };
    let t0 = std::time::Instant::now();
    let gs = sweep_continuous(&mut model, &term, &grid, &opts).expect("sweep");
    let el = t0.elapsed();
    if args.get(4).map(String::as_str) == Some("halve") {
        let fine = SweepOptions {
            substeps: 2 * substeps,
            ..opts.clone()
        };
        let gf = sweep_continuous(&mut model, &term, &grid, &fine).expect("sweep");
        let tf = grid[grid.len() - 1];
        let (mut away, mut near) = (0.0_f64, 0.0_f64);
        for k in 0..grid.len() - 1 {
            let d = (&gs.k1[k] - &gf.k1[k]).amax() / gf.k1[k].amax();
            if grid[k] <= tf - 0.05 {
                away = away.max(d);
            } else {
                near = near.max(d);
            }
        }
        println!(
            "substeps {substeps} -> {}: max rel change of K1 {away:.2e} (t <= t_f - 50 ms), {near:.2e} (last 50 ms)",
            2 * substeps
        );
    }
    println!(
        "knots {knots} substeps {substeps} {backend:?}: {:.3} ms, K1[0][0,0] = {:.15e}",
        el.as_secs_f64() * 1e3,
        gs.k1[0][(0, 0)]
    );
}
