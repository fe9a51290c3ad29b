//! [`Taylor2`]: a symmetric second-order Taylor number, value, gradient and the upper triangle
//! of the Hessian in `N` directions.
//!
//! A hyper-dual `Dual<Dual<f64, N>, N>` carries `(N + 1)^2` parts and computes both mixed
//! derivatives `d2f/dx_j dx_k` and `d2f/dx_k dx_j` (equal, by symmetry), and the gradient twice.
//! `Taylor2<N, H>` keeps each of them once: `1 + N + N (N + 1) / 2` parts (91 instead of 169 for
//! `N = 12`). Its arithmetic is the truncated product of second-order Taylor polynomials:
//!
//! * product: `(ab)_j = a_j b + a b_j`, `(ab)_jk = a_jk b + a b_jk + a_j b_k + a_k b_j`;
//! * unary `g(a)` (the chain rule, in [`Taylor2::chain`] only):
//!   `g(a)_j = g'(a) a_j`, `g(a)_jk = g'(a) a_jk + g''(a) a_j a_k`.
//!
//! These are exactly the rules nested dual numbers apply (their `eps[k].eps[j]` part follows
//! the same recursion), so the results equal those of `Dual<Dual<f64, N>, N>` up to the
//! rounding order of the sums.
//!
//! Layout: the Hessian is packed by columns of its upper triangle,
//! `(j, k)` with `j <= k` at index `k (k + 1) / 2 + j` ([`tri`]). The triangle of the first `M`
//! directions is then the prefix of length `M (M + 1) / 2`, so narrowing to fewer directions
//! ([`Taylor2::narrow`]) and zero-padding back ([`Taylor2::widen`]) are prefix copies.
//!
//! `H` must be `N (N + 1) / 2` (stable Rust cannot compute an array length from `N`); a wrong
//! `H` fails to compile where the type is constructed.
//!
//! ```
//! use dual::Taylor2;
//! // f(x, y) = x^2 y + sin(y): f_xy = 2x, f_yy = -sin(y).
//! let x = Taylor2::<2, 3>::variable(1.5, 0);
//! let y = Taylor2::<2, 3>::variable(0.5, 1);
//! let f = x * x * y + y.sin();
//! assert_eq!(f.hessian(0, 1), 3.0);
//! assert_eq!(f.hessian(1, 0), 3.0);
//! assert!((f.hessian(1, 1) + 0.5f64.sin()).abs() < 1e-15);
//! assert_eq!(f.grad[0], 1.5);
//! ```
//!
//! Only the operations the dynamics passes need are implemented (the field operations, scaling
//! by `f64`, and a few elementary functions); the full [`crate::Scalar`] set is `Dual`'s.

// `*e = *e * x` keeps the operand order explicit in the in-place loops.
#![allow(clippy::assign_op_pattern)]

use core::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// Index of the Hessian entry `(j, k)` (either order) in the packed upper triangle.
#[inline(always)]
pub const fn tri(j: usize, k: usize) -> usize {
    if j <= k {
        k * (k + 1) / 2 + j
    } else {
        j * (j + 1) / 2 + k
    }
}

/// `sum_p c_p part(x_p)`, starting from the first term (not from `0.0 +`, which costs an
/// addition and only turns a `-0` into `+0`).
#[inline(always)]
fn terms_sum<const P: usize, const M: usize, const HM: usize>(
    c: &[f64; P],
    x: &[&Taylor2<M, HM>; P],
    part: impl Fn(&Taylor2<M, HM>) -> f64,
) -> f64 {
    let mut s = if P == 0 { 0.0 } else { c[0] * part(x[0]) };
    for p in 1..P {
        s += c[p] * part(x[p]);
    }
    s
}

/// A second-order Taylor number in `N` directions: `re + grad . dx + dx^T Hess dx / 2`, with
/// the symmetric Hessian stored once (`hess`, packed upper triangle, `H = N (N + 1) / 2`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Taylor2<const N: usize, const H: usize> {
    /// The value.
    pub re: f64,
    /// `d f / d x_j`.
    pub grad: [f64; N],
    /// `d2 f / d x_j d x_k` for `j <= k`, at [`tri`]`(j, k)`.
    pub hess: [f64; H],
}

impl<const N: usize, const H: usize> Taylor2<N, H> {
    /// A constant: zero gradient and Hessian.
    #[inline(always)]
    pub fn constant(re: f64) -> Self {
        // The packed length, checked at compile time for every `N, H` used.
        const {
            assert!(
                H == N * (N + 1) / 2,
                "Taylor2<N, H> needs H = N (N + 1) / 2"
            )
        };
        Taylor2 {
            re,
            grad: [0.0; N],
            hess: [0.0; H],
        }
    }

