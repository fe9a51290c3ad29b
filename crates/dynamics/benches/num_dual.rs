//! PUMA-560 derivatives, issue 6 benches 1 and 2: our dual numbers against finite differences
//! and against the `num-dual` crate, timed with criterion and checked against the peer
//! reference vectors (`../shared/reference/puma560_vectors.json`, rigid model).
//!
//! Group `puma_linearize` (eq. 5-7: `A = dtau/dqdd = M`, `B = dtau/dqd`, `C = dtau/dq`):
//! - `dual_workspace`: `Workspace::linearize`, one `Dual<f64, 12>` RNEA pass over `(q, qd)` plus
//!   the f64 CRBA for `A` (the production path), on the rigid and on the full model;
//! - `dual_generic`: the same computation written here against the public generic
//!   `algorithm::rnea::<Dual<f64, 12>>` + `algorithm::crba::<f64>`;
//! - `num_dual`: exactly that generic code on `num_dual::DualSVec64<12>` through the adapter
//!   [`adapter::Nd`] (see the module docs for why a newtype is needed);
//! - `fd_forward` (19 f64 RNEA calls) and `fd_central` (36 calls) over `(q, qd, qdd)`, at the
//!   step that minimises their error against the reference (scanned 1e-3..1e-9 before timing);
//! - `rnea_f64`: one f64 inverse dynamics, the unit all of these are measured in.
//!
//! Group `puma_second_order`: the four `6 x 6 x 6` tensors by one second-order chain pass on
//! `dual::Taylor2` (`taylor2_chain`, what `Workspace::second_order` runs for the PUMA-560,
//! whose `q_0` is cyclic; `taylor2_chain_tipped`, the same arm on a tipped base, where it is
//! not and the pass keeps all 12 directions), by
//! the nested `Dual<Dual<f64, 6>, 6>` passes (`nested_dual`, `Workspace::second_order_nested`)
//! and by central differences of the dual first derivatives (24 `Workspace::linearize` calls),
//! best step scanned against the reference tensors.
//!
//! Group `puma_costate_hessian`: `sum_i lambda_i d2 f_i / d(x, tau)^2` of the forward dynamics
//! (eq. 8-9, 24) by nested duals (`Workspace::costate_hessian`) vs central differences of the
//! dual gradient `lambda^T [F G]` (36 `Workspace::state_space` calls). There is no peer
//! reference for it: the FD result is compared with the nested-dual one.
//!
//! Hygiene: all inputs are built before the timed closures, `black_box` on inputs and outputs,
//! the costate vector comes from a fixed-seed generator.

use criterion::{Criterion, criterion_group, criterion_main};
use dual::{Dual, Scalar};
use dynamics::{Data, DynamicsError, Model, Real, Workspace, algorithm};
use serde_json::Value;
use std::hint::black_box;

const N: usize = 6;
const W: usize = 2 * N;
const REFERENCE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../../shared/reference/puma560_vectors.json"
);
/// Finite-difference steps scanned (half decades from 1e-3 to 1e-9).
const STEPS: [f64; 13] = [
    1e-3, 3e-4, 1e-4, 3e-5, 1e-5, 3e-6, 1e-6, 3e-7, 1e-7, 3e-8, 1e-8, 3e-9, 1e-9,
];

/// The thin adapter that lets the generic dynamics code run on `num-dual`'s vector dual.
///
/// The algorithms are generic over `dynamics::Real` (= `dual::Scalar` + `mul_f64`).
/// `dual::Scalar` requires `num_traits::Float` (and through it `NumCast`, `ToPrimitive`, `Num`),
/// plus `NumAssign`, `FromPrimitive`, `Signed`, `FloatConst`, `Sum`, `Product`, `Copy`, `Send`,
/// `Sync`. `num_dual::DualVec<f64, Const<12>>` is `Copy` and has `Signed`, `FromPrimitive`,
/// `FloatConst`, `Sum`, `Product`, `Num` and the operators, but it does **not** implement
/// `Float`, `NumCast` or `ToPrimitive` (its elementary functions live on its own `DualNum`
/// trait). The orphan rule forbids adding them here or in `dual`: `Float` is foreign (num-traits)
/// and `DualVec` is foreign (num-dual) to every crate of this workspace. A local newtype
/// `Nd<W>(DualSVec64<W>)` is therefore the minimum: every method forwards to `DualNum`, the
/// non-smooth ones (`floor`, `abs`, `max`, ...) follow the conventions of `dual`.
mod adapter {
    use core::num::FpCategory;
    use core::ops::{
        Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Rem, RemAssign, Sub, SubAssign,
    };
    use num_dual::{DualNum, DualSVec64};
    use num_traits::{Float, FloatConst, FromPrimitive, Num, NumCast, One, Signed, ToPrimitive};
    use num_traits::{Zero, float::FloatCore};

    /// `num-dual`'s `DualSVec64<W>` as a [`dual::Scalar`].
    #[derive(Clone, Copy, Debug, PartialEq, PartialOrd)]
    pub struct Nd<const W: usize>(pub DualSVec64<W>);

