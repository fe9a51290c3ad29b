// TEMPORARY (not committed): fastest-batch timing and output hash of second_order / linearize.
use std::hint::black_box;
use std::time::Instant;
fn main() {
    let rigid = puma560::rigid_model();
    let mut ws = dynamics::Workspace::new(&rigid);
    let q = [0.3, -0.7, 1.1, 0.4, -0.9, 0.6];
    let qd = [0.5, -0.2, 0.8, -1.0, 0.3, 0.7];
    let qdd = [0.1, 0.9, -0.4, 0.6, -0.8, 0.2];
    let reps: usize = std::env::var("REPS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(2000);
    let what = std::env::var("WHAT").unwrap_or_else(|_| "so".into());
    // hash over pseudo-random states
    let mut seed = 12345u64;
    let mut rnd = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64) * 4.0 - 2.0
    };
    let (mut h1, mut h2) = (0u64, 0u64);
    for _ in 0..2000 {
        let mut x = [[0.0; 6]; 3];
        for r in x.iter_mut() {
            for v in r.iter_mut() {
                *v = rnd();
            }
        }
        let so = ws.second_order(&rigid, &x[0], &x[1], &x[2]).unwrap();
        for t in [&so.d2tau_dq2, &so.d2tau_dq_dqd, &so.d2tau_dqd2] {
            for v in t.as_slice() {
                h1 = h1.rotate_left(5) ^ v.to_bits();
            }
        }
        for v in so.dm_dq.as_slice() {
            h2 = h2.rotate_left(5) ^ v.to_bits();
        }
    }
    println!("hash hess {h1:016x} dm {h2:016x}");
    let mut best = f64::MAX;
    for _ in 0..reps {
        let t = Instant::now();
        for _ in 0..20 {
            if what == "so" {
                let so = ws
                    .second_order(&rigid, black_box(&q), black_box(&qd), black_box(&qdd))
                    .unwrap();
                black_box(so);
            } else {
                let l = ws
                    .linearize(&rigid, black_box(&q), black_box(&qd), black_box(&qdd))
                    .unwrap();
                black_box(l);
            }
        }
        best = best.min(t.elapsed().as_secs_f64() / 20.0);
    }
    println!("{what} fastest batch {:.3} us", best * 1e6);
}
