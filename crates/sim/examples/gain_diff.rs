//! Writes the built-in scenario's gain schedules (continuous and discrete, `gain_schedule`) to
//! `<prefix>.{continuous,discrete}.bin` (K1 then K2 of every knot, f64 little-endian), and with a
//! second prefix compares against those files: per method the max over knots of
//! `max|K_new - K_old| / max|K_old|` (per-knot relative) and the max entry change over the
//! max entry (global relative), for K1 and K2.
//!
//! `cargo run --release -p dualtrack-sim --example gain_diff -- /tmp/after [/tmp/before]`

use dualtrack_sim as sim;
use sim::robots::ModelRobot;
use sim::scenario::{Scenario, SweepMethod};

fn flatten(gs: &sweep::GainSchedule, k2: bool) -> Vec<Vec<f64>> {
    let mats = if k2 { &gs.k2 } else { &gs.k1 };
    mats.iter().map(|m| m.as_slice().to_vec()).collect()
}

fn compare(name: &str, new: &[Vec<f64>], old: &[Vec<f64>]) {
    let (mut per_knot, mut dmax, mut smax) = (0.0f64, 0.0f64, 0.0f64);
    for (a, b) in new.iter().zip(old) {
        let d = a
            .iter()
            .zip(b)
            .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
        let s = b.iter().fold(0.0f64, |m, y| m.max(y.abs()));
        if s > 0.0 {
            per_knot = per_knot.max(d / s);
        }
        dmax = dmax.max(d);
        smax = smax.max(s);
    }
    println!(
        "{name}: per-knot relative {per_knot:.3e}, global relative {:.3e} (max |dK| {dmax:.3e}, max |K| {smax:.3e})",
        dmax / smax
    );
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let prefix = args.get(1).expect("output prefix");
    let scenario = Scenario::builtin().expect("scenario");
    let robot = ModelRobot::from_spec(&scenario.robot).expect("robot");
    let nominal = sim::study::prepare(&scenario, &robot).expect("nominal");
    for (name, method) in [
        ("continuous", SweepMethod::Continuous),
        ("discrete", SweepMethod::Discrete),
    ] {
        let gs =
            sim::gains::gain_schedule(&robot.control, &scenario, &nominal, method).expect("gains");
        let (k1, k2) = (flatten(&gs, false), flatten(&gs, true));
        let bytes: Vec<u8> = k1
            .iter()
            .chain(&k2)
            .flatten()
            .flat_map(|v| v.to_le_bytes())
            .collect();
        std::fs::write(format!("{prefix}.{name}.bin"), bytes).expect("write");
        if let Some(old) = args.get(2) {
            let raw = std::fs::read(format!("{old}.{name}.bin")).expect("read");
            let vals: Vec<f64> = raw
                .chunks_exact(8)
                .map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes")))
                .collect();
            let (l1, l2) = (k1[0].len(), k2[0].len());
            let nk = k1.len();
            let old1: Vec<Vec<f64>> = (0..nk)
                .map(|k| vals[k * l1..(k + 1) * l1].to_vec())
                .collect();
            let off = nk * l1;
            let old2: Vec<Vec<f64>> = (0..nk)
                .map(|k| vals[off + k * l2..off + (k + 1) * l2].to_vec())
                .collect();
            compare(&format!("{name} K1"), &k1, &old1);
            compare(&format!("{name} K2"), &k2, &old2);
        }
    }
}