    impl<const W: usize> Nd<W> {
        /// A constant (no derivative part: num-dual stores `None`).
        #[inline]
        pub fn constant(x: f64) -> Self {
            Nd(DualSVec64::from_re(x))
        }
        /// Variable `i` of `W`.
        #[inline]
        pub fn variable(x: f64, i: usize) -> Self {
            Nd(DualSVec64::from_re(x).derivative(i))
        }
        /// Derivative part `k` (0 if none is stored).
        #[inline]
        pub fn eps(&self, k: usize) -> f64 {
            self.0.eps.0.as_ref().map_or(0.0, |v| v[k])
        }
        #[inline]
        fn re(&self) -> f64 {
            self.0.re
        }
    }

    macro_rules! binop {
        ($($tr:ident $m:ident $atr:ident $am:ident),*) => {$(
            impl<const W: usize> $tr for Nd<W> {
                type Output = Self;
                #[inline]
                fn $m(self, o: Self) -> Self {
                    Nd($tr::$m(self.0, o.0))
                }
            }
            impl<const W: usize> $atr for Nd<W> {
                #[inline]
                fn $am(&mut self, o: Self) {
                    $atr::$am(&mut self.0, o.0)
                }
            }
        )*};
    }
    binop!(Add add AddAssign add_assign, Sub sub SubAssign sub_assign,
           Mul mul MulAssign mul_assign, Div div DivAssign div_assign,
           Rem rem RemAssign rem_assign);

    impl<const W: usize> Neg for Nd<W> {
        type Output = Self;
        #[inline]
        fn neg(self) -> Self {
            Nd(-self.0)
        }
    }

    impl<const W: usize> Zero for Nd<W> {
        #[inline]
        fn zero() -> Self {
            Self::constant(0.0)
        }
        #[inline]
        fn is_zero(&self) -> bool {
            self.re() == 0.0
        }
    }

    impl<const W: usize> One for Nd<W> {
        #[inline]
        fn one() -> Self {
            Self::constant(1.0)
        }
    }

    impl<const W: usize> Num for Nd<W> {
        type FromStrRadixErr = <f64 as Num>::FromStrRadixErr;
        fn from_str_radix(s: &str, radix: u32) -> Result<Self, Self::FromStrRadixErr> {
            <f64 as Num>::from_str_radix(s, radix).map(Self::constant)
        }
    }

    impl<const W: usize> ToPrimitive for Nd<W> {
        fn to_i64(&self) -> Option<i64> {
            self.re().to_i64()
        }
        fn to_u64(&self) -> Option<u64> {
            self.re().to_u64()
        }
        fn to_f64(&self) -> Option<f64> {
            Some(self.re())
        }
    }

    impl<const W: usize> NumCast for Nd<W> {
        fn from<T: ToPrimitive>(n: T) -> Option<Self> {
            n.to_f64().map(Self::constant)
        }
    }

    impl<const W: usize> FromPrimitive for Nd<W> {
        fn from_i64(n: i64) -> Option<Self> {
            Some(Self::constant(n as f64))
        }
        fn from_u64(n: u64) -> Option<Self> {
            Some(Self::constant(n as f64))
        }
        fn from_f64(n: f64) -> Option<Self> {
            Some(Self::constant(n))
        }
    }

    impl<const W: usize> Signed for Nd<W> {
        fn abs(&self) -> Self {
            Float::abs(*self)
        }
        fn abs_sub(&self, o: &Self) -> Self {
            Float::abs_sub(*self, *o)
        }
        fn signum(&self) -> Self {
            Float::signum(*self)
        }
        fn is_positive(&self) -> bool {
            self.re() > 0.0
        }
        fn is_negative(&self) -> bool {
            self.re() < 0.0
        }
    }

    impl<const W: usize> core::iter::Sum for Nd<W> {
        fn sum<I: Iterator<Item = Self>>(iter: I) -> Self {
            iter.fold(Self::constant(0.0), |a, b| a + b)
        }
    }

    impl<const W: usize> core::iter::Product for Nd<W> {
        fn product<I: Iterator<Item = Self>>(iter: I) -> Self {
            iter.fold(Self::constant(1.0), |a, b| a * b)
        }
    }

    macro_rules! consts {
        ($($c:ident),*) => {$(
            #[inline]
            fn $c() -> Self {
                Self::constant(<f64 as FloatConst>::$c())
            }
        )*};
    }

    impl<const W: usize> FloatConst for Nd<W> {
        consts!(
            E,
            FRAC_1_PI,
            FRAC_1_SQRT_2,
            FRAC_2_PI,
            FRAC_2_SQRT_PI,
            FRAC_PI_2,
            FRAC_PI_3,
            FRAC_PI_4,
            FRAC_PI_6,
            FRAC_PI_8,
            LN_10,
            LN_2,
            LOG10_E,
            LOG2_E,
            PI,
            SQRT_2
        );
    }