    /// The input `x_i = re` seeded along direction `i` (gradient `e_i`, zero Hessian); an
    /// out-of-range `i >= N` gives a constant.
    #[inline(always)]
    pub fn variable(re: f64, i: usize) -> Self {
        let mut x = Self::constant(re);
        if let Some(g) = x.grad.get_mut(i) {
            *g = 1.0;
        }
        x
    }

    /// `d2 f / d x_j d x_k` (either order).
    #[inline(always)]
    pub fn hessian(&self, j: usize, k: usize) -> f64 {
        self.hess[tri(j, k)]
    }

    /// The chain rule for a unary function `g`, given `f = g(re)`, `df = g'(re)`,
    /// `d2f = g''(re)`: `g(x)_j = df x_j`, `g(x)_jk = df x_jk + d2f x_j x_k`.
    ///
    /// The single place where elementary functions apply their derivatives. Where `f` is NaN
    /// (outside the domain) the derivative parts are NaN too, as for [`crate::Dual::chain`].
    #[inline(always)]
    pub fn chain(self, f: f64, df: f64, d2f: f64) -> Self {
        let (df, d2f) = if f.is_nan() { (f, f) } else { (df, d2f) };
        let mut hess = self.hess;
        for k in 0..N {
            let gk = d2f * self.grad[k];
            let col = &mut hess[tri(0, k)..][..k + 1];
            for (h, gj) in col.iter_mut().zip(&self.grad) {
                *h = *h * df + gk * gj;
            }
        }
        let mut grad = self.grad;
        for g in grad.iter_mut() {
            *g = *g * df;
        }
        Taylor2 { re: f, grad, hess }
    }

    /// `self * c` for a constant `c` (`1 + N + H` products).
    #[inline(always)]
    pub fn mul_f64(mut self, c: f64) -> Self {
        self.re *= c;
        for g in self.grad.iter_mut() {
            *g = *g * c;
        }
        for h in self.hess.iter_mut() {
            *h = *h * c;
        }
        self
    }

    /// The product rule `(ab)_jk = a_jk b + a b_jk + a_j b_k + a_k b_j`.
    #[inline(always)]
    fn mul_t2(self, b: Self) -> Self {
        let a = self;
        let mut hess = [0.0; H];
        for k in 0..N {
            let (ak, bk) = (a.grad[k], b.grad[k]);
            let t = tri(0, k);
            for j in 0..k + 1 {
                let idx = t + j;
                hess[idx] =
                    a.hess[idx] * b.re + a.re * b.hess[idx] + (a.grad[j] * bk + ak * b.grad[j]);
            }
        }
        let mut grad = [0.0; N];
        for j in 0..N {
            grad[j] = a.grad[j] * b.re + a.re * b.grad[j];
        }
        Taylor2 {
            re: a.re * b.re,
            grad,
            hess,
        }
    }

    /// `self += c x` in place for a constant `c` (no temporaries: on wide numbers the copies
    /// of by-value operands cost more than the arithmetic).
    #[inline(always)]
    pub fn add_scaled(&mut self, c: f64, x: &Self) {
        self.re += c * x.re;
        for (g, r) in self.grad.iter_mut().zip(&x.grad) {
            *g += c * r;
        }
        for (h, r) in self.hess.iter_mut().zip(&x.hess) {
            *h += c * r;
        }
    }

    /// `self += c x` with `x` on `M >= N` directions whose parts beyond the first `N` are zero
    /// (its prefix is read in place: narrowing without the copy). `c = +-1` multiplies nothing.
    #[inline(always)]
    pub fn add_scaled_prefix<const M: usize, const HM: usize>(
        &mut self,
        c: f64,
        x: &Taylor2<M, HM>,
    ) {
        let (xg, xh) = (&x.grad[..N], &x.hess[..H]);
        if c == 1.0 {
            self.re += x.re;
            for (g, r) in self.grad.iter_mut().zip(xg) {
                *g += r;
            }
            for (h, r) in self.hess.iter_mut().zip(xh) {
                *h += r;
            }
        } else if c == -1.0 {
            self.re -= x.re;
            for (g, r) in self.grad.iter_mut().zip(xg) {
                *g -= r;
            }
            for (h, r) in self.hess.iter_mut().zip(xh) {
                *h -= r;
            }
        } else {
            self.re += c * x.re;
            for (g, r) in self.grad.iter_mut().zip(xg) {
                *g += c * r;
            }
            for (h, r) in self.hess.iter_mut().zip(xh) {
                *h += c * r;
            }
        }
    }

