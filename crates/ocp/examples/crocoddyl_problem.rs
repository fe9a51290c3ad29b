//! Writes the Crocoddyl comparison problem and box-DDP's solution of it as JSON (read by
//! `tools/crocoddyl/compare.py`): the paper's PUMA-560 task on 2000 knots of 1 ms, paper Q and
//! R, terminal weight `Q_f = 1e4 I`, the torque limits, the start disturbed by `d` rad; also
//! the forward dynamics at a few points, so the script checks that Pinocchio's model is ours.
//!
//! `cargo run --release -p dualtrack-ocp --example crocoddyl_problem -- OUT.json [d] [guess]`
//! (`guess`: start from the reference states, `BoxDdp::set_guess`, instead of the rollout of
//! the reference torques).

#[path = "../tests/common/puma.rs"]
mod puma;

use dynamics::Workspace;
use ocp::{BoxDdp, Options, TerminalMode};
use std::fmt::Write as _;
use std::time::Instant;

fn list(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{x:e}")).collect();
    format!("[{}]", items.join(","))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let out = args.get(1).ok_or("usage: crocoddyl_problem OUT.json [d]")?;
    let d: f64 = args.get(2).map_or(Ok(0.4), |s| s.parse())?;
    let n = 2000;
    let qf = 1e4;
    let (mut arm, cost, bounds, ur) = puma::problem(n, qf);
    let x0 = puma::disturbed_start(&cost, d);
    let opts = Options {
        terminal: TerminalMode::Penalty,
        ..Options::default()
    };
    let mut ddp = BoxDdp::new(12, 6, n, opts)?;
    let xr: Vec<f64> = (0..=n).flat_map(|k| cost.x_ref(k).to_vec()).collect();
    if args.get(3).is_some_and(|a| a == "guess") {
        ddp.set_guess(&xr, &ur)?;
    } else {
        ddp.set_controls(&ur)?;
    }
    let t = Instant::now();
    let rep = ddp.solve(&mut arm, &cost, &bounds, &x0)?;
    let secs = t.elapsed().as_secs_f64();
    let model = arm.model().clone();
    let mut ws = Workspace::new(&model);
    let mut checks = String::new();
    for k in [0usize, 500, 1000, 1999] {
        let x = cost.x_ref(k);
        let u = cost.u_ref(k);
        let a = ws.forward_dynamics(&model, &x[..6], &x[6..], u)?.to_vec();
        let _ = write!(
            checks,
            "{}{{\"x\":{},\"u\":{},\"a\":{}}}",
            if checks.is_empty() { "" } else { "," },
            list(x),
            list(u),
            list(&a)
        );
    }
    let armature: Vec<f64> = model.armature().collect();
    let json = format!(
        "{{\"n\":{n},\"dt\":{},\"x0\":{},\"x_ref\":{},\"u_ref\":{},\"q_diag\":{},\"r_diag\":{},\
         \"qf_diag\":{},\"limits\":{},\"armature\":{},\"checks\":[{checks}],\
         \"ours\":{{\"us\":{},\"cost\":{:e},\"iterations\":{},\"seconds\":{secs:e}}}}}",
        puma::TF / n as f64,
        list(&x0),
        list(
            &(0..=n)
                .flat_map(|k| cost.x_ref(k).to_vec())
                .collect::<Vec<_>>()
        ),
        list(&ur),
        list(&puma::Q_DIAG),
        list(&puma::R_DIAG),
        list(&[qf; 12]),
        list(bounds.upper()),
        list(&armature),
        list(ddp.controls()),
        rep.cost,
        rep.iterations,
    );
    std::fs::write(out, json)?;
    println!("{rep:?} in {:.1} ms -> {out}", secs * 1e3);
    Ok(())
}