    /// Smooth unary functions forwarded to `DualNum`.
    macro_rules! unary {
        ($($f:ident),*) => {$(
            #[inline]
            fn $f(self) -> Self {
                Nd(DualNum::$f(&self.0))
            }
        )*};
    }

    /// Piecewise-constant functions: the value's function, zero derivative.
    macro_rules! steps {
        ($($f:ident),*) => {$(
            #[inline]
            fn $f(self) -> Self {
                Self::constant(FloatCore::$f(self.re()))
            }
        )*};
    }

    impl<const W: usize> Float for Nd<W> {
        unary!(
            recip, sqrt, exp, exp2, ln, log2, log10, cbrt, sin, cos, tan, asin, acos, atan, exp_m1,
            ln_1p, sinh, cosh, tanh, asinh, acosh, atanh
        );
        steps!(floor, ceil, round, trunc, signum);

        fn nan() -> Self {
            Self::constant(f64::NAN)
        }
        fn infinity() -> Self {
            Self::constant(f64::INFINITY)
        }
        fn neg_infinity() -> Self {
            Self::constant(f64::NEG_INFINITY)
        }
        fn neg_zero() -> Self {
            Self::constant(-0.0)
        }
        fn min_value() -> Self {
            Self::constant(f64::MIN)
        }
        fn min_positive_value() -> Self {
            Self::constant(f64::MIN_POSITIVE)
        }
        fn max_value() -> Self {
            Self::constant(f64::MAX)
        }
        fn is_nan(self) -> bool {
            self.re().is_nan()
        }
        fn is_infinite(self) -> bool {
            self.re().is_infinite()
        }
        fn is_finite(self) -> bool {
            self.re().is_finite()
        }
        fn is_normal(self) -> bool {
            self.re().is_normal()
        }
        fn classify(self) -> FpCategory {
            self.re().classify()
        }
        fn fract(self) -> Self {
            self - Float::trunc(self)
        }
        /// Derivative 0 at 0, as in `dual`.
        fn abs(self) -> Self {
            let r = self.re();
            if r > 0.0 {
                self
            } else if r < 0.0 {
                -self
            } else {
                Self::constant(0.0)
            }
        }
        fn is_sign_positive(self) -> bool {
            self.re().is_sign_positive()
        }
        fn is_sign_negative(self) -> bool {
            self.re().is_sign_negative()
        }
        fn mul_add(self, a: Self, b: Self) -> Self {
            self * a + b
        }
        fn powi(self, n: i32) -> Self {
            Nd(DualNum::powi(&self.0, n))
        }
        fn powf(self, n: Self) -> Self {
            if n.0.eps.0.is_none() {
                Nd(DualNum::powf(&self.0, n.re()))
            } else {
                Nd(DualNum::powd(&self.0, n.0))
            }
        }
        fn log(self, base: Self) -> Self {
            Float::ln(self) / Float::ln(base)
        }
        /// Ties take `self`, as in `dual`.
        fn max(self, o: Self) -> Self {
            if o.re() > self.re() { o } else { self }
        }
        fn min(self, o: Self) -> Self {
            if o.re() < self.re() { o } else { self }
        }
        fn abs_sub(self, o: Self) -> Self {
            if self.re() > o.re() {
                self - o
            } else {
                Self::constant(0.0)
            }
        }
        fn hypot(self, o: Self) -> Self {
            Float::sqrt(self * self + o * o)
        }
        fn atan2(self, o: Self) -> Self {
            Nd(DualNum::atan2(&self.0, o.0))
        }
        fn sin_cos(self) -> (Self, Self) {
            let (s, c) = DualNum::sin_cos(&self.0);
            (Nd(s), Nd(c))
        }
        fn integer_decode(self) -> (u64, i16, i8) {
            Float::integer_decode(self.re())
        }
    }

    /// The dynamics crate's scalar bound: `Scalar` plus a cheap product with an `f64` constant
    /// (num-dual's `DualVec * f64` scales the value and the stored derivative, if any).
    impl<const W: usize> dynamics::Real for Nd<W> {
        #[inline]
        fn mul_f64(self, c: f64) -> Self {
            Nd(self.0 * c)
        }
    }

    impl<const W: usize> dual::Scalar for Nd<W> {
        #[inline]
        fn from_f64(value: f64) -> Self {
            Self::constant(value)
        }
        #[inline]
        fn to_f64(self) -> f64 {
            self.re()
        }
    }
}

use adapter::Nd;

/// A first-order dual type the generic linearisation can seed and read.
trait Seed: Real {
    fn var(x: f64, i: usize) -> Self;
    fn part(&self, k: usize) -> f64;
}

impl Seed for Dual<f64, W> {
    #[inline]
    fn var(x: f64, i: usize) -> Self {
        Dual::variable(x, i)
    }
    #[inline]
    fn part(&self, k: usize) -> f64 {
        self.eps[k]
    }
}