    /// `self += a b` in place (the product rule, accumulated).
    #[inline(always)]
    pub fn add_mul(&mut self, a: &Self, b: &Self) {
        self.acc_mul::<false>(a, b);
    }

    /// `self -= a b` in place (the product rule, accumulated).
    #[inline(always)]
    pub fn sub_mul(&mut self, a: &Self, b: &Self) {
        self.acc_mul::<true>(a, b);
    }

    /// `self +- a b`: `h_jk +-= a_jk b + a b_jk + a_j b_k + a_k b_j`, `g_j +-= a_j b + a b_j`.
    #[inline(always)]
    fn acc_mul<const NEG: bool>(&mut self, a: &Self, b: &Self) {
        let acc = |x: &mut f64, y: f64| {
            if NEG { *x -= y } else { *x += y }
        };
        // Two sweeps: the scaling terms over the flat array (vectorizes), then the outer
        // products column by column.
        for ((h, x), y) in self.hess.iter_mut().zip(&a.hess).zip(&b.hess) {
            acc(h, x * b.re + a.re * y);
        }
        for k in 0..N {
            let (ak, bk) = (a.grad[k], b.grad[k]);
            let col = &mut self.hess[tri(0, k)..][..k + 1];
            for ((h, aj), bj) in col.iter_mut().zip(&a.grad[..k + 1]).zip(&b.grad[..k + 1]) {
                acc(h, aj * bk + ak * bj);
            }
        }
        for j in 0..N {
            acc(&mut self.grad[j], a.grad[j] * b.re + a.re * b.grad[j]);
        }
        acc(&mut self.re, a.re * b.re);
    }

    /// `self += sum_p a_p b_p - sum_p c_p d_p` in place: the product rule of each term
    /// (`(ab)_j = a_j b + a b_j`, `(ab)_jk = a_jk b + a b_jk + a_j b_k + a_k b_j`), summed
    /// per part and accumulated once, so `self` is loaded and stored once for all `2 P` products
    /// (a cross-product component `x_1 y_2 - x_2 y_1` is one call).
    #[inline(always)]
    pub fn add_mul_diff<const P: usize>(
        &mut self,
        plus: [(&Self, &Self); P],
        minus: [(&Self, &Self); P],
    ) {
        // The scaling terms over the flat array (vectorizes), then the outer products column
        // by column, as in `add_mul`.
        for i in 0..H {
            let mut s = 0.0;
            for (a, b) in plus {
                s += a.hess[i] * b.re + a.re * b.hess[i];
            }
            for (c, d) in minus {
                s -= c.hess[i] * d.re + c.re * d.hess[i];
            }
            self.hess[i] += s;
        }
        // Column `k` of the triangle is contiguous (`tri(0, k)..=tri(k, k)`), one vector loop
        // over `j` (an inclusive range `0..=k` kept it scalar and bounds-checked).
        for k in 0..N {
            let col = &mut self.hess[tri(0, k)..][..k + 1];
            for j in 0..k + 1 {
                let mut s = 0.0;
                for (a, b) in plus {
                    s += a.grad[j] * b.grad[k] + a.grad[k] * b.grad[j];
                }
                for (c, d) in minus {
                    s -= c.grad[j] * d.grad[k] + c.grad[k] * d.grad[j];
                }
                col[j] += s;
            }
        }
        for j in 0..N {
            let mut s = 0.0;
            for (a, b) in plus {
                s += a.grad[j] * b.re + a.re * b.grad[j];
            }
            for (c, d) in minus {
                s -= c.grad[j] * d.re + c.re * d.grad[j];
            }
            self.grad[j] += s;
        }
        let mut s = 0.0;
        for (a, b) in plus {
            s += a.re * b.re;
        }
        for (c, d) in minus {
            s -= c.re * d.re;
        }
        self.re += s;
    }

