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
    /// `M` (continuous) or `F` (ZOH) has top rows `[0 | I]` (module `linalg::structure`).
    pub shift_top: bool,
    /// `x` holds zeros (set by a load without cross weight).
    x_zero: bool,
    /// `H_xτ = 0` exactly (a tracking cost): the ZOH skips its products and sums, which would
    /// only add zeros.
    pub hxu_zero: bool,
    /// `hxx`, `hxx_diag` hold a loaded `H_xx`.
    hxx_current: bool,
    /// `l` is the Cholesky factor of the current `huu` (a later load with the same `H_ττ`
    /// bits, e.g. constant input weights, reuses it).
    l_current: bool,
    /// `l` is diagonal (a diagonal `H_ττ`): solves with it scale rows.
    l_diag: bool,
    /// `e`, `e_diag` are `E = H_xx` of the current `hxx` with no cross weight (a later load with
    /// the same `H_xx` bits and no cross weight reuses them).
    e_current: bool,
    /// The last load succeeded (see `load`'s `cost_unchanged`).
    cost_loaded: bool,
    /// Loads serve the ZOH discretization only (`f`, `g`, `hxx`, `hxu`, `huu`, `hxx_diag`; the
    /// `H_ττ` factor is still formed, as the positive-definiteness check): `M`, `D`, `E` and
    /// their factors are not formed. Otherwise `f` is not loaded (the continuous sweep uses `M`).
    zoh_only: bool,
}

/// `a` holds exactly the bits of the packed column-major `b` (a cache test: `-0.0` and `0.0`
/// differ, NaN equals itself).
fn same_bits<B: LinAlg>(a: &B::Mat, b: &[f64]) -> bool {
    let (r, c) = B::shape(a);
    // Branch-free: OR of the XORed bit patterns, column by column (vectorizes; this runs on
    // every stage load).
    b.len() == r * c
        && (0..c).fold(0_u64, |acc, j| {
            B::col(a, j)
                .iter()
                .zip(&b[j * r..(j + 1) * r])
                .fold(acc, |acc, (x, y)| acc | (x.to_bits() ^ y.to_bits()))
        }) == 0
}