impl Seed for Nd<W> {
    #[inline]
    fn var(x: f64, i: usize) -> Self {
        Nd::variable(x, i)
    }
    #[inline]
    fn part(&self, k: usize) -> f64 {
        self.eps(k)
    }
}

type Mat = [[f64; N]; N];
type Tens = [[[f64; N]; N]; N];

/// `A, B, C` as row-major arrays.
#[derive(Clone, Copy, Debug, Default)]
struct Lin {
    a: Mat,
    b: Mat,
    c: Mat,
}

/// The four second-order tensors `T[i][j][k]` (first index = torque).
#[derive(Clone, Copy, Debug, Default)]
struct Second {
    dq2: Tens,
    dq_dqd: Tens,
    dqd2: Tens,
    dm_dq: Tens,
}

/// One reference point (rigid model).
#[derive(Clone, Debug)]
struct RefPoint {
    label: String,
    q: [f64; N],
    qd: [f64; N],
    qdd: [f64; N],
    tau: [f64; N],
    lin: Lin,
    second: Option<Second>,
}

fn arr(v: &Value) -> [f64; N] {
    core::array::from_fn(|i| v[i].as_f64().expect("number"))
}

fn mat(v: &Value) -> Mat {
    core::array::from_fn(|i| arr(&v[i]))
}

fn tens(v: &Value) -> Tens {
    core::array::from_fn(|i| mat(&v[i]))
}

fn reference() -> Vec<RefPoint> {
    let text = std::fs::read_to_string(REFERENCE).expect("reference vectors");
    let v: Value = serde_json::from_str(&text).expect("JSON");
    v["points"]
        .as_array()
        .expect("points")
        .iter()
        .map(|p| RefPoint {
            label: p["label"].as_str().unwrap_or("?").to_string(),
            q: arr(&p["q"]),
            qd: arr(&p["qd"]),
            qdd: arr(&p["qdd"]),
            tau: arr(&p["tau_rigid"]),
            lin: Lin {
                a: mat(&p["M_rigid"]),
                b: mat(&p["dtau_dqd"]),
                c: mat(&p["dtau_dq"]),
            },
            second: p.get("second_order").map(|s| Second {
                dq2: tens(&s["d2tau_dq2"]),
                dq_dqd: tens(&s["d2tau_dq_dqd"]),
                dqd2: tens(&s["d2tau_dqd2"]),
                dm_dq: tens(&s["dM_dq"]),
            }),
        })
        .collect()
}

/// `a / b` spelled out: with `dual` and `nalgebra` loaded, rustc can overflow (E0275) resolving
/// a plain `f64 / f64` against dual's recursive scalar-operator impls.
#[inline]
fn div(a: f64, b: f64) -> f64 {
    <f64 as core::ops::Div<f64>>::div(a, b)
}

/// `a * b` spelled out (see [`div`]).
#[inline]
fn mul(a: f64, b: f64) -> f64 {
    <f64 as core::ops::Mul<f64>>::mul(a, b)
}

/// `a - b` spelled out (see [`div`]).
#[inline]
fn sub(a: f64, b: f64) -> f64 {
    <f64 as core::ops::Sub<f64>>::sub(a, b)
}

/// Largest `|got - ref| / max(1, |ref|)`.
fn rel_err<'a>(
    got: impl IntoIterator<Item = &'a f64>,
    reference: impl IntoIterator<Item = &'a f64>,
) -> f64 {
    got.into_iter()
        .zip(reference)
        .map(|(g, r): (&f64, &f64)| div(sub(*g, *r).abs(), r.abs().max(1.0)))
        .fold(0.0, f64::max)
}

fn lin_err(got: &Lin, r: &Lin) -> f64 {
    let f = |m: &Mat| m.iter().flatten().copied().collect::<Vec<f64>>();
    rel_err(&f(&got.a), &f(&r.a))
        .max(rel_err(&f(&got.b), &f(&r.b)))
        .max(rel_err(&f(&got.c), &f(&r.c)))
}

fn second_err(got: &Second, r: &Second) -> f64 {
    let f = |t: &Tens| t.iter().flatten().flatten().copied().collect::<Vec<f64>>();
    rel_err(&f(&got.dq2), &f(&r.dq2))
        .max(rel_err(&f(&got.dq_dqd), &f(&r.dq_dqd)))
        .max(rel_err(&f(&got.dqd2), &f(&r.dqd2)))
        .max(rel_err(&f(&got.dm_dq), &f(&r.dm_dq)))
}

/// Copies the workspace's DMatrix linearisation into arrays.
fn lin_of(l: &dynamics::Linearization, out: &mut Lin) {
    for i in 0..N {
        for j in 0..N {
            out.a[i][j] = l.a[(i, j)];
            out.b[i][j] = l.b[(i, j)];
            out.c[i][j] = l.c[(i, j)];
        }
    }
}

/// Buffers of the generic linearisation on scalar `S`.
struct Generic<S: Real> {
    data: Data<S>,
    dataf: Data<f64>,
    q: [S; N],
    qd: [S; N],
    qdd: [S; N],
}

