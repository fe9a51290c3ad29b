//! One cold box-DDP solve of the paper's PUMA-560 problem from a disturbed start, with its
//! report: `cargo run --release -p dualtrack-ocp --example puma_solve -- [knots] [d] [qf]
//! [gn|exact]` (defaults 2000 knots, d = 0.4 rad, terminal constraint, Gauss-Newton; `qf > 0`
//! a terminal penalty instead; `exact` the full-DDP backward pass).

#[path = "../tests/common/puma.rs"]
mod puma;

use ocp::{BoxDdp, Hessian, Options, TerminalMode};
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let n: usize = args.get(1).map_or(Ok(2000), |s| s.parse())?;
    let d: f64 = args.get(2).map_or(Ok(0.4), |s| s.parse())?;
    let qf: f64 = args.get(3).map_or(Ok(0.0), |s| s.parse())?;
    let hessian = match args.get(4).map(String::as_str) {
        None | Some("gn") => Hessian::GaussNewton,
        Some("exact") => Hessian::Exact,
        Some(other) => return Err(format!("unknown Hessian {other}: gn or exact").into()),
    };
    let (mut arm, cost, bounds, ur) = puma::problem(n, qf);
    let x0 = puma::disturbed_start(&cost, d);
    let terminal = if qf > 0.0 {
        TerminalMode::Penalty
    } else {
        TerminalMode::constraint(1e-6)
    };
    let opts = Options {
        terminal,
        hessian,
        ..Options::default()
    };
    let mut ddp = BoxDdp::new(12, 6, n, opts)?;
    ddp.set_controls(&ur)?;
    let t = Instant::now();
    let rep = ddp.solve(&mut arm, &cost, &bounds, &x0)?;
    let el = t.elapsed();
    println!("{rep:?}");
    println!(
        "time {:.3} ms, {:.3} ms per iteration",
        el.as_secs_f64() * 1e3,
        el.as_secs_f64() * 1e3 / rep.iterations.max(1) as f64
    );
    let k = ddp.kkt(&mut arm, &cost, &bounds)?;
    println!("{k:?}");
    Ok(())
}
