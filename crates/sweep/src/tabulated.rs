//! Stage matrices tabulated at knots and interpolated in between ([`Tabulated`]): from a table
//! built beforehand (`Vec<Stage>`), or from a [`KnotSource`] whose knots become available while
//! the sweep runs (computed on other threads, say: the backward sweep reads the knots from `t_f`
//! down, so producers working in that order stay ahead of it).

use crate::error::{BoxError, SweepError};
use crate::model::{
    Stage, StageModel, bracket_from, check_entries, check_grid, check_symmetric_entries,
};
use nalgebra::DMatrix;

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

/// One matrix of a borrowed stage: its shape and its entries in column-major order (nalgebra's
/// layout), e.g. a block of a larger buffer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MatrixRef<'a> {
    /// `(rows, columns)`.
    pub shape: (usize, usize),
    /// `rows · columns` entries, column after column.
    pub data: &'a [f64],
}

impl MatrixRef<'_> {
    /// A `0 × 0` matrix: a block a [`Tabulated`] table holds constant need not be given.
    pub const EMPTY: MatrixRef<'static> = MatrixRef {
        shape: (0, 0),
        data: &[],
    };
}

impl<'a> From<&'a DMatrix<f64>> for MatrixRef<'a> {
    fn from(a: &'a DMatrix<f64>) -> Self {
        MatrixRef {
            shape: a.shape(),
            data: a.as_slice(),
        }
    }
}

/// A knot's stage, borrowed: `F`, `G`, `H_xx`, `H_xτ`, `H_ττ` in that order (a [`Stage`]'s
/// matrices, or blocks of one buffer holding many knots).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StageRef<'a>(pub [MatrixRef<'a>; 5]);

impl<'a> From<&'a Stage> for StageRef<'a> {
    fn from(s: &'a Stage) -> Self {
        StageRef(PICK.map(|pick| pick(s).into()))
    }
}

/// The knot stages a [`Tabulated`] model reads.
pub trait KnotSource {
    /// Number of knots.
    fn knot_count(&self) -> usize;
    /// The stage at knot `k < knot_count()`. May wait until it is available; an error ends the
    /// sweep with it. The matrices the table holds constant ([`ConstantBlocks`]) are not read
    /// (they may be [`MatrixRef::EMPTY`]).
    fn knot(&self, k: usize) -> Result<StageRef<'_>, BoxError>;
    /// Computes one knot ahead of need, if the source computes its knots and one is left
    /// (`false` otherwise, the default): [`StageModel::work_ahead`] of a table on this source.
    fn work_ahead(&self) -> bool {
        false
    }
}

/// A borrowed source (the owner keeps it, e.g. to inspect it after the sweep).
impl<S: KnotSource + ?Sized> KnotSource for &S {
    fn knot_count(&self) -> usize {
        (**self).knot_count()
    }
    fn knot(&self, k: usize) -> Result<StageRef<'_>, BoxError> {
        (**self).knot(k)
    }
    fn work_ahead(&self) -> bool {
        (**self).work_ahead()
    }
}

impl KnotSource for Vec<Stage> {
    fn knot_count(&self) -> usize {
        self.len()
    }
    fn knot(&self, k: usize) -> Result<StageRef<'_>, BoxError> {
        Ok((&self[k]).into())
    }
}

/// Stage matrices that are the same at every knot, given once to [`Tabulated::streamed`] (e.g.
/// `H_xx`, `H_xτ`, `H_ττ` of constant cost weights, with the knots carrying `F`, `G`). `None`:
/// read from the knots and interpolated.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ConstantBlocks {
    /// `F`, n×n.
    pub f: Option<DMatrix<f64>>,
    /// `G`, n×m.
    pub g: Option<DMatrix<f64>>,
    /// `H_xx`, n×n, symmetric.
    pub hxx: Option<DMatrix<f64>>,
    /// `H_xτ`, n×m.
    pub hxu: Option<DMatrix<f64>>,
    /// `H_ττ`, m×m, symmetric positive definite.
    pub huu: Option<DMatrix<f64>>,
}

