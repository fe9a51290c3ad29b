//! Gain schedule: evaluation, JSON schema and round trip, CSV; tabulated models.

mod common;

use common::{Ltv, grid, rel_diff};
use dualtrack_sweep::{
    GainSchedule, Stage, StageModel, SweepOptions, Tabulated, Terminal, sweep_continuous,
};
use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;

fn schedule() -> GainSchedule {
    let sys = Ltv::random(3, 2, 4);
    let term = Terminal {
        s_f: DMatrix::identity(3, 3),
        psi_x: DMatrix::from_row_slice(1, 3, &[1.0, 0.0, 0.0]),
    };
    sweep_continuous(
        &mut sys.model(),
        &term,
        &grid(0.0, 1.0, 10),
        &SweepOptions::default(),
    )
    .unwrap()
}

#[test]
fn json_schema_and_round_trip() {
    let mut gs = schedule();
    let x0 = (0..gs.len())
        .map(|k| DVector::from_element(3, k as f64))
        .collect();
    let tau0 = (0..gs.len())
        .map(|k| DVector::from_element(2, -(k as f64)))
        .collect();
    gs.set_nominal(x0, tau0).unwrap();
    let json = gs.to_json().unwrap();
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    for key in ["t", "K1", "K2", "x0", "tau0"] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    // K1[k][i][j] is row i, column j of K1(t_k).
    assert_eq!(v["K1"][4][1][2].as_f64().unwrap(), gs.k1[4][(1, 2)]);
    assert_eq!(v["K2"][4][1][0].as_f64().unwrap(), gs.k2[4][(1, 0)]);
    assert_eq!(v["K1"][0].as_array().unwrap().len(), 2);
    assert_eq!(v["K1"][0][0].as_array().unwrap().len(), 3);
    let back = GainSchedule::from_json(&json).unwrap();
    assert_eq!(back, gs);
    // Ragged or inconsistent input is rejected.
    let bad = json.replacen("\"t\":[0.0,", "\"t\":[", 1);
    assert!(GainSchedule::from_json(&bad).is_err());
}

#[test]
fn csv_has_one_row_per_knot() {
    let gs = schedule();
    let mut buf = Vec::new();
    gs.write_csv(&mut buf).unwrap();
    let text = String::from_utf8(buf).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), gs.len() + 1);
    let header: Vec<&str> = lines[0].split(',').collect();
    assert_eq!(header.len(), 1 + 2 * 3 + 2);
    assert_eq!(header[1], "K1_0_0");
    assert_eq!(header[3 + 1], "K1_1_0");
    let row: Vec<f64> = lines[3].split(',').map(|x| x.parse().unwrap()).collect();
    assert_eq!(row[0], gs.t[2]);
    assert_eq!(row[1 + 3 + 2], gs.k1[2][(1, 2)]);
}

#[test]
fn evaluation_interpolates_without_allocation() {
    let gs = schedule();
    let (m, n, p) = gs.dims();
    let mut k1 = DMatrix::zeros(m, n);
    let mut k2 = DMatrix::zeros(m, p);
    let tm = 0.5 * (gs.t[3] + gs.t[4]);
    gs.gains_at(tm, &mut k1, &mut k2).unwrap();
    let expect = (&gs.k1[3] + &gs.k1[4]) * 0.5;
    assert!(rel_diff(&k1, &expect) < 1e-15);
    gs.gains_at(gs.t[3], &mut k1, &mut k2).unwrap();
    assert_eq!(k1, gs.k1[3]);
    gs.gains_at(-5.0, &mut k1, &mut k2).unwrap();
    assert_eq!(k1, gs.k1[0]);
    assert_eq!(gs.index_at(tm), 3);
    assert_eq!(gs.index_at(gs.t[4]), 4);
    assert_eq!(gs.index_at(99.0), gs.len() - 1);
    let mut wrong = DMatrix::zeros(n, m);
    assert!(gs.gains_at(tm, &mut wrong, &mut k2).is_err());
    let mut x = DVector::zeros(n);
    let mut u = DVector::zeros(m);
    assert!(
        gs.nominal_at(tm, &mut x, &mut u).is_err(),
        "nominal not filled in yet"
    );
}

