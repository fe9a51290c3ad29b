//! Shared test helpers: a deterministic RNG, small dense utilities, linear closed-loop simulation.
#![allow(dead_code)]

use dualtrack_sweep::{BoxError, FnModel, GainSchedule, Stage};
use nalgebra::{DMatrix, DVector};

/// Deterministic xorshift RNG (no extra dependency).
pub struct Rng(u64);
impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }
    pub fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [-1, 1].
    pub fn sym(&mut self) -> f64 {
        2.0 * self.uniform() - 1.0
    }
    pub fn mat(&mut self, r: usize, c: usize, scale: f64) -> DMatrix<f64> {
        DMatrix::from_fn(r, c, |_, _| scale * self.sym())
    }
    /// Random SPD matrix `A Aᵀ + shift I`.
    pub fn spd(&mut self, n: usize, shift: f64) -> DMatrix<f64> {
        let a = self.mat(n, n, 1.0);
        &a * a.transpose() + DMatrix::identity(n, n) * shift
    }
}

pub fn rel_diff(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    (a - b).amax() / a.amax().max(b.amax()).max(1e-300)
}

/// Smooth random LTV problem: `F(t) = F0 + F1 sin(ωt)`, etc., `H_xx` PSD, `H_ττ` SPD, `H_xτ`
/// small enough that the joint Hessian stays PSD.
#[derive(Clone)]
pub struct Ltv {
    pub n: usize,
    pub m: usize,
    pub f0: DMatrix<f64>,
    pub f1: DMatrix<f64>,
    pub g0: DMatrix<f64>,
    pub g1: DMatrix<f64>,
    pub hxx: DMatrix<f64>,
    pub hxu: DMatrix<f64>,
    pub huu: DMatrix<f64>,
    pub omega: f64,
}

impl Ltv {
    pub fn random(n: usize, m: usize, seed: u64) -> Self {
        let mut r = Rng::new(seed);
        let huu = r.spd(m, 1.0);
        Self {
            n,
            m,
            f0: r.mat(n, n, 0.5),
            f1: r.mat(n, n, 0.3),
            g0: r.mat(n, m, 1.0),
            g1: r.mat(n, m, 0.3),
            hxx: r.spd(n, 1.0),
            hxu: r.mat(n, m, 0.05),
            huu,
            omega: 2.0,
        }
    }
    pub fn fill(&self, t: f64, s: &mut Stage) {
        let sn = (self.omega * t).sin();
        s.f.copy_from(&(&self.f0 + &self.f1 * sn));
        s.g.copy_from(&(&self.g0 + &self.g1 * (1.3 * t).cos()));
        s.hxx.copy_from(&self.hxx);
        s.hxu.copy_from(&self.hxu);
        s.huu.copy_from(&(&self.huu * (1.0 + 0.2 * sn)));
    }
    pub fn f(&self, t: f64) -> DMatrix<f64> {
        &self.f0 + &self.f1 * (self.omega * t).sin()
    }
    pub fn g(&self, t: f64) -> DMatrix<f64> {
        &self.g0 + &self.g1 * (1.3 * t).cos()
    }
    pub fn model(&self) -> FnModel<impl FnMut(f64, &mut Stage) -> Result<(), BoxError> + use<'_>> {
        FnModel::new(self.n, self.m, move |t, s: &mut Stage| {
            self.fill(t, s);
            Ok(())
        })
    }
}

/// Simulates `ẋ = F x + G u` under a sampled controller: `u = -K1(t_k) x(t_k) - K2(t_k) δψ` is
/// computed at every knot and held over the knot interval (RK4 with `sub` substeps in between).
/// This is how the schedule is meant to be used near t_f: linear interpolation of the gains in
/// t fails there because K1 ~ 1/(t_f - t) and the two terms cancel to O(1) (an O(1) velocity
/// miss for the double integrator).
pub fn closed_loop(
    f: impl Fn(f64) -> DMatrix<f64>,
    g: impl Fn(f64) -> DMatrix<f64>,
    gs: &GainSchedule,
    x0: &DVector<f64>,
    dpsi: &DVector<f64>,
    sub: usize,
) -> DVector<f64> {
    let mut x = x0.clone();
    for (idx, w) in gs.t.windows(2).enumerate() {
        assert_eq!(gs.index_at(w[0]), idx);
        let u = -(&gs.k1[idx] * &x) - &gs.k2[idx] * dpsi;
        let h = (w[1] - w[0]) / sub as f64;
        let rhs = |t: f64, x: &DVector<f64>| f(t) * x + g(t) * &u;
        for s in 0..sub {
            let t = w[0] + s as f64 * h;
            let a = rhs(t, &x);
            let b = rhs(t + 0.5 * h, &(&x + &a * (0.5 * h)));
            let c = rhs(t + 0.5 * h, &(&x + &b * (0.5 * h)));
            let d = rhs(t + h, &(&x + &c * h));
            x += (a + b * 2.0 + c * 2.0 + d) * (h / 6.0);
        }
    }
    x
}

pub fn grid(t0: f64, tf: f64, n: usize) -> Vec<f64> {
    (0..=n)
        .map(|k| t0 + (tf - t0) * k as f64 / n as f64)
        .collect()
}

/// 12-state, 6-input LTV stand-in for the PUMA-560 linearization: `ẋ = [0 I; -M⁻¹K(t) -M⁻¹C] x +
/// [0; M⁻¹(t)] u`, with the paper's diagonal weights (section 6).
pub fn puma_like_fill(seed: u64) -> impl FnMut(f64, &mut Stage) -> Result<(), BoxError> + Clone {
    let qd = [
        580.0, 100.0, 35.0, 250.0, 220.0, 40.0, 30.0, 3.5, 1.5, 1.0, 0.8, 1.0,
    ];
    let rd = [0.1, 0.04, 0.1, 0.37, 0.2, 0.35];
    let mut r = Rng::new(seed);
    let (k0, k1m, c0) = (r.spd(6, 2.0), r.mat(6, 6, 1.0), r.mat(6, 6, 0.5));
    let minv0 = r.spd(6, 1.0);
    move |t: f64, s: &mut Stage| {
        let w = (3.0 * t).sin();
        let stiff = -(&k0 + &k1m * (0.5 * w));
        let minv = &minv0 * (1.0 + 0.3 * w);
        s.f.fill(0.0);
        s.g.fill(0.0);
        s.hxx.fill(0.0);
        s.huu.fill(0.0);
        for i in 0..6 {
            s.f[(i, 6 + i)] = 1.0;
        }
        s.f.view_mut((6, 0), (6, 6)).copy_from(&(&minv * stiff));
        s.f.view_mut((6, 6), (6, 6)).copy_from(&(-(&minv * &c0)));
        s.g.view_mut((6, 0), (6, 6)).copy_from(&minv);
        for i in 0..12 {
            s.hxx[(i, i)] = qd[i];
        }
        for i in 0..6 {
            s.huu[(i, i)] = rd[i];
        }
        Ok(())
    }
}
