//! One cold box-DDP solve of the paper's PUMA-560 problem from a disturbed start, with its
//! report: `cargo run --release -p dualtrack-ocp --example puma_solve -- [knots] [d] [qf]`
//! (defaults 2000 knots, d = 0.4 rad, terminal constraint; `qf > 0` a terminal penalty
//! instead).

#[path = "../tests/common/puma.rs"]
mod puma;

use ocp::{BoxDdp, Options, TerminalMode};
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let n: usize = args.get(1).map_or(Ok(2000), |s| s.parse())?;
    let d: f64 = args.get(2).map_or(Ok(0.4), |s| s.parse())?;
    let qf: f64 = args.get(3).map_or(Ok(0.0), |s| s.parse())?;
    let (mut arm, cost, bounds, ur) = puma::problem(n, qf);
    let x0 = puma::disturbed_start(&cost, d);
    let terminal = if qf > 0.0 {
        TerminalMode::Penalty
    } else {
        TerminalMode::constraint(1e-6)
    };
    let opts = Options {
        terminal,
        ..Options::default()
    };
    let mut ddp = BoxDdp::new(12, 6, n, opts)?;
    ddp.set_controls(&ur)?;
    let t = Instant::now();
    let rep = ddp.solve(&mut arm, &cost, &bounds, &x0)?;
    let el = t.elapsed();
    println!("{rep:?}");
    println!("time {:.3} ms", el.as_secs_f64() * 1e3);
    let k = ddp.kkt(&mut arm, &cost, &bounds)?;
    println!("{k:?}");
    Ok(())
}
