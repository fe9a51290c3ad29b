//! A PUMA-560-sized stand-in for the gain precompute (issue 6, target 4): n = 12 states,
//! m = 6 inputs, knots at 1 ms, manipulator structure `F = [[0, I], [A(t), B(t)]]`,
//! `G = [[0], [Mi(t)]]`, `H_xx` SPD, `H_xτ` small, `H_ττ` SPD, smooth in t; fixed seed.

use super::Stage; // the including module provides `Stage`
use nalgebra::DMatrix;

/// Knot times `k · 1 ms`, `k = 0..=knots`, and the stage matrices at them.
pub fn stages(knots: usize) -> (Vec<f64>, Vec<Stage>) {
    let (n, m) = (12, 6);
    let mut seed = 0x2545_F491_4F6C_DD1D_u64;
    let mut rnd = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let mut r = |rows: usize, cols: usize, s: f64| DMatrix::from_fn(rows, cols, |_, _| s * rnd());
    let (a0, a1, b0, b1) = (r(m, m, 4.0), r(m, m, 2.0), r(m, m, 1.0), r(m, m, 0.5));
    let (mi0, mi1) = (r(m, m, 0.3), r(m, m, 0.1));
    let hxu = r(n, m, 0.05);
    let c = r(n, n, 1.0);
    let hxx = &c * c.transpose() / n as f64 + DMatrix::identity(n, n);
    let ch = r(m, m, 1.0);
    let huu = &ch * ch.transpose() / m as f64 + DMatrix::identity(m, m) * 0.5;
    let grid: Vec<f64> = (0..=knots).map(|k| k as f64 * 1e-3).collect();
    let stages = grid
        .iter()
        .map(|&t| {
            let (s1, s2) = ((3.0 * t).sin(), (1.7 * t).cos());
            let mut st = Stage::zeros(n, m);
            for i in 0..m {
                st.f[(i, m + i)] = 1.0;
            }
            let a = &a0 + &a1 * s1;
            let b = &b0 + &b1 * s2;
            let mi = DMatrix::identity(m, m) + &mi0 + &mi1 * s1;
            st.f.view_mut((m, 0), (m, m)).copy_from(&a);
            st.f.view_mut((m, m), (m, m)).copy_from(&b);
            st.g.view_mut((m, 0), (m, m)).copy_from(&mi);
            st.hxx.copy_from(&hxx);
            st.hxu.copy_from(&hxu);
            st.huu.copy_from(&(&huu * (1.0 + 0.2 * s2)));
            st
        })
        .collect();
    (grid, stages)
}
