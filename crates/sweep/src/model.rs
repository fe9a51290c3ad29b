//! Inputs of the sweep: the stage matrices of eq. (10) and (24) along the nominal trajectory, and
//! the terminal data of eq. (34)-(35).

use crate::error::{BoxError, SweepError};
use nalgebra::DMatrix;

/// Stage matrices at one time `t`:
/// `F = ∂f/∂x` (n×n), `G = ∂f/∂τ` (n×m) of eq. (10), and the Hamiltonian second derivatives
/// `H_xx` (n×n), `H_xτ` (n×m), `H_ττ` (m×m, positive definite) of eq. (24).
#[derive(Debug, Clone, PartialEq)]
pub struct Stage {
    /// `F(t)`, n×n.
    pub f: DMatrix<f64>,
    /// `G(t)`, n×m.
    pub g: DMatrix<f64>,
    /// `H_xx(t)`, n×n, symmetric.
    pub hxx: DMatrix<f64>,
    /// `H_xτ(t)`, n×m.
    pub hxu: DMatrix<f64>,
    /// `H_ττ(t)`, m×m, symmetric positive definite.
    pub huu: DMatrix<f64>,
}

impl Stage {
    /// All-zero stage of the given dimensions (n states, m inputs).
    pub fn zeros(n: usize, m: usize) -> Self {
        Self {
            f: DMatrix::zeros(n, n),
            g: DMatrix::zeros(n, m),
            hxx: DMatrix::zeros(n, n),
            hxu: DMatrix::zeros(n, m),
            huu: DMatrix::zeros(m, m),
        }
    }

    /// Checks shapes, finiteness and symmetry of `H_xx`, `H_ττ` (positive definiteness is checked
    /// by the factorization in the sweep).
    pub fn validate(&self, n: usize, m: usize, t: f64) -> Result<(), SweepError> {
        let mats: [(&'static str, &DMatrix<f64>, (usize, usize)); 5] = [
            ("F", &self.f, (n, n)),
            ("G", &self.g, (n, m)),
            ("H_xx", &self.hxx, (n, n)),
            ("H_xtau", &self.hxu, (n, m)),
            ("H_tautau", &self.huu, (m, m)),
        ];
        for (what, a, expected) in mats {
            check_matrix(what, a, expected, t)?;
        }
        check_symmetric("H_xx", &self.hxx, t)?;
        check_symmetric("H_tautau", &self.huu, t)
    }
}

pub(crate) fn check_matrix(
    what: &'static str,
    a: &DMatrix<f64>,
    expected: (usize, usize),
    t: f64,
) -> Result<(), SweepError> {
    check_entries(what, a.shape(), a.as_slice(), expected, t)
}

/// [`check_matrix`] for a matrix given as its shape and column-major entries (`data` must hold
/// exactly `rows · cols` of them).
pub(crate) fn check_entries(
    what: &'static str,
    shape: (usize, usize),
    data: &[f64],
    expected: (usize, usize),
    t: f64,
) -> Result<(), SweepError> {
    if shape != expected || data.len() != shape.0 * shape.1 {
        return Err(SweepError::DimensionMismatch {
            t,
            what,
            expected,
            got: shape,
        });
    }
    if !all_finite(data) {
        return Err(SweepError::NonFinite { t, what });
    }
    Ok(())
}

/// Every entry finite. Branch-free over the exponent bits (an integer OR reduction, which the
/// compiler vectorizes), since this runs on every stage evaluation.
fn all_finite(v: &[f64]) -> bool {
    const EXP: u64 = 0x7ff0_0000_0000_0000;
    v.iter()
        .fold(0_u64, |acc, x| acc | u64::from(x.to_bits() & EXP == EXP))
        == 0
}

pub(crate) fn check_symmetric(
    what: &'static str,
    a: &DMatrix<f64>,
    t: f64,
) -> Result<(), SweepError> {
    check_symmetric_entries(what, a.nrows(), a.as_slice(), t)
}

/// [`check_symmetric`] for the column-major entries of an `n × n` matrix.
pub(crate) fn check_symmetric_entries(
    what: &'static str,
    n: usize,
    v: &[f64],
    t: f64,
) -> Result<(), SweepError> {
    let scale = v.iter().fold(0.0_f64, |s, x| s.max(x.abs())).max(1.0);
    let mut asym: f64 = 0.0;
    for j in 0..n {
        let col = &v[j * n..j * n + j];
        for (i, &aij) in col.iter().enumerate() {
            asym = asym.max((aij - v[i * n + j]).abs());
        }
    }
    if asym > 1e-9 * scale {
        return Err(SweepError::NotSymmetric {
            t,
            what,
            asymmetry: asym,
        });
    }
    Ok(())
}

/// Terminal data: `S_f = φ_xx + (ψ_xᵀ ν)_x` (n×n, eq. 34) and the constraint Jacobian `ψ_x`
/// (p×n, `0 ≤ p ≤ n`, eq. 35). `p = 0` means no terminal constraint.
#[derive(Debug, Clone, PartialEq)]
pub struct Terminal {
    /// `S(t_f) = φ_xx + (ψ_xᵀ ν)_x`, n×n, symmetric.
    pub s_f: DMatrix<f64>,
    /// `ψ_x`, p×n; `R(t_f) = ψ_xᵀ`.
    pub psi_x: DMatrix<f64>,
}

impl Terminal {
    /// Terminal weight only, no constraint (p = 0).
    pub fn free(s_f: DMatrix<f64>) -> Self {
        let n = s_f.nrows();
        Self {
            s_f,
            psi_x: DMatrix::zeros(0, n),
        }
    }