#[test]
fn tabulated_model_matches_closure() {
    let sys = Ltv::random(4, 2, 8);
    let term = Terminal::full_state(DMatrix::zeros(4, 4));
    let ts = grid(0.0, 1.0, 1000);
    let mut closure = sys.model();
    let stages: Vec<Stage> = ts
        .iter()
        .map(|&t| {
            let mut s = Stage::zeros(4, 2);
            closure.stage(t, &mut s).unwrap();
            s
        })
        .collect();
    let mut table = Tabulated::new(ts.clone(), stages).unwrap();
    let a = sweep_continuous(&mut table, &term, &ts, &SweepOptions::default()).unwrap();
    let b = sweep_continuous(&mut sys.model(), &term, &ts, &SweepOptions::default()).unwrap();
    // Linear interpolation between 1 ms knots: O(h²) model error at the RK4 midpoints, amplified
    // near t_f where K1 ~ 1/(t_f - t)² (measured 4.2e-5).
    let worst = (0..ts.len() - 1)
        .filter(|&k| ts[k] < 0.95)
        .map(|k| rel_diff(&a.k1[k], &b.k1[k]))
        .fold(0.0, f64::max);
    eprintln!("tabulated (linear, 1 ms) vs closure: K1 rel diff {worst:e}");
    assert!(worst < 1e-4, "{worst:e}");
    assert!(Tabulated::new(vec![0.0, 0.0], vec![Stage::zeros(1, 1), Stage::zeros(1, 1)]).is_err());
}

/// The definition `index_at` must reproduce: the last knot `t_k <= t`, clamped to `[0, len-1]`
/// (on increasing knots; `NaN` compares false, so it gives 0).
fn index_by_search(ts: &[f64], t: f64) -> usize {
    ts.partition_point(|&x| x <= t).saturating_sub(1)
}

fn schedule_on(t: Vec<f64>) -> GainSchedule {
    GainSchedule {
        k1: vec![DMatrix::zeros(1, 1); t.len()],
        k2: vec![DMatrix::zeros(1, 0); t.len()],
        t,
        x0: vec![],
        tau0: vec![],
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// The uniform-guess lookup equals the binary search on even grids (built as `k h` and as
    /// running sums, whose round-off moves the guess), on jittered and on graded grids (where
    /// the guess is far off and the fallback runs), at random times, at the knots and one ulp
    /// either side of them, outside the grid and at NaN and infinities.
    #[test]
    fn index_at_is_the_last_knot_at_or_before_t(
        len in 1usize..3000,
        t0 in -5.0f64..5.0,
        h in 1e-6f64..1.0,
        kind in 0usize..4,
        jitter in 0.0f64..0.95,
        seed in any::<u64>(),
        probes in proptest::collection::vec(-0.2f64..1.2, 40),
    ) {
        let mut rng = seed | 1;
        let mut unit = move || {
            rng ^= rng << 13;
            rng ^= rng >> 7;
            rng ^= rng << 17;
            (rng >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut ts = Vec::with_capacity(len);
        let mut t = t0;
        for k in 0..len {
            ts.push(if kind == 0 { t0 + k as f64 * h } else { t });
            t += match kind {
                1 => h,
                // Graded: the steps shrink geometrically towards the end.
                2 => h * 0.995f64.powi(k as i32),
                _ => h * (1.0 + jitter * (2.0 * unit() - 1.0)),
            };
        }
        let gs = schedule_on(ts.clone());
        let span = ts[len - 1] - ts[0];
        let mut times: Vec<f64> = probes.iter().map(|p| ts[0] + p * span).collect();
        for &x in ts.iter().step_by(len.div_ceil(50)) {
            times.extend([x, x.next_down(), x.next_up()]);
        }
        times.extend([f64::NAN, f64::INFINITY, f64::NEG_INFINITY, ts[len - 1], ts[0]]);
        for t in times {
            prop_assert_eq!(gs.index_at(t), index_by_search(&ts, t), "t = {:e}", t);
        }
    }
}

#[test]
fn index_at_on_an_empty_or_single_knot_schedule() {
    assert_eq!(schedule_on(vec![]).index_at(1.0), 0);
    let one = schedule_on(vec![0.5]);
    for t in [f64::NAN, -1.0, 0.5, 2.0] {
        assert_eq!(one.index_at(t), 0);
    }
}