    /// `self += x^T S x` in place for a constant symmetric `S` (`P x P`; only its symmetric
    /// part would count anyway): with `y = S x.re` and `G` the gradients of the `x_a`,
    /// `re += x.re . y`, `grad += 2 y^T G`, `hess_jk += 2 y . x_jk + 2 G_j^T S G_k`. The outer
    /// part is `P` multiplications per Hessian part (the `P` products `x_a (S x)_a` would take
    /// `4 P`, and the Hessians of `S x` first): the gyroscopic moment `w x I w` is three such
    /// forms in `w`.
    #[inline(always)]
    pub fn add_quadratic_form<const P: usize>(&mut self, s: &[[f64; P]; P], x: [&Self; P]) {
        if P == 0 {
            return;
        }
        let mut y = [0.0; P];
        for (ya, sa) in y.iter_mut().zip(s) {
            *ya = terms_sum(sa, &x, |x| x.re);
        }
        let y2 = y.map(|y| 2.0 * y);
        // `2 S G`, one row per `a`, skipping the zero entries of `S`.
        let mut sg = [[0.0; N]; P];
        for (sga, sa) in sg.iter_mut().zip(s) {
            for (&c, xb) in sa.iter().zip(&x) {
                if c != 0.0 {
                    let c = 2.0 * c;
                    for (o, g) in sga.iter_mut().zip(&xb.grad) {
                        *o += c * g;
                    }
                }
            }
        }
        for i in 0..H {
            self.hess[i] += terms_sum(&y2, &x, |x| x.hess[i]);
        }
        // Column `k` of the triangle is contiguous: one vector loop over `j <= k`.
        for k in 0..N {
            let col = &mut self.hess[tri(0, k)..][..k + 1];
            let sgk: [f64; P] = core::array::from_fn(|a| sg[a][k]);
            let g: [&[f64]; P] = core::array::from_fn(|a| &x[a].grad[..k + 1]);
            for j in 0..k + 1 {
                let mut t = sgk[0] * g[0][j];
                for a in 1..P {
                    t += sgk[a] * g[a][j];
                }
                col[j] += t;
            }
        }
        for j in 0..N {
            self.grad[j] += terms_sum(&y2, &x, |x| x.grad[j]);
        }
        self.re += terms_sum(&y, &x, |x| x.re);
    }

    /// `self = sum_p c_p x_p` (`ADD = false`) or `self += sum_p c_p x_p` (`ADD = true`) in
    /// place for constants `c_p`: one sweep over the parts for all `P` terms, so `self` is
    /// stored once (and, to overwrite, needs no zeroing first). The `x_p` may be on `M >= N`
    /// directions, read through their prefix (see [`Taylor2::narrow`]), or on `M < N`
    /// directions, zero in the others (see [`Taylor2::widen`]: those parts of `self` are set to
    /// zero, or left as they are for `ADD`).
    #[inline(always)]
    pub fn lin_comb_prefix<const ADD: bool, const P: usize, const M: usize, const HM: usize>(
        &mut self,
        c: [f64; P],
        x: [&Taylor2<M, HM>; P],
    ) {
        // The directions both have (compile-time constants).
        let (gn, hn) = (if M < N { M } else { N }, if HM < H { HM } else { H });
        let re = terms_sum(&c, &x, |x| x.re);
        self.re = if ADD { self.re + re } else { re };
        for j in 0..gn {
            let s = terms_sum(&c, &x, |x| x.grad[j]);
            self.grad[j] = if ADD { self.grad[j] + s } else { s };
        }
        for i in 0..hn {
            let s = terms_sum(&c, &x, |x| x.hess[i]);
            self.hess[i] = if ADD { self.hess[i] + s } else { s };
        }
        if !ADD {
            self.grad[gn..].fill(0.0);
            self.hess[hn..].fill(0.0);
        }
    }

    /// [`Taylor2::lin_comb_prefix`] on the first `W` directions of `self` and of the `x_p`
    /// only (`HW = W (W + 1) / 2` Hessian parts; `W` at most `N` and `M`): the other parts of
    /// `self` are neither read nor written, so a wide number holding a narrower value (zero
    /// beyond `W`) is worked on in place.
    #[inline(always)]
    pub fn lin_comb_on<
        const ADD: bool,
        const P: usize,
        const W: usize,
        const HW: usize,
        const M: usize,
        const HM: usize,
    >(
        &mut self,
        c: [f64; P],
        x: [&Taylor2<M, HM>; P],
    ) {
        const {
            assert!(
                W <= N && W <= M && HW == W * (W + 1) / 2,
                "a prefix of both widths"
            )
        };
        let re = terms_sum(&c, &x, |x| x.re);
        self.re = if ADD { self.re + re } else { re };
        for j in 0..W {
            let s = terms_sum(&c, &x, |x| x.grad[j]);
            self.grad[j] = if ADD { self.grad[j] + s } else { s };
        }
        for i in 0..HW {
            let s = terms_sum(&c, &x, |x| x.hess[i]);
            self.hess[i] = if ADD { self.hess[i] + s } else { s };
        }
    }

