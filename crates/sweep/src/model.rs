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
    if a.shape() != expected {
        return Err(SweepError::DimensionMismatch {
            t,
            what,
            expected,
            got: a.shape(),
        });
    }
    if !all_finite(a.as_slice()) {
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
    let n = a.nrows();
    let v = a.as_slice();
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

/// How [`Tabulated`] interpolates between knots.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interpolation {
    /// Piecewise linear (elementwise; a convex combination of positive definite `H_ττ` stays
    /// positive definite). Error `h²/8 · max|A⁽²⁾|` between uniform knots.
    Linear,
    /// Piecewise cubic Lagrange through the four knots around `t` (`k-1 .. k+2`, shifted inward
    /// at the ends). Error `(3/128) h⁴ · max|A⁽⁴⁾|` at mid-interval (uniform knots), the order of
    /// the RK4 sweep itself; exact at the knots. The weights can be negative, so `H_ττ` between
    /// knots is positive definite only up to that error (the sweep's Cholesky checks it).
    Cubic,
}

/// Tabulated stage matrices at knots `t[0] < ... < t[N-1]`, interpolated in between
/// ([`Interpolation`]). Outside `[t[0], t[N-1]]` the end knots are held. When the sweep grid
/// coincides with the knots the RK4 substeps never straddle a kink, so the integration keeps
/// fourth order per interval. Every stage is validated once, at construction; a matrix that is
/// the same at every knot (e.g. constant cost weights) is copied, not interpolated.
#[derive(Debug, Clone, PartialEq)]
pub struct Tabulated {
    t: Vec<f64>,
    stages: Vec<Stage>,
    n: usize,
    m: usize,
    interp: Interpolation,
    /// Per matrix (F, G, H_xx, H_xτ, H_ττ): identical at every knot.
    constant: [bool; 5],
}

impl Tabulated {
    /// Builds the table; checks the times are finite and strictly increasing and every stage has
    /// consistent shapes and finite, symmetric entries.
    pub fn new(t: Vec<f64>, stages: Vec<Stage>) -> Result<Self, SweepError> {
        Self::with_interpolation(t, stages, Interpolation::Linear)
    }

    /// [`Tabulated::new`] with the given interpolation between knots.
    pub fn with_interpolation(
        t: Vec<f64>,
        stages: Vec<Stage>,
        interp: Interpolation,
    ) -> Result<Self, SweepError> {
        if t.is_empty() || t.len() != stages.len() {
            return Err(SweepError::InvalidGrid(format!(
                "tabulated model needs as many stages as times (>= 1), got {} times and {} stages",
                t.len(),
                stages.len()
            )));
        }
        check_grid(&t)?;
        let (n, m) = stages[0].g.shape();
        for (tk, st) in t.iter().zip(&stages) {
            st.validate(n, m, *tk)?;
        }
        let first = &stages[0];
        // Shapes were checked above; whole-slice comparisons (nalgebra's element-wise `==`
        // was most of this constructor's time). Same semantics: f64 `==` per entry.
        let constant = PICK.map(|pick| {
            stages
                .iter()
                .all(|s| pick(s).as_slice() == pick(first).as_slice())
        });
        Ok(Self {
            t,
            stages,
            n,
            m,
            interp,
            constant,
        })
    }

    /// Knot times.
    pub fn times(&self) -> &[f64] {
        &self.t
    }
}