    /// Full-state constraint `ψ = x(t_f) - x_f` (eq. 44): `ψ_x = I`, with weight `s_f`.
    pub fn full_state(s_f: DMatrix<f64>) -> Self {
        let n = s_f.nrows();
        Self {
            s_f,
            psi_x: DMatrix::identity(n, n),
        }
    }

    /// Number of constraints p.
    pub fn p(&self) -> usize {
        self.psi_x.nrows()
    }

    pub(crate) fn validate(&self, n: usize, tf: f64) -> Result<(), SweepError> {
        check_matrix("S_f", &self.s_f, (n, n), tf)?;
        check_symmetric("S_f", &self.s_f, tf)?;
        let p = self.psi_x.nrows();
        if p > n {
            return Err(SweepError::DimensionMismatch {
                t: tf,
                what: "psi_x (p must be <= n)",
                expected: (n, n),
                got: self.psi_x.shape(),
            });
        }
        check_matrix("psi_x", &self.psi_x, (p, n), tf)
    }
}

/// A source of stage matrices, callable at any `t` in `[t0, tf]` (the integrator evaluates between
/// knots). Implementations write into `out`, which has the shapes of [`Stage::zeros`]`(n, m)`.
pub trait StageModel {
    /// `(n, m)`: number of states and of inputs.
    fn dims(&self) -> (usize, usize);
    /// Writes the stage matrices at time `t` into `out`.
    fn stage(&mut self, t: f64, out: &mut Stage) -> Result<(), BoxError>;
    /// `true` when every stage this model writes is already known to have the shapes of
    /// [`Stage::zeros`]`(n, m)`, finite entries and symmetric `H_xx`, `H_ττ` (e.g. a table checked
    /// once at construction): the sweep then skips [`Stage::validate`] at each evaluation.
    fn prevalidated(&self) -> bool {
        false
    }
    /// Does one piece of work that later evaluations will need (e.g. a knot a table will read,
    /// computed ahead), returning `false` when there is none. The discrete sweep with helper
    /// threads ([`crate::sweep_discrete_with_helpers`]) calls it on the recursion's thread while
    /// the period it needs is still being discretized; the default has nothing to do.
    fn work_ahead(&mut self) -> bool {
        false
    }
    /// Which of the stage matrices (`F`, `G`, `H_xx`, `H_xτ`, `H_ττ`, in that order) are the
    /// same at every `t` (e.g. constant cost weights): the sweep then reuses what it derived
    /// from them at its first evaluation (the factor of `H_ττ`, `H_xx`'s diagonality, ...)
    /// instead of checking at every evaluation that they did not change. A block marked here
    /// must have the same bits at every call. The default marks none.
    fn constant_blocks(&self) -> [bool; 5] {
        [false; 5]
    }
    /// [`StageModel::stage`] into an `out` that already holds this model's stage at an earlier
    /// `t` (the sweep's evaluations after its first): the blocks marked by
    /// [`StageModel::constant_blocks`] may be left as they are. The default writes them all.
    fn stage_update(&mut self, t: f64, out: &mut Stage) -> Result<(), BoxError> {
        self.stage(t, out)
    }
}

/// A [`StageModel`] from a closure `FnMut(t, &mut Stage) -> Result<(), BoxError>`.
///
/// ```
/// use dualtrack_sweep::{FnModel, Stage, StageModel};
/// let mut model = FnModel::new(1, 1, |_t: f64, s: &mut Stage| {
///     s.g[(0, 0)] = 1.0;
///     s.huu[(0, 0)] = 1.0;
///     Ok(())
/// });
/// let mut st = Stage::zeros(1, 1);
/// model.stage(0.5, &mut st).unwrap();
/// assert_eq!(st.g[(0, 0)], 1.0);
/// ```
pub struct FnModel<C> {
    n: usize,
    m: usize,
    f: C,
}

impl<C> std::fmt::Debug for FnModel<C> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FnModel")
            .field("n", &self.n)
            .field("m", &self.m)
            .finish_non_exhaustive()
    }
}