    /// `self = c x` in place, `x` on `M >= N` directions read through its prefix (the first
    /// `N` directions; exact when its other parts are zero, see [`Taylor2::narrow`]):
    /// `re = c x.re`, `grad_j = c x_j`, `hess_jk = c x_jk`. Overwrites every part, so `self`
    /// needs no zeroing first; `c = +-1` multiplies nothing.
    #[inline(always)]
    pub fn set_scaled_prefix<const M: usize, const HM: usize>(
        &mut self,
        c: f64,
        x: &Taylor2<M, HM>,
    ) {
        let (xg, xh) = (&x.grad[..N], &x.hess[..H]);
        if c == 1.0 {
            self.re = x.re;
            self.grad.copy_from_slice(xg);
            self.hess.copy_from_slice(xh);
        } else {
            self.re = c * x.re;
            for (g, r) in self.grad.iter_mut().zip(xg) {
                *g = c * r;
            }
            for (h, r) in self.hess.iter_mut().zip(xh) {
                *h = c * r;
            }
        }
    }

    /// `self = re` (a constant: zero gradient and Hessian) in place, without a temporary.
    #[inline(always)]
    pub fn set_constant(&mut self, re: f64) {
        self.re = re;
        self.grad.fill(0.0);
        self.hess.fill(0.0);
    }

    /// Writes `self` into the first `N` of `M >= N` directions of `out` and leaves `out`'s
    /// other parts as they are: [`Taylor2::widen_into`] without the zero fill, equal to it when
    /// those parts are already zero (a buffer whose tail is zeroed once and never written).
    #[inline(always)]
    pub fn copy_into_prefix<const M: usize, const HM: usize>(&self, out: &mut Taylor2<M, HM>) {
        out.re = self.re;
        out.grad[..N].copy_from_slice(&self.grad);
        out.hess[..H].copy_from_slice(&self.hess);
    }

    /// Adds `self` to the first `N` of `M >= N` directions of `out` (`out += self.widen()`,
    /// the other parts left as they are).
    #[inline(always)]
    pub fn add_into_prefix<const M: usize, const HM: usize>(&self, out: &mut Taylor2<M, HM>) {
        out.re += self.re;
        for (o, x) in out.grad[..N].iter_mut().zip(&self.grad) {
            *o += x;
        }
        for (o, x) in out.hess[..H].iter_mut().zip(&self.hess) {
            *o += x;
        }
    }

    /// Writes `self` zero-padded to `M >= N` directions into `out` ([`Taylor2::widen`] without
    /// the temporary).
    #[inline(always)]
    pub fn widen_into<const M: usize, const HM: usize>(&self, out: &mut Taylor2<M, HM>) {
        out.re = self.re;
        out.grad[..N].copy_from_slice(&self.grad);
        out.grad[N..].fill(0.0);
        out.hess[..H].copy_from_slice(&self.hess);
        out.hess[H..].fill(0.0);
    }

    /// Part-wise `self + s * b` (the linear operations; `s = +-1`).
    #[inline(always)]
    fn axpy(mut self, s: f64, b: Self) -> Self {
        self.re += s * b.re;
        for (g, r) in self.grad.iter_mut().zip(b.grad) {
            *g += s * r;
        }
        for (h, r) in self.hess.iter_mut().zip(b.hess) {
            *h += s * r;
        }
        self
    }

    /// `1 / x`: `g' = -1/x^2`, `g'' = 2/x^3`.
    #[inline]
    pub fn recip(self) -> Self {
        let r = 1.0 / self.re;
        self.chain(r, -r * r, 2.0 * r * r * r)
    }

    /// `sin x`: `g' = cos x`, `g'' = -sin x`.
    #[inline]
    pub fn sin(self) -> Self {
        let (s, c) = self.re.sin_cos();
        self.chain(s, c, -s)
    }

    /// `cos x`: `g' = -sin x`, `g'' = -cos x`.
    #[inline]
    pub fn cos(self) -> Self {
        let (s, c) = self.re.sin_cos();
        self.chain(c, -s, -c)
    }

    /// `(sin x, cos x)` with one `sin_cos` of the value.
    #[inline]
    pub fn sin_cos(self) -> (Self, Self) {
        let (s, c) = self.re.sin_cos();
        (self.chain(s, c, -s), self.chain(c, -s, -c))
    }

    /// `exp x`: `g' = g'' = exp x`.
    #[inline]
    pub fn exp(self) -> Self {
        let e = self.re.exp();
        self.chain(e, e, e)
    }

    /// `ln x`: `g' = 1/x`, `g'' = -1/x^2` (NaN parts for `x < 0`, `-inf` value at 0).
    #[inline]
    pub fn ln(self) -> Self {
        let r = 1.0 / self.re;
        self.chain(self.re.ln(), r, -r * r)
    }

    /// `sqrt x`: `g' = 1/(2 sqrt x)`, `g'' = -1/(4 x sqrt x)` (infinite parts at 0).
    #[inline]
    pub fn sqrt(self) -> Self {
        let s = self.re.sqrt();
        let d = 0.5 / s;
        self.chain(s, d, -0.5 * d / self.re)
    }

