//! Eq. (29)-(31): `M = F - G H_ττ⁻¹ H_xτᵀ`, `D = G H_ττ⁻¹ Gᵀ`, `E = H_xx - H_xτ H_ττ⁻¹ H_xτᵀ`,
//! evaluated from the user model at one time into preallocated backend matrices.

use crate::error::SweepError;
use crate::linalg::{self as la, LinAlg};
use crate::model::{Stage, StageModel};

/// Coefficients of the sweep equations at one time.
#[derive(Debug, Clone)]
pub(crate) struct Coeffs<B: LinAlg> {
    pub t: f64,
    /// `G`, n×m.
    pub g: B::Mat,
    /// `H_xτ`, n×m.
    pub hxu: B::Mat,
    /// `H_xτᵀ`, m×n.
    pub hxu_t: B::Mat,
    /// Cholesky factor of `H_ττ`, m×m.
    pub l: B::Mat,
    /// `H_ττ⁻¹ H_xτᵀ`, m×n.
    pub x: B::Mat,
    /// `H_ττ⁻¹ Gᵀ`, m×n.
    pub y: B::Mat,
    /// `M`, n×n (eq. 29).
    pub mm: B::Mat,
    /// `D`, n×n symmetric (eq. 30).
    pub d: B::Mat,
    /// `E`, n×n symmetric (eq. 31).
    pub e: B::Mat,
    /// `F` (kept for the ZOH discretization), n×n.
    pub f: B::Mat,
    /// `H_xx`, n×n.
    pub hxx: B::Mat,
    /// `H_ττ`, m×m.
    pub huu: B::Mat,
    /// `E` is diagonal (then `P E`, `E P` are column / row scalings).
    pub e_diag: bool,
    /// `H_xx` is diagonal.
    pub hxx_diag: bool,
}

impl<B: LinAlg> Coeffs<B> {
    pub fn new(n: usize, m: usize) -> Self {
        Self {
            t: f64::NAN,
            g: B::zeros(n, m),
            hxu: B::zeros(n, m),
            hxu_t: B::zeros(m, n),
            l: B::zeros(m, m),
            x: B::zeros(m, n),
            y: B::zeros(m, n),
            mm: B::zeros(n, n),
            d: B::zeros(n, n),
            e: B::zeros(n, n),
            f: B::zeros(n, n),
            hxx: B::zeros(n, n),
            huu: B::zeros(m, m),
            e_diag: false,
            hxx_diag: false,
        }
    }

    /// Loads a validated stage and forms M, D, E.
    pub fn load(&mut self, st: &Stage, t: f64) -> Result<(), SweepError> {
        self.t = t;
        la::load::<B>(&mut self.f, &st.f);
        la::load::<B>(&mut self.mm, &st.f);
        la::load::<B>(&mut self.g, &st.g);
        la::load::<B>(&mut self.hxu, &st.hxu);
        la::load::<B>(&mut self.hxx, &st.hxx);
        la::load::<B>(&mut self.e, &st.hxx);
        la::load::<B>(&mut self.huu, &st.huu);
        la::load::<B>(&mut self.l, &st.huu);
        self.hxx_diag = la::is_diagonal::<B>(&self.hxx);
        if la::cholesky::<B>(&mut self.l).is_none() {
            return Err(SweepError::NotPositiveDefinite {
                t,
                what: "H_tautau",
            });
        }
        la::load_transposed::<B>(&mut self.hxu_t, &st.hxu);
        la::load_transposed::<B>(&mut self.y, &st.g);
        la::chol_solve::<B>(&self.l, &mut self.y);
        B::mul(&mut self.d, false, 1.0, &self.g, false, &self.y);
        la::symmetrize::<B>(&mut self.d);
        if st.hxu.iter().all(|v| *v == 0.0) {
            // No cross weight (a tracking cost): X = 0, M = F and E = H_xx, so the two products
            // with X, which would only add zeros, are skipped.
            la::scale::<B>(&mut self.x, 0.0);
            la::symmetrize::<B>(&mut self.e);
            self.e_diag = self.hxx_diag;
            return Ok(());
        }
        la::copy::<B>(&mut self.x, &self.hxu_t);
        la::chol_solve::<B>(&self.l, &mut self.x);
        B::mul(&mut self.mm, true, -1.0, &self.g, false, &self.x);
        B::mul(&mut self.e, true, -1.0, &self.hxu, false, &self.x);
        la::symmetrize::<B>(&mut self.e);
        self.e_diag = la::is_diagonal::<B>(&self.e);
        Ok(())
    }
}

/// Evaluates the user model into a reusable [`Stage`] and validates it.
pub(crate) struct Evaluator<'a, Mdl: StageModel + ?Sized> {
    pub model: &'a mut Mdl,
    pub stage: Stage,
    pub n: usize,
    pub m: usize,
}

impl<Mdl: StageModel + ?Sized> std::fmt::Debug for Evaluator<'_, Mdl> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Evaluator")
            .field("n", &self.n)
            .field("m", &self.m)
            .finish_non_exhaustive()
    }
}

impl<'a, Mdl: StageModel + ?Sized> Evaluator<'a, Mdl> {
    pub fn new(model: &'a mut Mdl) -> Self {
        let (n, m) = model.dims();
        Self {
            model,
            stage: Stage::zeros(n, m),
            n,
            m,
        }
    }

    /// Evaluates the model at `t` into `c`.
    pub fn eval<B: LinAlg>(&mut self, t: f64, c: &mut Coeffs<B>) -> Result<(), SweepError> {
        self.model
            .stage(t, &mut self.stage)
            .map_err(|source| SweepError::Model { t, source })?;
        if !self.model.prevalidated() {
            self.stage.validate(self.n, self.m, t)?;
        }
        c.load(&self.stage, t)
    }
}