/// Every entry is `±0.0` (branch-free: the OR of the bit patterns without the sign bit).
fn all_zero(v: &[f64]) -> bool {
    v.iter().fold(0_u64, |acc, x| acc | (x.to_bits() << 1)) == 0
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
            shift_top: false,
            hxu_zero: false,
            x_zero: false,
            hxx_current: false,
            l_current: false,
            l_diag: false,
            e_current: false,
            cost_loaded: false,
            zoh_only: false,
        }
    }

    /// Coefficients for the ZOH discretization only (see `zoh_only`).
    pub fn new_zoh(n: usize, m: usize) -> Self {
        Self {
            zoh_only: true,
            ..Self::new(n, m)
        }
    }

    /// `b = H_ττ⁻¹ b` with the factor `l` (a row scaling when it is diagonal).
    pub fn solve_huu(&self, b: &mut B::Mat) {
        la::solve_factor::<B>(&self.l, self.l_diag, b);
    }

    /// Loads a validated stage and forms M, D, E. A matrix with the same bits as at the previous
    /// load of this `Coeffs` (constant weights `H_ττ`, `H_xx`) keeps its derived quantities (the
    /// Cholesky factor of `H_ττ`; `E`, its diagonality), which are then bit-identical to a
    /// recomputation.
    ///
    /// `cost_unchanged`: `H_xx`, `H_xτ`, `H_ττ` have the bits of this `Coeffs`' last load, if
    /// that load succeeded (a model whose cost blocks are constant,
    /// [`StageModel::constant_blocks`]): they are neither compared nor loaded again.
    pub fn load(&mut self, st: &Stage, t: f64, cost_unchanged: bool) -> Result<(), SweepError> {
        self.t = t;
        let keep = cost_unchanged && self.cost_loaded;
        self.cost_loaded = false;
        let (huu_same, hxx_same, cross_zero) = if keep {
            (true, true, self.hxu_zero)
        } else {
            (
                self.l_current && same_bits::<B>(&self.huu, st.huu.as_slice()),
                self.hxx_current && same_bits::<B>(&self.hxx, st.hxx.as_slice()),
                all_zero(st.hxu.as_slice()),
            )
        };
        self.hxu_zero = cross_zero;
        if self.zoh_only {
            la::load::<B>(&mut self.f, &st.f);
        } else {
            la::load::<B>(&mut self.mm, &st.f);
        }
        la::load::<B>(&mut self.g, &st.g);
        if !keep {
            la::load::<B>(&mut self.hxu, &st.hxu);
        }
        if !hxx_same {
            // `e` no longer belongs to `hxx` (even if this load fails below).
            self.e_current = false;
            la::load::<B>(&mut self.hxx, &st.hxx);
            self.hxx_diag = la::is_diagonal::<B>(&self.hxx);
            self.hxx_current = true;
        }
        if !huu_same {
            self.l_current = false;
            la::load::<B>(&mut self.huu, &st.huu);
            la::load::<B>(&mut self.l, &st.huu);
            if la::cholesky::<B>(&mut self.l).is_none() {
                return Err(SweepError::NotPositiveDefinite {
                    t,
                    what: "H_tautau",
                });
            }
            self.l_diag = la::is_diagonal::<B>(&self.l);
            self.l_current = true;
        }
        if self.zoh_only {
            self.shift_top = la::is_shift_top::<B>(&self.f);
            self.cost_loaded = true;
            return Ok(());
        }
        if !keep {
            la::load_transposed::<B>(&mut self.hxu_t, &st.hxu);
        }
        la::load_transposed::<B>(&mut self.y, &st.g);
        if la::is_zero_top::<B>(&self.g) {
            // G = [[0], [A⁻¹]]: D has only its lower-right block (same bits), symmetrized.
            B::gram_zero_top(&mut self.d, &self.l, self.l_diag, &self.g, &mut self.y);
        } else {
            la::solve_factor::<B>(&self.l, self.l_diag, &mut self.y);
            B::mul(&mut self.d, false, 1.0, &self.g, false, &self.y);
            la::symmetrize::<B>(&mut self.d);
        }
        if cross_zero {
            // No cross weight (a tracking cost): X = 0, M = F and E = H_xx, so the two products
            // with X, which would only add zeros, are skipped.
            if !self.x_zero {
                la::scale::<B>(&mut self.x, 0.0);
                self.x_zero = true;
            }
            if !(hxx_same && self.e_current) {
                la::load::<B>(&mut self.e, &st.hxx);
                la::symmetrize::<B>(&mut self.e);
                self.e_diag = self.hxx_diag;
                self.e_current = true;
            }
            self.shift_top = la::is_shift_top::<B>(&self.mm);
            self.cost_loaded = true;
            return Ok(());
        }
        self.e_current = false;
        la::load::<B>(&mut self.e, &st.hxx);
        self.x_zero = false;
        la::copy::<B>(&mut self.x, &self.hxu_t);
        la::solve_factor::<B>(&self.l, self.l_diag, &mut self.x);
        B::mul(&mut self.mm, true, -1.0, &self.g, false, &self.x);
        B::mul(&mut self.e, true, -1.0, &self.hxu, false, &self.x);
        la::symmetrize::<B>(&mut self.e);
        self.e_diag = la::is_diagonal::<B>(&self.e);
        self.shift_top = la::is_shift_top::<B>(&self.mm);
        self.cost_loaded = true;
        Ok(())
    }
}

/// Evaluates the user model into a reusable [`Stage`] and validates it.
pub(crate) struct Evaluator<'a, Mdl: StageModel + ?Sized> {
    pub model: &'a mut Mdl,
    pub stage: Stage,
    pub n: usize,
    pub m: usize,
    /// The model's `H_xx`, `H_xτ`, `H_ττ` are constant ([`StageModel::constant_blocks`]).
    cost_constant: bool,
    /// `stage` holds an evaluation of the model (later ones are updates).
    primed: bool,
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
        let [.., hxx, hxu, huu] = model.constant_blocks();
        Self {
            model,
            stage: Stage::zeros(n, m),
            n,
            m,
            cost_constant: hxx && hxu && huu,
            primed: false,
        }
    }

    /// Evaluates the model at `t` into `c` (every `Coeffs` loaded from one evaluator only: a
    /// load may reuse what the `Coeffs` derived from the model's constant cost blocks).
    pub fn eval<B: LinAlg>(&mut self, t: f64, c: &mut Coeffs<B>) -> Result<(), SweepError> {
        let written = if self.primed {
            self.model.stage_update(t, &mut self.stage)
        } else {
            self.model.stage(t, &mut self.stage)
        };
        // After an error `stage` may be partly written: the next evaluation writes it all.
        self.primed = written.is_ok();
        written.map_err(|source| SweepError::Model { t, source })?;
        if !self.model.prevalidated() {
            self.stage.validate(self.n, self.m, t)?;
        }
        c.load(&self.stage, t, self.cost_constant)
    }
}