/// Tabulated stage matrices at knots `t[0] < ... < t[N-1]`, interpolated in between
/// ([`Interpolation`]). Outside `[t[0], t[N-1]]` the end knots are held. When the sweep grid
/// coincides with the knots the RK4 substeps never straddle a kink, so the integration keeps
/// fourth order per interval. A matrix that is the same at every knot (e.g. constant cost
/// weights) is copied, not interpolated. Every knot is validated once: a table built beforehand
/// at construction, a streamed one ([`Tabulated::streamed`]) when the sweep first reads it.
#[derive(Debug, Clone, PartialEq)]
pub struct Tabulated<S: KnotSource = Vec<Stage>> {
    t: Vec<f64>,
    stages: S,
    n: usize,
    m: usize,
    interp: Interpolation,
    /// Per matrix (F, G, H_xx, H_xτ, H_ττ): its value when it is the same at every knot.
    constant: [Option<DMatrix<f64>>; 5],
    /// Knots validated so far.
    validated: Vec<bool>,
    /// The bracket of the last evaluation (the next is usually the same or the one below).
    hint: Hint,
}

/// A lookup cache: not part of a table's value (always equal).
#[derive(Debug, Clone, Copy, Default)]
struct Hint(usize);

impl PartialEq for Hint {
    fn eq(&self, _: &Self) -> bool {
        true
    }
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
        check_knots(&t, stages.len())?;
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
                .then(|| pick(first).clone())
        });
        let validated = vec![true; t.len()];
        Ok(Self {
            t,
            stages,
            n,
            m,
            interp,
            constant,
            validated,
            hint: Hint(0),
        })
    }
}

impl<S: KnotSource> Tabulated<S> {
    /// A table on knots `t` whose stages come from `source` as the sweep reads them, for `n`
    /// states and `m` inputs; the blocks given in `constant` are used at every time instead of
    /// the knots' (checked here: shapes, finite, symmetric `H_xx`, `H_ττ`). Each knot's other
    /// blocks are checked when first read; a bad knot ends the sweep with its error.
    pub fn streamed(
        t: Vec<f64>,
        source: S,
        n: usize,
        m: usize,
        interp: Interpolation,
        constant: ConstantBlocks,
    ) -> Result<Self, SweepError> {
        check_knots(&t, source.knot_count())?;
        let ConstantBlocks {
            f,
            g,
            hxx,
            hxu,
            huu,
        } = constant;
        let constant = [f, g, hxx, hxu, huu];
        for (i, block) in constant.iter().enumerate() {
            if let Some(a) = block {
                check_block(i, a.into(), n, m, t[0])?;
            }
        }
        let validated = vec![false; t.len()];
        Ok(Self {
            t,
            stages: source,
            n,
            m,
            interp,
            constant,
            validated,
            hint: Hint(0),
        })
    }

    /// Knot times.
    pub fn times(&self) -> &[f64] {
        &self.t
    }

    /// The knot source (e.g. to ask it after the sweep which knot failed).
    pub fn source(&self) -> &S {
        &self.stages
    }
}