impl StageModel for Tabulated {
    fn dims(&self) -> (usize, usize) {
        (self.n, self.m)
    }
    fn stage(&mut self, t: f64, out: &mut Stage) -> Result<(), BoxError> {
        if t.is_nan() {
            return Err(Box::new(SweepError::InvalidGrid(
                "tabulated model evaluated at t = NaN".into(),
            )));
        }
        let first = &self.stages[0];
        if PICK
            .iter()
            .any(|pick| pick(out).shape() != pick(first).shape())
        {
            *out = Stage::zeros(self.n, self.m);
        }
        let (k, w) = bracket(&self.t, t);
        let nk = self.t.len();
        let outs: [&mut DMatrix<f64>; 5] = [
            &mut out.f,
            &mut out.g,
            &mut out.hxx,
            &mut out.hxu,
            &mut out.huu,
        ];
        if self.interp == Interpolation::Cubic && nk >= 4 {
            // Window of four knots around the bracket, shifted inward at the ends.
            let j0 = k.saturating_sub(1).min(nk - 4);
            let tw = [self.t[j0], self.t[j0 + 1], self.t[j0 + 2], self.t[j0 + 3]];
            let wts = lagrange4(&tw, t.clamp(self.t[0], self.t[nk - 1]));
            let st = &self.stages[j0..j0 + 4];
            for ((dst, pick), constant) in outs.into_iter().zip(PICK).zip(self.constant) {
                if constant {
                    // One whole-slice copy (same shape, checked above), not nalgebra's
                    // element-by-element `copy_from`.
                    dst.as_mut_slice().copy_from_slice(pick(first).as_slice());
                    continue;
                }
                let (a, b, c, d) = (
                    pick(&st[0]).as_slice(),
                    pick(&st[1]).as_slice(),
                    pick(&st[2]).as_slice(),
                    pick(&st[3]).as_slice(),
                );
                let src = a.iter().zip(b).zip(c.iter().zip(d));
                for (o, ((&ai, &bi), (&ci, &di))) in dst.as_mut_slice().iter_mut().zip(src) {
                    *o = wts[0] * ai + wts[1] * bi + wts[2] * ci + wts[3] * di;
                }
            }
        } else {
            let a = &self.stages[k];
            let b = &self.stages[(k + 1).min(nk - 1)];
            for (dst, pick) in outs.into_iter().zip(PICK) {
                let it = pick(a).as_slice().iter().zip(pick(b).as_slice());
                for (d, (&xa, &yb)) in dst.as_mut_slice().iter_mut().zip(it) {
                    *d = xa + w * (yb - xa);
                }
            }
        }
        Ok(())
    }

    fn prevalidated(&self) -> bool {
        // Interpolating validated knots gives finite, symmetric matrices (the same weights for
        // `a_ij` and `a_ji`), of the shapes set above.
        true
    }
}

/// The five matrices of a [`Stage`], in a fixed order (F, G, H_xx, H_xτ, H_ττ).
const PICK: [fn(&Stage) -> &DMatrix<f64>; 5] =
    [|s| &s.f, |s| &s.g, |s| &s.hxx, |s| &s.hxu, |s| &s.huu];

/// Lagrange weights of the cubic through the nodes `tw` at `t`:
/// `l_i = Π_{j≠i} (t - t_j)/(t_i - t_j)`. At a node its weight is exactly 1 and the others are
/// exactly 0 (a factor `t - t_i = 0`), so the table is reproduced bit for bit at the knots.
fn lagrange4(tw: &[f64; 4], t: f64) -> [f64; 4] {
    std::array::from_fn(|i| {
        let mut l = 1.0;
        for (j, &tj) in tw.iter().enumerate() {
            if j != i {
                l *= (t - tj) / (tw[i] - tj);
            }
        }
        l
    })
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
mod cubic_tests {
    use super::*;

    /// A stage whose F(0,0) is `p(t)`, G(0,0) = 2 (constant), H_ττ = 1.
    fn stage(v: f64) -> Stage {
        let mut s = Stage::zeros(1, 1);
        s.f[(0, 0)] = v;
        s.g[(0, 0)] = 2.0;
        s.huu[(0, 0)] = 1.0;
        s
    }

    #[test]
    fn cubic_table_is_exact_at_knots_and_for_cubic_polynomials() {
        let p = |t: f64| 1.0 - 2.0 * t + 0.5 * t * t * t;
        let t: Vec<f64> = (0..=6)
            .map(|k| 0.1 * f64::from(k) + 0.03 * f64::from(k % 2))
            .collect();
        let stages = t.iter().map(|&tk| stage(p(tk))).collect();
        let mut tab =
            Tabulated::with_interpolation(t.clone(), stages, Interpolation::Cubic).unwrap();
        assert!(tab.prevalidated());
        let mut out = Stage::zeros(1, 1);
        for &tk in &t {
            tab.stage(tk, &mut out).unwrap();
            assert_eq!(out.f[(0, 0)], p(tk), "knot {tk}");
        }
        for tq in [0.0, 0.05, 0.17, 0.31, 0.5, 0.55, 0.59] {
            tab.stage(tq, &mut out).unwrap();
            assert!((out.f[(0, 0)] - p(tq)).abs() < 1e-13, "t = {tq}");
            assert_eq!(out.g[(0, 0)], 2.0, "constant matrices are copied");
        }
        // Held outside the knots; NaN is an error, not a panic.
        tab.stage(10.0, &mut out).unwrap();
        assert_eq!(out.f[(0, 0)], p(t[6]));
        assert!(tab.stage(f64::NAN, &mut out).is_err());
    }
}