    /// `tanh x`: `g' = 1 - tanh^2 x`, `g'' = -2 tanh x (1 - tanh^2 x)`.
    #[inline]
    pub fn tanh(self) -> Self {
        let t = self.re.tanh();
        let d = 1.0 - t * t;
        self.chain(t, d, -2.0 * t * d)
    }

    /// The first `M` directions (`HM = M (M + 1) / 2`, a prefix of the packed triangle).
    /// Exact when the other directions' parts are zero, as in a chain whose body `i` depends
    /// on the first `M` inputs only. Requires `M <= N`.
    #[inline(always)]
    pub fn narrow<const M: usize, const HM: usize>(&self) -> Taylor2<M, HM> {
        const {
            assert!(
                HM == M * (M + 1) / 2,
                "Taylor2<M, HM> needs HM = M (M + 1) / 2"
            )
        };
        // Each part written once (no zero fill first).
        Taylor2 {
            re: self.re,
            grad: core::array::from_fn(|j| self.grad[j]),
            hess: core::array::from_fn(|j| self.hess[j]),
        }
    }

    /// Zero-padded to `M >= N` directions (the new directions' parts are zero).
    #[inline(always)]
    pub fn widen<const M: usize, const HM: usize>(&self) -> Taylor2<M, HM> {
        const {
            assert!(
                HM == M * (M + 1) / 2,
                "Taylor2<M, HM> needs HM = M (M + 1) / 2"
            )
        };
        // The prefix copied, only the tail beyond it zeroed (each part written once).
        Taylor2 {
            re: self.re,
            grad: core::array::from_fn(|j| if j < N { self.grad[j] } else { 0.0 }),
            hess: core::array::from_fn(|j| if j < H { self.hess[j] } else { 0.0 }),
        }
    }
}

impl<const N: usize, const H: usize> Default for Taylor2<N, H> {
    /// The constant zero.
    #[inline]
    fn default() -> Self {
        Self::constant(0.0)
    }
}

impl<const N: usize, const H: usize> From<f64> for Taylor2<N, H> {
    /// A constant.
    #[inline]
    fn from(re: f64) -> Self {
        Self::constant(re)
    }
}

/// `Taylor2 op Taylor2` and its assign form from one method.
macro_rules! impl_binary {
    ($Op:ident, $op:ident, $OpAssign:ident, $op_assign:ident, |$a:ident, $b:ident| $body:expr) => {
        impl<const N: usize, const H: usize> $Op for Taylor2<N, H> {
            type Output = Self;
            #[inline(always)]
            fn $op(self, rhs: Self) -> Self {
                let ($a, $b) = (self, rhs);
                $body
            }
        }
        impl<const N: usize, const H: usize> $OpAssign for Taylor2<N, H> {
            #[inline(always)]
            fn $op_assign(&mut self, rhs: Self) {
                *self = $Op::$op(*self, rhs);
            }
        }
    };
}

impl_binary!(Add, add, AddAssign, add_assign, |a, b| a.axpy(1.0, b));
impl_binary!(Sub, sub, SubAssign, sub_assign, |a, b| a.axpy(-1.0, b));
impl_binary!(Mul, mul, MulAssign, mul_assign, |a, b| a.mul_t2(b));
impl_binary!(Div, div, DivAssign, div_assign, |a, b| a.mul_t2(b.recip()));

/// `Taylor2 op f64` (a constant) and its assign form.
macro_rules! impl_f64_rhs {
    ($Op:ident, $op:ident, $OpAssign:ident, $op_assign:ident, |$a:ident, $c:ident| $body:expr) => {
        impl<const N: usize, const H: usize> $Op<f64> for Taylor2<N, H> {
            type Output = Self;
            #[inline(always)]
            fn $op(self, rhs: f64) -> Self {
                let ($a, $c) = (self, rhs);
                $body
            }
        }
        impl<const N: usize, const H: usize> $OpAssign<f64> for Taylor2<N, H> {
            #[inline(always)]
            fn $op_assign(&mut self, rhs: f64) {
                *self = $Op::$op(*self, rhs);
            }
        }
    };
}

impl_f64_rhs!(Add, add, AddAssign, add_assign, |a, c| Taylor2 {
    re: a.re + c,
    ..a
});
impl_f64_rhs!(Sub, sub, SubAssign, sub_assign, |a, c| Taylor2 {
    re: a.re - c,
    ..a
});
impl_f64_rhs!(Mul, mul, MulAssign, mul_assign, |a, c| a.mul_f64(c));
impl_f64_rhs!(Div, div, DivAssign, div_assign, |a, c| a.mul_f64(1.0 / c));