#[cfg(test)]
mod cache_tests {
    use super::*;
    use crate::linalg::Fixed;

    type B = Fixed<2, 1>;

    fn stage(q: f64, r: f64) -> Stage {
        let mut s = Stage::zeros(2, 1);
        s.f[(0, 1)] = 1.0;
        s.g[(1, 0)] = 2.0;
        s.hxx[(0, 0)] = q;
        s.hxx[(1, 1)] = 1.0;
        s.huu[(0, 0)] = r;
        s
    }

    fn bits(c: &Coeffs<B>) -> Vec<u64> {
        [&c.l, &c.e, &c.d, &c.y, &c.hxx, &c.huu]
            .iter()
            .flat_map(|a| (0..B::shape(a).1).flat_map(|j| B::col(a, j).to_vec()))
            .map(f64::to_bits)
            .collect()
    }

    /// A reused factor / `E` is bit-identical to a fresh load, and a failed load (non-positive
    /// `H_ττ`) does not leave a stale `E` or factor behind.
    #[test]
    fn reused_weights_match_a_fresh_load_also_after_a_failed_load() {
        let mut c = Coeffs::<B>::new(2, 1);
        c.load(&stage(3.0, 0.5), 0.0, false).unwrap();
        c.load(&stage(3.0, 0.5), 0.1, false).unwrap();
        let mut fresh = Coeffs::<B>::new(2, 1);
        fresh.load(&stage(3.0, 0.5), 0.1, false).unwrap();
        assert_eq!(bits(&c), bits(&fresh));
        assert!(c.load(&stage(5.0, -1.0), 0.2, false).is_err());
        c.load(&stage(5.0, 0.5), 0.3, false).unwrap();
        let mut fresh = Coeffs::<B>::new(2, 1);
        fresh.load(&stage(5.0, 0.5), 0.3, false).unwrap();
        assert_eq!(bits(&c), bits(&fresh));
        assert_eq!((c.e_diag, c.hxx_diag), (fresh.e_diag, fresh.hxx_diag));
    }

    /// With the cost blocks declared unchanged, a load reads only `F`, `G` and gives the bits of a
    /// full load; after a failed load it loads them all again (no stale factor is kept).
    #[test]
    fn unchanged_cost_blocks_are_not_reloaded_and_give_a_full_load_bits() {
        for zoh in [false, true] {
            let new = || {
                if zoh {
                    Coeffs::<B>::new_zoh(2, 1)
                } else {
                    Coeffs::<B>::new(2, 1)
                }
            };
            let mut c = new();
            c.load(&stage(3.0, 0.5), 0.0, true).unwrap();
            let mut next = stage(3.0, 0.5);
            next.f[(1, 0)] = -4.0;
            next.g[(1, 0)] = 0.25;
            // The cost blocks of `next` are garbled: an unchanged-cost load must not read them.
            let mut garbled = next.clone();
            garbled.hxx[(0, 0)] = f64::NAN;
            garbled.huu[(0, 0)] = -1.0;
            c.load(&garbled, 0.1, true).unwrap();
            let mut fresh = new();
            fresh.load(&next, 0.1, false).unwrap();
            assert_eq!(bits(&c), bits(&fresh), "zoh {zoh}");
            assert_eq!(c.shift_top, fresh.shift_top);
            let both = |a: &Coeffs<B>| {
                [&a.f, &a.mm, &a.g]
                    .iter()
                    .flat_map(|m| (0..2).flat_map(|j| B::col(m, j).to_vec()))
                    .map(f64::to_bits)
                    .collect::<Vec<_>>()
            };
            assert_eq!(both(&c), both(&fresh));
            // A failed load (H_ττ not positive) is followed by a full one.
            assert!(c.load(&stage(3.0, -1.0), 0.2, false).is_err());
            c.load(&stage(5.0, 0.5), 0.3, true).unwrap();
            let mut fresh = new();
            fresh.load(&stage(5.0, 0.5), 0.3, false).unwrap();
            assert_eq!(bits(&c), bits(&fresh), "zoh {zoh}, after a failed load");
        }
    }
}