impl<S: KnotSource> Tabulated<S> {
    /// The stage at `t` into `out`; `update`: `out` holds this table's stage at an earlier
    /// time, so the constant blocks are already there.
    fn write(&mut self, t: f64, out: &mut Stage, update: bool) -> Result<(), BoxError> {
        if t.is_nan() {
            return Err(Box::new(SweepError::InvalidGrid(
                "tabulated model evaluated at t = NaN".into(),
            )));
        }
        let (n, m) = (self.n, self.m);
        if PICK
            .iter()
            .zip(shapes(n, m))
            .any(|(pick, shape)| pick(out).shape() != shape)
        {
            *out = Stage::zeros(n, m);
        }
        let (k, w) = bracket_from(&self.t, t, self.hint.0);
        self.hint = Hint(k);
        let nk = self.t.len();
        // At a knot (the end of every sweep step) its own blocks, which is what either
        // interpolation gives there (up to a zero's sign). Cubic: the window of four knots
        // around the bracket, shifted inward at the ends, with the Lagrange weights; linear:
        // knots k, k+1 with weights 1-w, w (as `a + w (b - a)`).
        let at_knot = w == 0.0;
        let cubic = !at_knot && self.interp == Interpolation::Cubic && nk >= 4;
        let (j0, len) = if at_knot {
            (k, 1)
        } else if cubic {
            (k.saturating_sub(1).min(nk - 4), 4)
        } else {
            (k, 2)
        };
        let wts = if cubic {
            let tw = [self.t[j0], self.t[j0 + 1], self.t[j0 + 2], self.t[j0 + 3]];
            lagrange4(&tw, t.clamp(self.t[0], self.t[nk - 1]))
        } else {
            [0.0, w, 0.0, 0.0]
        };
        // The window's knots, each read once and checked the first time.
        let last = (j0 + len).min(nk) - 1;
        let Self {
            stages: src,
            validated,
            constant,
            t: ts,
            ..
        } = self;
        let mut window: [StageRef<'_>; 4] = [src.knot(j0)?; 4];
        for (i, slot) in window.iter_mut().enumerate().take(len).skip(1) {
            *slot = src.knot((j0 + i).min(last))?;
        }
        for (j, st) in (j0..=last).zip(window) {
            if !validated[j] {
                for (i, block) in st.0.iter().enumerate() {
                    if constant[i].is_none() {
                        check_block(i, *block, n, m, ts[j])?;
                    }
                }
                validated[j] = true;
            }
        }
        let outs: [&mut DMatrix<f64>; 5] = [
            &mut out.f,
            &mut out.g,
            &mut out.hxx,
            &mut out.hxu,
            &mut out.huu,
        ];
        for (i, (dst, constant)) in outs.into_iter().zip(constant.iter()).enumerate() {
            if let Some(c) = constant {
                // One whole-slice copy (same shape, checked), not nalgebra's element-by-element
                // `copy_from`.
                if !update {
                    dst.as_mut_slice().copy_from_slice(c.as_slice());
                }
                continue;
            }
            if at_knot {
                dst.as_mut_slice().copy_from_slice(window[0].0[i].data);
            } else if cubic {
                let [a, b, c, d] = window.map(|st| st.0[i].data);
                let src = a.iter().zip(b).zip(c.iter().zip(d));
                for (o, ((&ai, &bi), (&ci, &di))) in dst.as_mut_slice().iter_mut().zip(src) {
                    *o = wts[0] * ai + wts[1] * bi + wts[2] * ci + wts[3] * di;
                }
            } else {
                let (a, b) = (window[0].0[i].data, window[1].0[i].data);
                for (o, (&xa, &yb)) in dst.as_mut_slice().iter_mut().zip(a.iter().zip(b)) {
                    *o = xa + wts[1] * (yb - xa);
                }
            }
        }
        Ok(())
    }
}

impl<S: KnotSource> StageModel for Tabulated<S> {
    fn dims(&self) -> (usize, usize) {
        (self.n, self.m)
    }
    fn stage(&mut self, t: f64, out: &mut Stage) -> Result<(), BoxError> {
        self.write(t, out, false)
    }
    fn stage_update(&mut self, t: f64, out: &mut Stage) -> Result<(), BoxError> {
        self.write(t, out, true)
    }
    fn constant_blocks(&self) -> [bool; 5] {
        self.constant.each_ref().map(Option::is_some)
    }

    fn prevalidated(&self) -> bool {
        // Interpolating validated knots gives finite, symmetric matrices (the same weights for
        // `a_ij` and `a_ji`), of the shapes set above.
        true
    }

    fn work_ahead(&mut self) -> bool {
        self.stages.work_ahead()
    }
}

/// The five matrices of a [`Stage`], in a fixed order (F, G, H_xx, H_xτ, H_ττ).
const PICK: [fn(&Stage) -> &DMatrix<f64>; 5] =
    [|s| &s.f, |s| &s.g, |s| &s.hxx, |s| &s.hxu, |s| &s.huu];

/// Names of the matrices in [`PICK`] order.
const NAMES: [&str; 5] = ["F", "G", "H_xx", "H_xtau", "H_tautau"];

/// Shapes of the matrices in [`PICK`] order.
fn shapes(n: usize, m: usize) -> [(usize, usize); 5] {
    [(n, n), (n, m), (n, n), (n, m), (m, m)]
}

/// As many knot stages as times (at least one), the times finite and strictly increasing.
fn check_knots(t: &[f64], stages: usize) -> Result<(), SweepError> {
    if t.is_empty() || t.len() != stages {
        return Err(SweepError::InvalidGrid(format!(
            "tabulated model needs as many stages as times (>= 1), got {} times and {stages} stages",
            t.len()
        )));
    }
    check_grid(t)
}

/// Checks matrix `i` (in [`PICK`] order) as [`Stage::validate`] does.
fn check_block(i: usize, a: MatrixRef<'_>, n: usize, m: usize, t: f64) -> Result<(), SweepError> {
    check_entries(NAMES[i], a.shape, a.data, shapes(n, m)[i], t)?;
    if i == 2 || i == 4 {
        check_symmetric_entries(NAMES[i], a.shape.0, a.data, t)?;
    }
    Ok(())
}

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