/// `f64 op Taylor2`.
macro_rules! impl_f64_lhs {
    ($Op:ident, $op:ident, |$c:ident, $a:ident| $body:expr) => {
        impl<const N: usize, const H: usize> $Op<Taylor2<N, H>> for f64 {
            type Output = Taylor2<N, H>;
            #[inline(always)]
            fn $op(self, rhs: Taylor2<N, H>) -> Taylor2<N, H> {
                let ($c, $a) = (self, rhs);
                $body
            }
        }
    };
}

impl_f64_lhs!(Add, add, |c, a| a + c);
impl_f64_lhs!(Sub, sub, |c, a| (-a) + c);
impl_f64_lhs!(Mul, mul, |c, a| a.mul_f64(c));
impl_f64_lhs!(Div, div, |c, a| a.recip().mul_f64(c));

impl<const N: usize, const H: usize> AddAssign<&Taylor2<N, H>> for Taylor2<N, H> {
    /// In place, without copying the operand.
    #[inline(always)]
    fn add_assign(&mut self, rhs: &Self) {
        self.re += rhs.re;
        for (g, r) in self.grad.iter_mut().zip(&rhs.grad) {
            *g += r;
        }
        for (h, r) in self.hess.iter_mut().zip(&rhs.hess) {
            *h += r;
        }
    }
}

impl<const N: usize, const H: usize> SubAssign<&Taylor2<N, H>> for Taylor2<N, H> {
    /// In place, without copying the operand.
    #[inline(always)]
    fn sub_assign(&mut self, rhs: &Self) {
        self.re -= rhs.re;
        for (g, r) in self.grad.iter_mut().zip(&rhs.grad) {
            *g -= r;
        }
        for (h, r) in self.hess.iter_mut().zip(&rhs.hess) {
            *h -= r;
        }
    }
}