impl<C> FnModel<C>
where
    C: FnMut(f64, &mut Stage) -> Result<(), BoxError>,
{
    /// Wraps closure `f` for a system with `n` states and `m` inputs.
    pub fn new(n: usize, m: usize, f: C) -> Self {
        Self { n, m, f }
    }
}

impl<C> StageModel for FnModel<C>
where
    C: FnMut(f64, &mut Stage) -> Result<(), BoxError>,
{
    fn dims(&self) -> (usize, usize) {
        (self.n, self.m)
    }
    fn stage(&mut self, t: f64, out: &mut Stage) -> Result<(), BoxError> {
        (self.f)(t, out)
    }
}

/// Index `k` and weight `w ∈ [0, 1]` with `t ≈ (1-w) t[k] + w t[k+1]`; clamps outside the range.
pub(crate) fn bracket(ts: &[f64], t: f64) -> (usize, f64) {
    let n = ts.len();
    if n < 2 || t <= ts[0] {
        return (0, 0.0);
    }
    if t >= ts[n - 1] {
        return (n - 2, 1.0);
    }
    // First index with ts[i] > t, minus one.
    let k = ts.partition_point(|&x| x <= t) - 1;
    let w = (t - ts[k]) / (ts[k + 1] - ts[k]);
    (k, w)
}

/// [`bracket`], trying the interval `hint` and the one below it first (the sweep runs down the
/// grid): the same `(k, w)`.
pub(crate) fn bracket_from(ts: &[f64], t: f64, hint: usize) -> (usize, f64) {
    let n = ts.len();
    if n >= 2 && ts[0] < t && t < ts[n - 1] {
        for k in [hint, hint.wrapping_sub(1)] {
            if k < n - 1 && ts[k] <= t && t < ts[k + 1] {
                return (k, (t - ts[k]) / (ts[k + 1] - ts[k]));
            }
        }
    }
    bracket(ts, t)
}

/// Finite, strictly increasing.
pub(crate) fn check_grid(t: &[f64]) -> Result<(), SweepError> {
    if t.iter().any(|v| !v.is_finite()) {
        return Err(SweepError::InvalidGrid("non-finite time".into()));
    }
    if let Some(w) = t.windows(2).find(|w| w[1] <= w[0]) {
        return Err(SweepError::InvalidGrid(format!(
            "times must be strictly increasing ({} then {})",
            w[0], w[1]
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `bracket_from` gives `bracket`'s answer for every hint, at knots, between them and
    /// outside the grid.
    #[test]
    fn bracket_from_any_hint_is_bracket() {
        let ts: Vec<f64> = (0..=20)
            .map(|k| 0.1 * f64::from(k) + 0.01 * f64::from(k % 3))
            .collect();
        let mut queries: Vec<f64> = ts.clone();
        queries.extend(ts.windows(2).map(|w| 0.5 * (w[0] + w[1])));
        queries.extend([-1.0, 5.0, ts[0], ts[20]]);
        for &t in &queries {
            let expect = bracket(&ts, t);
            for hint in [0, 1, 5, 19, 20, 21, usize::MAX] {
                let got = bracket_from(&ts, t, hint);
                assert!(
                    got.0 == expect.0 && got.1.to_bits() == expect.1.to_bits(),
                    "t = {t}, hint {hint}: {got:?} vs {expect:?}"
                );
            }
        }
    }
}