    /// A source that hands out knots one at a time and counts the reads.
    struct Counting {
        stages: Vec<Stage>,
        reads: std::cell::Cell<usize>,
    }
    impl KnotSource for Counting {
        fn knot_count(&self) -> usize {
            self.stages.len()
        }
        fn knot(&self, k: usize) -> Result<StageRef<'_>, BoxError> {
            self.reads.set(self.reads.get() + 1);
            if self.stages[k].f[(0, 0)].is_nan() {
                return Err("knot not available".into());
            }
            Ok((&self.stages[k]).into())
        }
    }

    #[test]
    fn streamed_table_equals_the_prebuilt_one_and_checks_knots_on_first_read() {
        let p = |t: f64| 0.3 + t - 1.5 * t * t;
        let t: Vec<f64> = (0..=7).map(|k| 0.25 * f64::from(k)).collect();
        let stages: Vec<Stage> = t.iter().map(|&tk| stage(p(tk))).collect();
        for interp in [Interpolation::Linear, Interpolation::Cubic] {
            let mut table =
                Tabulated::with_interpolation(t.clone(), stages.clone(), interp).unwrap();
            // F from the knots; G, H_xx, H_xtau, H_tautau given once (H_xx, H_xtau zero).
            let constant = ConstantBlocks {
                g: Some(DMatrix::from_element(1, 1, 2.0)),
                hxx: Some(DMatrix::zeros(1, 1)),
                hxu: Some(DMatrix::zeros(1, 1)),
                huu: Some(DMatrix::from_element(1, 1, 1.0)),
                ..ConstantBlocks::default()
            };
            let source = Counting {
                stages: stages.clone(),
                reads: std::cell::Cell::new(0),
            };
            let mut streamed =
                Tabulated::streamed(t.clone(), source, 1, 1, interp, constant).unwrap();
            let (mut a, mut b) = (Stage::zeros(1, 1), Stage::zeros(1, 1));
            for tq in [1.75, 1.6, 0.9, 0.25, 0.1, 0.0, -1.0, 3.0] {
                table.stage(tq, &mut a).unwrap();
                streamed.stage(tq, &mut b).unwrap();
                assert_eq!(a, b, "{interp:?} at t = {tq}");
            }
            assert!(streamed.stages.reads.get() > 0);
            // An update writes only the blocks read from the knots: the given ones are left.
            assert_eq!(streamed.constant_blocks(), [false, true, true, true, true]);
            assert_eq!(table.constant_blocks(), [false, true, true, true, true]);
            let mut kept = b.clone();
            kept.g[(0, 0)] = 7.0;
            streamed.stage_update(0.6, &mut kept).unwrap();
            table.stage(0.6, &mut a).unwrap();
            assert_eq!(kept.f, a.f, "{interp:?}: the varying block is written");
            assert_eq!(kept.g[(0, 0)], 7.0, "{interp:?}: a constant block is not");
        }
        // A knot with a wrong shape, or one the source cannot give, is an error when read.
        let mut bad = stages.clone();
        bad[5].f = DMatrix::zeros(2, 2);
        let constant = ConstantBlocks {
            g: Some(DMatrix::from_element(1, 1, 2.0)),
            ..ConstantBlocks::default()
        };
        let mut streamed =
            Tabulated::streamed(t.clone(), bad, 1, 1, Interpolation::Cubic, constant.clone())
                .unwrap();
        let mut out = Stage::zeros(1, 1);
        streamed.stage(0.1, &mut out).unwrap();
        assert!(streamed.stage(1.3, &mut out).is_err());
        let mut missing = stages.clone();
        missing[2].f[(0, 0)] = f64::NAN;
        let source = Counting {
            stages: missing,
            reads: std::cell::Cell::new(0),
        };
        let mut streamed =
            Tabulated::streamed(t.clone(), source, 1, 1, Interpolation::Cubic, constant).unwrap();
        assert!(streamed.stage(1.6, &mut out).is_ok());
        assert!(streamed.stage(0.6, &mut out).is_err());
        // Bad constant blocks and a length mismatch are construction errors.
        let wrong = ConstantBlocks {
            huu: Some(DMatrix::zeros(2, 2)),
            ..ConstantBlocks::default()
        };
        assert!(
            Tabulated::streamed(t.clone(), stages.clone(), 1, 1, Interpolation::Cubic, wrong)
                .is_err()
        );
        assert!(
            Tabulated::streamed(
                t[..3].to_vec(),
                stages,
                1,
                1,
                Interpolation::Cubic,
                ConstantBlocks::default()
            )
            .is_err()
        );
    }
}