impl<const N: usize, const H: usize> Neg for Taylor2<N, H> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        self.mul_f64(-1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn packed_index_is_a_prefix_per_width() {
        let mut seen = [false; 21];
        for k in 0..6 {
            for j in 0..=k {
                let i = tri(j, k);
                assert!(i < (k + 1) * (k + 2) / 2 && !seen[i]);
                seen[i] = true;
                assert_eq!(tri(k, j), i);
            }
        }
        assert!(seen.iter().all(|&s| s));
    }

    #[test]
    fn narrow_and_widen_round_trip() {
        let x = Taylor2::<2, 3>::variable(0.3, 1).sin() * Taylor2::variable(2.0, 0);
        let w: Taylor2<4, 10> = x.widen();
        assert_eq!(w.narrow::<2, 3>(), x);
        assert!(w.grad[2..].iter().all(|&g| g == 0.0));
        assert!(w.hess[3..].iter().all(|&h| h == 0.0));
    }

    #[test]
    fn in_place_writes_match_the_by_value_forms() {
        let x = Taylor2::<2, 3>::variable(0.3, 1).sin() * Taylor2::variable(2.0, 0);
        let w: Taylor2<4, 10> = x.widen();
        // Overwrites whatever was there.
        let mut y = Taylor2::<2, 3>::variable(7.0, 0).exp();
        y.set_scaled_prefix(1.0, &w);
        assert_eq!(y, x);
        y.set_scaled_prefix(-2.5, &w);
        assert_eq!(y, x * -2.5);
        y.set_constant(4.0);
        assert_eq!(y, Taylor2::constant(4.0));
        // Prefix copy into a zero-tailed buffer = widen.
        let mut z = Taylor2::<4, 10>::constant(0.0);
        Taylor2::<2, 3>::variable(9.0, 0).copy_into_prefix(&mut z);
        x.copy_into_prefix(&mut z);
        assert_eq!(z, w);
        // Prefix sum = the sum with the widened number, the tail left as it is.
        let u = Taylor2::<4, 10>::variable(0.8, 3).cos() * Taylor2::variable(1.5, 2);
        let mut v = u;
        x.add_into_prefix(&mut v);
        assert_eq!(v, u + w);
        assert_eq!((&v.grad[2..], &v.hess[3..]), (&u.grad[2..], &u.hess[3..]));
    }

    #[test]
    fn lin_comb_prefix_sets_or_adds() {
        let x = Taylor2::<2, 3>::variable(0.3, 1).sin() * Taylor2::variable(2.0, 0);
        let y = Taylor2::<2, 3>::variable(-0.4, 0).exp();
        let (wx, wy): (Taylor2<4, 10>, Taylor2<4, 10>) = (x.widen(), y.widen());
        let mut o = Taylor2::<2, 3>::variable(5.0, 1);
        o.lin_comb_prefix::<false, 2, 4, 10>([2.0, -3.0], [&wx, &wy]);
        let e = x * 2.0 - y * 3.0;
        assert!((o.re - e.re).abs() < 1e-15);
        o.lin_comb_prefix::<true, 1, 4, 10>([0.5], [&wx]);
        let e = e + x * 0.5;
        for (a, b) in o.grad.iter().zip(&e.grad).chain(o.hess.iter().zip(&e.hess)) {
            assert!((a - b).abs() < 1e-14, "{a} vs {b}");
        }
        // Narrower inputs: the bits of the same sum over their zero-padded forms, the rest of
        // `self` (garbled first) overwritten with zeros.
        let mut w = Taylor2::<4, 10>::variable(7.0, 3) * Taylor2::variable(1.0, 2);
        w.lin_comb_prefix::<false, 2, 2, 3>([2.0, -3.0], [&x, &y]);
        let mut v = Taylor2::<4, 10>::constant(0.0);
        v.lin_comb_prefix::<false, 2, 4, 10>([2.0, -3.0], [&wx, &wy]);
        assert_eq!(w, v);
        assert!(w.grad[2..].iter().chain(&w.hess[3..]).all(|&h| h == 0.0));
    }

    #[test]
    fn add_quadratic_form_is_the_sum_of_products() {
        let x = Taylor2::<3, 6>::variable(0.3, 0).sin() * Taylor2::variable(2.0, 2);
        let y = Taylor2::<3, 6>::variable(-1.1, 1).exp() + x;
        let z = Taylor2::<3, 6>::variable(0.7, 2).cos() * y;
        let s = [[0.5, -1.5, 0.0], [-1.5, 2.0, 0.25], [0.0, 0.25, -3.0]];
        let mut f = y;
        f.add_quadratic_form(&s, [&x, &y, &z]);
        let v = [x, y, z];
        let mut g = y;
        for a in 0..3 {
            for b in 0..3 {
                g += v[a] * v[b] * s[a][b];
            }
        }
        assert!((f.re - g.re).abs() < 1e-13);
        for (a, b) in f.grad.iter().zip(&g.grad).chain(f.hess.iter().zip(&g.hess)) {
            assert!((a - b).abs() < 1e-13, "{a} vs {b}");
        }
    }

    #[test]
    fn lin_comb_on_works_on_the_prefix_only() {
        let x = Taylor2::<2, 3>::variable(0.3, 1).sin() * Taylor2::variable(2.0, 0);
        let y = Taylor2::<2, 3>::variable(-0.4, 0).exp();
        let (wx, wy): (Taylor2<4, 10>, Taylor2<4, 10>) = (x.widen(), y.widen());
        // A wide output whose tail holds garbage: left as it is.
        let mut o = Taylor2::<4, 10>::variable(7.0, 3) * Taylor2::variable(1.0, 2);
        let tail = (o.grad[2..].to_vec(), o.hess[3..].to_vec());
        o.lin_comb_on::<false, 2, 2, 3, 4, 10>([2.0, -3.0], [&wx, &wy]);
        let mut e = Taylor2::<2, 3>::constant(0.0);
        e.lin_comb_prefix::<false, 2, 2, 3>([2.0, -3.0], [&x, &y]);
        assert_eq!(o.narrow::<2, 3>(), e);
        assert_eq!((o.grad[2..].to_vec(), o.hess[3..].to_vec()), tail);
        o.lin_comb_on::<true, 1, 2, 3, 4, 10>([0.5], [&wx]);
        e.lin_comb_prefix::<true, 1, 2, 3>([0.5], [&x]);
        assert_eq!(o.narrow::<2, 3>(), e);
        assert_eq!((o.grad[2..].to_vec(), o.hess[3..].to_vec()), tail);
    }

    #[test]
    fn add_mul_diff_is_the_sum_of_products() {
        let x = Taylor2::<3, 6>::variable(0.3, 0).sin() * Taylor2::variable(2.0, 2);
        let y = Taylor2::<3, 6>::variable(-1.1, 1).exp() + x;
        let z = Taylor2::<3, 6>::variable(0.7, 2).cos() * y;
        let mut f = z;
        f.add_mul_diff([(&x, &y), (&z, &x)], [(&y, &z), (&x, &x)]);
        let g = z + x * y + z * x - y * z - x * x;
        assert!((f.re - g.re).abs() < 1e-14);
        for (a, b) in f.grad.iter().zip(&g.grad).chain(f.hess.iter().zip(&g.hess)) {
            assert!((a - b).abs() < 1e-14, "{a} vs {b}");
        }
    }
}