impl<S: Seed> Generic<S> {
    fn new(model: &Model) -> Self {
        let z = <S as Scalar>::from_f64(0.0);
        Generic {
            data: Data::new(model),
            dataf: Data::new(model),
            q: [z; N],
            qd: [z; N],
            qdd: [z; N],
        }
    }

    /// Eq. (5)-(7) through the public generic API: one RNEA pass on `S` seeded with `(q, qd)`
    /// gives `C` and `B`; the f64 CRBA gives `A = M`.
    fn linearize(
        &mut self,
        model: &Model,
        q: &[f64; N],
        qd: &[f64; N],
        qdd: &[f64; N],
        out: &mut Lin,
    ) -> Result<(), DynamicsError> {
        for i in 0..N {
            self.q[i] = S::var(q[i], i);
            self.qd[i] = S::var(qd[i], N + i);
            self.qdd[i] = <S as Scalar>::from_f64(qdd[i]);
        }
        let tau = algorithm::rnea(model, &mut self.data, &self.q, &self.qd, &self.qdd)?;
        for i in 0..N {
            for j in 0..N {
                out.c[i][j] = tau[i].part(j);
                out.b[i][j] = tau[i].part(N + j);
            }
        }
        let m = algorithm::crba(model, &mut self.dataf, q)?;
        for i in 0..N {
            for j in 0..N {
                out.a[i][j] = m[i * N + j];
            }
        }
        Ok(())
    }
}

/// `tau(x)` with `x = (q, qd, qdd)` stacked, into `out`.
#[inline]
fn rnea_x(
    model: &Model,
    data: &mut Data<f64>,
    x: &[f64; 3 * N],
    out: &mut [f64; N],
) -> Result<(), DynamicsError> {
    let tau = algorithm::rnea(model, data, &x[..N], &x[N..2 * N], &x[2 * N..])?;
    out.copy_from_slice(tau);
    Ok(())
}

/// Stores column `k` of `[C | B | A]` (`k` indexes `x = (q, qd, qdd)`).
#[inline]
fn set_col(out: &mut Lin, k: usize, col: impl Fn(usize) -> f64) {
    let (m, j) = match k / N {
        0 => (&mut out.c, k),
        1 => (&mut out.b, k - N),
        _ => (&mut out.a, k - 2 * N),
    };
    for (i, row) in m.iter_mut().enumerate() {
        row[j] = col(i);
    }
}

/// Forward differences `(tau(x + h e_k) - tau(x)) / h`: 19 RNEA calls.
fn fd_forward(
    model: &Model,
    data: &mut Data<f64>,
    x: &[f64; 3 * N],
    h: f64,
    out: &mut Lin,
) -> Result<(), DynamicsError> {
    let mut t0 = [0.0; N];
    let mut tp = [0.0; N];
    rnea_x(model, data, x, &mut t0)?;
    for k in 0..3 * N {
        let mut xp = *x;
        xp[k] += h;
        rnea_x(model, data, &xp, &mut tp)?;
        set_col(out, k, |i| div(tp[i] - t0[i], h));
    }
    Ok(())
}

/// Central differences `(tau(x + h e_k) - tau(x - h e_k)) / 2h`: 36 RNEA calls.
fn fd_central(
    model: &Model,
    data: &mut Data<f64>,
    x: &[f64; 3 * N],
    h: f64,
    out: &mut Lin,
) -> Result<(), DynamicsError> {
    let mut tp = [0.0; N];
    let mut tm = [0.0; N];
    for k in 0..3 * N {
        let (mut xp, mut xm) = (*x, *x);
        xp[k] += h;
        xm[k] -= h;
        rnea_x(model, data, &xp, &mut tp)?;
        rnea_x(model, data, &xm, &mut tm)?;
        set_col(out, k, |i| div(tp[i] - tm[i], h + h));
    }
    Ok(())
}

/// The four tensors by central differences of the dual first derivatives: bumping `q_k` gives
/// `d C / dq_k` and `d A / dq_k`, bumping `qd_k` gives `d C / dqd_k` and `d B / dqd_k`
/// (24 `Workspace::linearize` calls).
fn second_fd(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64; N],
    qd: &[f64; N],
    qdd: &[f64; N],
    h: f64,
    out: &mut Second,
) -> Result<(), DynamicsError> {
    let (mut lp, mut lm) = (Lin::default(), Lin::default());
    for k in 0..N {
        let (mut qp, mut qm) = (*q, *q);
        qp[k] += h;
        qm[k] -= h;
        lin_of(ws.linearize(model, &qp, qd, qdd)?, &mut lp);
        lin_of(ws.linearize(model, &qm, qd, qdd)?, &mut lm);
        for i in 0..N {
            for j in 0..N {
                out.dq2[i][j][k] = div(lp.c[i][j] - lm.c[i][j], h + h);
                out.dm_dq[i][j][k] = div(lp.a[i][j] - lm.a[i][j], h + h);
            }
        }
        let (mut vp, mut vm) = (*qd, *qd);
        vp[k] += h;
        vm[k] -= h;
        lin_of(ws.linearize(model, q, &vp, qdd)?, &mut lp);
        lin_of(ws.linearize(model, q, &vm, qdd)?, &mut lm);
        for i in 0..N {
            for j in 0..N {
                out.dq_dqd[i][j][k] = div(lp.c[i][j] - lm.c[i][j], h + h);
                out.dqd2[i][j][k] = div(lp.b[i][j] - lm.b[i][j], h + h);
            }
        }
    }
    Ok(())
}

/// The nested-dual tensors copied into arrays.
fn second_of(so: &dynamics::SecondOrder, out: &mut Second) {
    for i in 0..N {
        for j in 0..N {
            for k in 0..N {
                out.dq2[i][j][k] = so.d2tau_dq2.get(i, j, k);
                out.dq_dqd[i][j][k] = so.d2tau_dq_dqd.get(i, j, k);
                out.dqd2[i][j][k] = so.d2tau_dqd2.get(i, j, k);
                out.dm_dq[i][j][k] = so.dm_dq.get(i, j, k);
            }
        }
    }
}

/// `d phi / dz = lambda^T [F G]` at `z = (q, qd, tau)` (18 entries).
fn costate_gradient(
    model: &Model,
    ws: &mut Workspace,
    z: &[f64; 3 * N],
    lambda: &[f64; W],
    out: &mut [f64; 3 * N],
) -> Result<(), DynamicsError> {
    let ss = ws.state_space(model, &z[..N], &z[N..2 * N], &z[2 * N..])?;
    for (c, o) in out.iter_mut().enumerate() {
        let mut s = 0.0f64;
        for (r, l) in lambda.iter().enumerate() {
            let v = if c < W {
                ss.f[(r, c)]
            } else {
                ss.g[(r, c - W)]
            };
            // Not `mul_add`: a libm call on the baseline x86-64 target.
            s += mul(*l, v);
        }
        *o = s;
    }
    Ok(())
}

/// The 18 x 18 costate Hessian by central differences of [`costate_gradient`] (36 calls).
fn costate_fd(
    model: &Model,
    ws: &mut Workspace,
    z: &[f64; 3 * N],
    lambda: &[f64; W],
    h: f64,
    out: &mut [[f64; 3 * N]; 3 * N],
) -> Result<(), DynamicsError> {
    let (mut gp, mut gm) = ([0.0; 3 * N], [0.0; 3 * N]);
    for k in 0..3 * N {
        let (mut zp, mut zm) = (*z, *z);
        zp[k] += h;
        zm[k] -= h;
        costate_gradient(model, ws, &zp, lambda, &mut gp)?;
        costate_gradient(model, ws, &zm, lambda, &mut gm)?;
        for (r, row) in out.iter_mut().enumerate() {
            row[k] = div(gp[r] - gm[r], h + h);
        }
    }
    Ok(())
}

/// The nested-dual costate Hessian as a full 18 x 18 array.
fn costate_of(ch: &dynamics::CostateHessian, out: &mut [[f64; 3 * N]; 3 * N]) {
    for r in 0..3 * N {
        for c in 0..3 * N {
            out[r][c] = match (r < W, c < W) {
                (true, true) => ch.xx[(r, c)],
                (true, false) => ch.xtau[(r, c - W)],
                (false, true) => ch.xtau[(c, r - W)],
                (false, false) => ch.tautau[(r - W, c - W)],
            };
        }
    }
}

/// splitmix64: a fixed-seed generator for the costate vector.
fn uniform(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

fn stack(a: &[f64; N], b: &[f64; N], c: &[f64; N]) -> [f64; 3 * N] {
    core::array::from_fn(|k| match k / N {
        0 => a[k],
        1 => b[k - N],
        _ => c[k - 2 * N],
    })
}

/// Accuracy of every method over all reference points; returns the best FD steps
/// `(forward, central, second-order)`. Printed, not timed.
fn accuracy(rigid: &Model, pts: &[RefPoint]) -> (f64, f64, f64) {
    let mut ws = Workspace::new(rigid);
    let mut data = Data::<f64>::new(rigid);
    let mut ours = Generic::<Dual<f64, W>>::new(rigid);
    let mut peer = Generic::<Nd<W>>::new(rigid);
    let mut out = Lin::default();
    let (mut e_ws, mut e_ours, mut e_peer) = (0.0f64, 0.0f64, 0.0f64);
    for p in pts {
        lin_of(
            ws.linearize(rigid, &p.q, &p.qd, &p.qdd).expect("linearize"),
            &mut out,
        );
        e_ws = e_ws.max(lin_err(&out, &p.lin));
        ours.linearize(rigid, &p.q, &p.qd, &p.qdd, &mut out)
            .expect("generic");
        e_ours = e_ours.max(lin_err(&out, &p.lin));
        peer.linearize(rigid, &p.q, &p.qd, &p.qdd, &mut out)
            .expect("num-dual");
        e_peer = e_peer.max(lin_err(&out, &p.lin));
    }
    println!(
        "[accuracy] linearize, max rel. error over {} points:",
        pts.len()
    );
    println!("[accuracy]   dual_workspace {e_ws:.2e}");
    println!("[accuracy]   dual_generic   {e_ours:.2e}");
    println!("[accuracy]   num_dual       {e_peer:.2e}");
    let mut best = [(f64::INFINITY, 0.0); 2];
    for &h in &STEPS {
        let (mut ef, mut ec) = (0.0f64, 0.0f64);
        for p in pts {
            let x = stack(&p.q, &p.qd, &p.qdd);
            fd_forward(rigid, &mut data, &x, h, &mut out).expect("fd");
            ef = ef.max(lin_err(&out, &p.lin));
            fd_central(rigid, &mut data, &x, h, &mut out).expect("fd");
            ec = ec.max(lin_err(&out, &p.lin));
        }
        println!("[accuracy]   h = {h:.0e}: fd_forward {ef:.2e}, fd_central {ec:.2e}");
        if ef < best[0].0 {
            best[0] = (ef, h);
        }
        if ec < best[1].0 {
            best[1] = (ec, h);
        }
    }
    println!(
        "[accuracy]   best: fd_forward {:.2e} at h = {:.0e}, fd_central {:.2e} at h = {:.0e}",
        best[0].0, best[0].1, best[1].0, best[1].1
    );

    let mut so = Second::default();
    let (mut e_chain, mut e_nested) = (0.0f64, 0.0f64);
    let with_second: Vec<&RefPoint> = pts.iter().filter(|p| p.second.is_some()).collect();
    for p in &with_second {
        let reference = p.second.as_ref().expect("tensors");
        second_of(
            ws.second_order(rigid, &p.q, &p.qd, &p.qdd)
                .expect("second order"),
            &mut so,
        );
        e_chain = e_chain.max(second_err(&so, reference));
        second_of(
            ws.second_order_nested(rigid, &p.q, &p.qd, &p.qdd)
                .expect("second order"),
            &mut so,
        );
        e_nested = e_nested.max(second_err(&so, reference));
    }
    println!(
        "[accuracy] second order, max rel. error over {} points: taylor2_chain {e_chain:.2e}, nested_dual {e_nested:.2e}",
        with_second.len()
    );
    let mut best2 = (f64::INFINITY, 0.0);
    for &h in &STEPS {
        let mut e = 0.0f64;
        for p in &with_second {
            second_fd(rigid, &mut ws, &p.q, &p.qd, &p.qdd, h, &mut so).expect("fd");
            e = e.max(second_err(&so, p.second.as_ref().expect("tensors")));
        }
        println!("[accuracy]   h = {h:.0e}: fd_of_dual {e:.2e}");
        if e < best2.0 {
            best2 = (e, h);
        }
    }
    println!(
        "[accuracy]   best: fd_of_dual {:.2e} at h = {:.0e}",
        best2.0, best2.1
    );
    (best[0].1, best[1].1, best2.1)
}

/// Nested-dual vs FD costate Hessian at one point; returns the best step. Printed, not timed.
fn costate_accuracy(rigid: &Model, z: &[f64; 3 * N], lambda: &[f64; W]) -> f64 {
    let mut ws = Workspace::new(rigid);
    let mut exact = [[0.0; 3 * N]; 3 * N];
    costate_of(
        ws.costate_hessian(rigid, &z[..N], &z[N..W], &z[W..], lambda)
            .expect("costate"),
        &mut exact,
    );
    let scale = exact.iter().flatten().fold(1.0f64, |a, v| a.max(v.abs()));
    let mut fd = [[0.0; 3 * N]; 3 * N];
    let mut best = (f64::INFINITY, 0.0);
    for &h in &STEPS {
        costate_fd(rigid, &mut ws, z, lambda, h, &mut fd).expect("fd");
        let e = exact
            .iter()
            .flatten()
            .zip(fd.iter().flatten())
            .map(|(a, b): (&f64, &f64)| sub(*a, *b).abs())
            .fold(0.0, f64::max);
        let e = div(e, scale);
        println!("[accuracy] costate Hessian h = {h:.0e}: |fd - nested| / max|nested| {e:.2e}");
        if e < best.0 {
            best = (e, h);
        }
    }
    println!(
        "[accuracy]   best: {:.2e} at h = {:.0e} (max|entry| {scale:.3e})",
        best.0, best.1
    );
    best.1
}

fn benches(c: &mut Criterion) {
    let full = puma560::model();
    let rigid = puma560::rigid_model();
    let pts = reference();
    let (h_fwd, h_cen, h_so) = accuracy(&rigid, &pts);
    let p = pts
        .iter()
        .find(|p| p.label == "random_00")
        .expect("random_00")
        .clone();
    let (q, qd, qdd) = (p.q, p.qd, p.qdd);
    let x = stack(&q, &qd, &qdd);

    let mut seed = 0x5EED_0006_u64;
    let lambda: [f64; W] = core::array::from_fn(|_| 2.0 * uniform(&mut seed) - 1.0);
    let z = stack(&q, &qd, &p.tau);
    let h_ch = costate_accuracy(&rigid, &z, &lambda);

    let mut g = c.benchmark_group("puma_linearize");
    let mut data = Data::<f64>::new(&rigid);
    g.bench_function("rnea_f64", |b| {
        b.iter(|| {
            let tau = algorithm::rnea(
                &rigid,
                &mut data,
                black_box(&q),
                black_box(&qd),
                black_box(&qdd),
            )
            .expect("rnea");
            black_box(tau[0]);
        })
    });
    let mut ws = Workspace::new(&rigid);
    g.bench_function("dual_workspace", |b| {
        b.iter(|| {
            let l = ws
                .linearize(&rigid, black_box(&q), black_box(&qd), black_box(&qdd))
                .expect("linearize");
            black_box(l);
        })
    });
    let mut ws_full = Workspace::new(&full);
    g.bench_function("dual_workspace_full_model", |b| {
        b.iter(|| {
            let l = ws_full
                .linearize(&full, black_box(&q), black_box(&qd), black_box(&qdd))
                .expect("linearize");
            black_box(l);
        })
    });
    let mut out = Lin::default();
    let mut ours = Generic::<Dual<f64, W>>::new(&rigid);
    g.bench_function("dual_generic", |b| {
        b.iter(|| {
            ours.linearize(
                &rigid,
                black_box(&q),
                black_box(&qd),
                black_box(&qdd),
                &mut out,
            )
            .expect("generic");
            black_box(&out);
        })
    });
    let mut peer = Generic::<Nd<W>>::new(&rigid);
    g.bench_function("num_dual", |b| {
        b.iter(|| {
            peer.linearize(
                &rigid,
                black_box(&q),
                black_box(&qd),
                black_box(&qdd),
                &mut out,
            )
            .expect("num-dual");
            black_box(&out);
        })
    });
    g.bench_function("fd_forward", |b| {
        b.iter(|| {
            fd_forward(&rigid, &mut data, black_box(&x), black_box(h_fwd), &mut out).expect("fd");
            black_box(&out);
        })
    });
    g.bench_function("fd_central", |b| {
        b.iter(|| {
            fd_central(&rigid, &mut data, black_box(&x), black_box(h_cen), &mut out).expect("fd");
            black_box(&out);
        })
    });
    g.finish();

    let mut g = c.benchmark_group("puma_second_order");
    g.bench_function("taylor2_chain", |b| {
        b.iter(|| {
            let so = ws
                .second_order(&rigid, black_box(&q), black_box(&qd), black_box(&qdd))
                .expect("second order");
            black_box(so);
        })
    });
    // The same arm on a base tipped by 0.1 rad: gravity no longer along joint 0, so `q_0` is
    // not cyclic and the chain pass keeps its 12 directions (the general case).
    let tipped = rigid
        .with_gravity([9.81 * 0.1f64.sin(), 0.0, -9.81 * 0.1f64.cos()])
        .expect("gravity");
    let mut ws_tipped = Workspace::new(&tipped);
    g.bench_function("taylor2_chain_tipped", |b| {
        b.iter(|| {
            let so = ws_tipped
                .second_order(&tipped, black_box(&q), black_box(&qd), black_box(&qdd))
                .expect("second order");
            black_box(so);
        })
    });
    g.bench_function("nested_dual", |b| {
        b.iter(|| {
            let so = ws
                .second_order_nested(&rigid, black_box(&q), black_box(&qd), black_box(&qdd))
                .expect("second order");
            black_box(so);
        })
    });
    let mut so = Second::default();
    g.bench_function("fd_of_dual", |b| {
        b.iter(|| {
            second_fd(
                &rigid,
                &mut ws,
                black_box(&q),
                black_box(&qd),
                black_box(&qdd),
                black_box(h_so),
                &mut so,
            )
            .expect("fd");
            black_box(&so);
        })
    });
    g.finish();

    let mut g = c.benchmark_group("puma_costate_hessian");
    g.bench_function("nested_dual", |b| {
        b.iter(|| {
            let ch = ws
                .costate_hessian(
                    &rigid,
                    black_box(&z[..N]),
                    black_box(&z[N..W]),
                    black_box(&z[W..]),
                    black_box(&lambda),
                )
                .expect("costate");
            black_box(ch);
        })
    });
    let mut hess = [[0.0; 3 * N]; 3 * N];
    g.bench_function("fd_of_dual", |b| {
        b.iter(|| {
            costate_fd(
                &rigid,
                &mut ws,
                black_box(&z),
                black_box(&lambda),
                black_box(h_ch),
                &mut hess,
            )
            .expect("fd");
            black_box(&hess);
        })
    });
    g.finish();
}

criterion_group!(num_dual_benches, benches);
criterion_main!(num_dual_benches);
