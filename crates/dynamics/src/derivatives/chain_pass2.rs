//! The second-order chain pass: `tau(q, qd, qdd)` of a tree of revolute z joints with up to six
//! joints on the symmetric second-order Taylor number [`Taylor2`] in the 12 directions
//! `(q_0, qd_0, q_1, qd_1, ...)` (interleaved per joint), so one pass gives the Hessians of
//! every `tau_i` in `(q, qd)`: `d2 tau / dq2`, `d2 tau / dq dqd` and `d2 tau / dqd2`.
//!
//! Compared with the three `Dual<Dual<f64, 6>, 6>` RNEA passes of the generic path:
//! * the symmetric Hessian is stored and computed once: 91 parts instead of 3 x 49 for the
//!   three blocks, and a product costs `4 H + 2 N + 1 = 337` multiplications instead of
//!   3 x 169 for three `Dual<Dual<f64, 6>, 6>` products;
//! * body `i`'s forward pass depends on the joints `0..=i` only (parents come first), so it runs
//!   on `Taylor2<2 (i + 1), ..>` (6, 15, 28, 45, 66, 91 parts), the triangle of its directions
//!   being a prefix of the packed Hessian ([`Taylor2::narrow`]);
//! * `cos q_i`, `sin q_i` and `qd_i` are [`OneHot2`] numbers (one gradient and one Hessian
//!   entry), so joint rotations and `v x S qd_i` are cheap products;
//! * where `q_0` is cyclic (joint 0 vertical on a fixed base, as on floor-mounted arms: see
//!   [`q0_is_cyclic`]) every part along it is exactly zero, so the pass runs without that
//!   direction: 11 directions (`qd_0, q_1, qd_1, ...`), widths `2 i + 1`, 66 instead of 78
//!   Hessian parts at full width, the other parts bit for bit the same.
//!
//! The backward pass accumulates subtree forces and runs on the full width. Motor terms
//! (armature, friction) depend on `qd_i` alone and come from the generic `motor_torque` on a
//! hyper-dual `Dual<Dual<f64, 1>, 1>`. The recursion is that of [`crate::algorithm::rnea`]
//! (`v = Rz^T X^-1 v_p + z qd`, `a = Rz^T X^-1 a_p + z qdd + v x z qd`, `f = I a + v x* I v`,
//! `tau = z . n + motor`, `f_p += X Rz f`); every derivative is that of the arithmetic rules of
//! `Taylor2`, i.e. forward-mode automatic differentiation, nothing written by hand.

use super::chain_pass::CHUNK_JOINTS;
use super::motor::motor_torque;
use crate::model::Model;
use crate::spatial::{CentralInertia, Mat3, Placement};
use dual::{Dual, Taylor2, tri};

/// Directions of the pass: `q_i -> 2 i`, `qd_i -> 2 i + 1`.
pub(crate) const WIDTH: usize = 2 * CHUNK_JOINTS;
/// The packed Hessian length of the backward pass's full width.
const HFULL: usize = WIDTH * (WIDTH + 1) / 2;
/// Directions when `q_0` is cyclic (see [`q0_is_cyclic`]): `q_i -> 2 i - 1` (`i >= 1`),
/// `qd_i -> 2 i`.
pub(crate) const WIDTH_CYCLIC: usize = WIDTH - 1;
/// The packed Hessian length of the backward pass's full width when `q_0` is cyclic.
const HFULL_CYCLIC: usize = WIDTH_CYCLIC * (WIDTH_CYCLIC + 1) / 2;
/// The direction of an input that is not one (a constant rotation in [`OneHot2::rotate_pair`]).
const NONE: usize = usize::MAX;

/// A spatial vector `(angular; linear)` of width `W`.
pub(crate) type Sv<const W: usize, const H: usize> = [Taylor2<W, H>; 6];

/// `re + d dx_k + dd dx_k^2 / 2`: a function of the single input `x_k` (the direction `k` is a
/// compile-time parameter of the products).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct OneHot2 {
    pub(crate) re: f64,
    pub(crate) d: f64,
    pub(crate) dd: f64,
}

impl OneHot2 {
    /// `(sin x, cos x)` of the seeded input `x`: `(s, c, -s)` and `(c, -s, -c)`.
    #[inline(always)]
    pub(crate) fn sin_cos(x: f64) -> (Self, Self) {
        let (s, c) = x.sin_cos();
        (
            OneHot2 {
                re: s,
                d: c,
                dd: -s,
            },
            OneHot2 {
                re: c,
                d: -s,
                dd: -c,
            },
        )
    }

    /// The seeded input `x` itself.
    #[inline(always)]
    pub(crate) fn variable(x: f64) -> Self {
        OneHot2 {
            re: x,
            d: 1.0,
            dd: 0.0,
        }
    }

    /// `-self`.
    #[inline(always)]
    pub(crate) fn neg(self) -> Self {
        OneHot2 {
            re: -self.re,
            d: -self.d,
            dd: -self.dd,
        }
    }

    /// The plane rotation `(x, y) <- (c x + s y, c y - s x)` in place, `c = self`, `s` functions
    /// of input `k` alone (`Rz^T` on the `x, y` components; `Rz` with `-s`). The product rule
    /// `(f x)_jl = f x_jl + f_j x_l + f_l x_j + f_jl x` with only `f_k = d` and `f_kk = dd`
    /// nonzero: a dense scaling plus the one-hot row and column of each Hessian are added first,
    /// from the gradients before they are overwritten. `k` may be a run-time value (the
    /// backward pass) or a constant (the forward pass, one build per width anyway).
    #[inline(always)]
    pub(crate) fn rotate_pair<const W: usize, const H: usize>(
        self,
        s: OneHot2,
        k: usize,
        x: &mut Taylor2<W, H>,
        y: &mut Taylor2<W, H>,
    ) {
        self.rotate_pair_on::<W, H, W, H>(s, k, x, y);
    }

    /// [`OneHot2::rotate_pair`] on the first `W` directions of numbers on `N >= W` (the other
    /// parts neither read nor written: a wide buffer worked on in place).
    #[inline(always)]
    pub(crate) fn rotate_pair_on<
        const W: usize,
        const H: usize,
        const N: usize,
        const HN: usize,
    >(
        self,
        s: OneHot2,
        k: usize,
        x: &mut Taylor2<N, HN>,
        y: &mut Taylor2<N, HN>,
    ) {
        const { assert!(W <= N && H <= HN) };
        let c = self;
        for (hx, hy) in x.hess[..H].iter_mut().zip(y.hess[..H].iter_mut()) {
            let (a, b) = (*hx, *hy);
            *hx = c.re * a + s.re * b;
            *hy = c.re * b - s.re * a;
        }
        if k < W {
            let (gx, gy) = (&x.grad, &y.grad);
            let (hx, hy) = (&mut x.hess, &mut y.hess);
            // Column k above the diagonal is contiguous: one vector loop.
            let (cx, cy) = (&mut hx[tri(0, k)..][..k], &mut hy[tri(0, k)..][..k]);
            for (((hx, hy), gx), gy) in cx.iter_mut().zip(cy.iter_mut()).zip(gx).zip(gy) {
                *hx += c.d * gx + s.d * gy;
                *hy += c.d * gy - s.d * gx;
            }
            hx[tri(k, k)] += 2.0 * (c.d * gx[k] + s.d * gy[k]) + (c.dd * x.re + s.dd * y.re);
            hy[tri(k, k)] += 2.0 * (c.d * gy[k] - s.d * gx[k]) + (c.dd * y.re - s.dd * x.re);
            for l in k + 1..W {
                hx[tri(k, l)] += c.d * gx[l] + s.d * gy[l];
                hy[tri(k, l)] += c.d * gy[l] - s.d * gx[l];
            }
        }
        for (gx, gy) in x.grad[..W].iter_mut().zip(y.grad[..W].iter_mut()) {
            let (a, b) = (*gx, *gy);
            *gx = c.re * a + s.re * b;
            *gy = c.re * b - s.re * a;
        }
        let (a, b) = (x.re, y.re);
        if k < W {
            x.grad[k] += c.d * a + s.d * b;
            y.grad[k] += c.d * b - s.d * a;
        }
        x.re = c.re * a + s.re * b;
        y.re = c.re * b - s.re * a;
    }

    /// `out += self x` (the product rule of [`OneHot2::rotate_pair`], accumulated in place).
    #[inline(always)]
    fn add_mul_to<const K: usize, const W: usize, const H: usize>(
        self,
        x: &Taylor2<W, H>,
        out: &mut Taylor2<W, H>,
    ) {
        out.add_scaled(self.re, x);
        if K < W {
            out.grad[K] += self.d * x.re;
            for j in 0..K {
                out.hess[tri(j, K)] += self.d * x.grad[j];
            }
            out.hess[tri(K, K)] += 2.0 * self.d * x.grad[K] + self.dd * x.re;
            for l in K + 1..W {
                out.hess[tri(K, l)] += self.d * x.grad[l];
            }
        }
    }
}

impl OneHot2 {
    /// [`OneHot2::add_mul_to`] with the direction `k` a run-time value (`k >= W`: none, the
    /// number acts as the constant `re`).
    #[inline(always)]
    pub(crate) fn add_mul_to_dir<const W: usize, const H: usize>(
        self,
        k: usize,
        x: &Taylor2<W, H>,
        out: &mut Taylor2<W, H>,
    ) {
        self.add_mul_to_dir_on::<W, H, W, H>(k, x, out);
    }

    /// [`OneHot2::add_mul_to_dir`] on the first `W` directions of numbers on `N >= W`.
    #[inline(always)]
    pub(crate) fn add_mul_to_dir_on<
        const W: usize,
        const H: usize,
        const N: usize,
        const HN: usize,
    >(
        self,
        k: usize,
        x: &Taylor2<N, HN>,
        out: &mut Taylor2<N, HN>,
    ) {
        const { assert!(W <= N && H <= HN) };
        out.re += self.re * x.re;
        for (o, g) in out.grad[..W].iter_mut().zip(&x.grad[..W]) {
            *o += self.re * g;
        }
        for (o, h) in out.hess[..H].iter_mut().zip(&x.hess[..H]) {
            *o += self.re * h;
        }
        if k < W {
            out.grad[k] += self.d * x.re;
            let col = &mut out.hess[tri(0, k)..][..k];
            for (h, g) in col.iter_mut().zip(&x.grad) {
                *h += self.d * g;
            }
            out.hess[tri(k, k)] += 2.0 * self.d * x.grad[k] + self.dd * x.re;
            for l in k + 1..W {
                out.hess[tri(k, l)] += self.d * x.grad[l];
            }
        }
    }
}

/// One body's forward-pass quantities on its own width `W`, kept between passes: every part is
/// overwritten before it is read, so no zeroed temporaries (a 91-part number is 728 bytes; the
/// zero fills and by-value copies were a quarter of the pass).
#[derive(Clone, Debug)]
pub(crate) struct Scratch<const W: usize, const H: usize> {
    /// `v` (after the joint rotation and `z qd`).
    pub(crate) v: Sv<W, H>,
    /// `a`.
    pub(crate) a: Sv<W, H>,
    /// `I v`.
    pub(crate) hv: Sv<W, H>,
    /// `f = I a + v x* I v`.
    pub(crate) f: Sv<W, H>,
}

impl<const W: usize, const H: usize> Scratch<W, H> {
    pub(crate) fn new() -> Self {
        let z = [Taylor2::constant(0.0); 6];
        Scratch {
            v: z,
            a: z,
            hv: z,
            f: z,
        }
    }
}

/// A [`Scratch`] per body width `2 (i + 1)` (`q_0` a direction).
#[derive(Clone, Debug)]
struct Scratches {
    s2: Scratch<2, 3>,
    s4: Scratch<4, 10>,
    s6: Scratch<6, 21>,
    s8: Scratch<8, 36>,
    s10: Scratch<10, 55>,
    s12: Scratch<12, 78>,
}

/// A [`Scratch`] per body width `2 i + 1` (`q_0` cyclic, not a direction).
#[derive(Clone, Debug)]
struct ScratchesCyclic {
    s1: Scratch<1, 1>,
    s3: Scratch<3, 6>,
    s5: Scratch<5, 15>,
    s7: Scratch<7, 28>,
    s9: Scratch<9, 45>,
    s11: Scratch<11, 66>,
}

/// The forward pass of each body on its own width, for one direction layout.
trait Bodies<const FW: usize, const FH: usize> {
    /// Leading directions left out: 1 when `q_0` is cyclic, else 0 (`q_i -> 2 i - DROPPED`).
    const DROPPED: usize;
    fn new() -> Self;
    /// Body `i`'s forward pass.
    fn forward(&mut self, i: usize, o: Forward<'_, FW, FH>);
    /// `out += f_i` from body `i`'s scratch (see [`Forward::own`]).
    fn add_force(&self, i: usize, out: &mut Sv<FW, FH>);
}

/// `out += f` for `f` on a prefix of `out`'s directions.
#[inline(always)]
fn add_force<const W: usize, const H: usize, const FW: usize, const FH: usize>(
    s: &Scratch<W, H>,
    out: &mut Sv<FW, FH>,
) {
    for (f, o) in s.f.iter().zip(out) {
        f.add_into_prefix(o);
    }
}

impl Bodies<WIDTH, HFULL> for Scratches {
    const DROPPED: usize = 0;
    fn new() -> Self {
        Scratches {
            s2: Scratch::new(),
            s4: Scratch::new(),
            s6: Scratch::new(),
            s8: Scratch::new(),
            s10: Scratch::new(),
            s12: Scratch::new(),
        }
    }
    #[inline(always)]
    fn forward(&mut self, i: usize, o: Forward<'_, WIDTH, HFULL>) {
        // Body i's width 2 (i + 1), `q_i` along 2 i: compile-time constants of the body code;
        // body i - 1's scratch (width 2 i) is the one a parent i - 1 is read from.
        let Scratches {
            s2,
            s4,
            s6,
            s8,
            s10,
            s12,
        } = self;
        match i {
            0 => forward_body::<2, 3, 0, 1, 2, 3, WIDTH, HFULL>(o, None, s2),
            1 => forward_body::<4, 10, 2, 3, 2, 3, WIDTH, HFULL>(o, Some(s2), s4),
            2 => forward_body::<6, 21, 4, 5, 4, 10, WIDTH, HFULL>(o, Some(s4), s6),
            3 => forward_body::<8, 36, 6, 7, 6, 21, WIDTH, HFULL>(o, Some(s6), s8),
            4 => forward_body::<10, 55, 8, 9, 8, 36, WIDTH, HFULL>(o, Some(s8), s10),
            _ => forward_body::<12, 78, 10, 11, 10, 55, WIDTH, HFULL>(o, Some(s10), s12),
        }
    }
    #[inline(always)]
    fn add_force(&self, i: usize, out: &mut Sv<WIDTH, HFULL>) {
        match i {
            0 => add_force(&self.s2, out),
            1 => add_force(&self.s4, out),
            2 => add_force(&self.s6, out),
            3 => add_force(&self.s8, out),
            4 => add_force(&self.s10, out),
            _ => add_force(&self.s12, out),
        }
    }
}

impl Bodies<WIDTH_CYCLIC, HFULL_CYCLIC> for ScratchesCyclic {
    const DROPPED: usize = 1;
    fn new() -> Self {
        ScratchesCyclic {
            s1: Scratch::new(),
            s3: Scratch::new(),
            s5: Scratch::new(),
            s7: Scratch::new(),
            s9: Scratch::new(),
            s11: Scratch::new(),
        }
    }
    #[inline(always)]
    fn forward(&mut self, i: usize, o: Forward<'_, WIDTH_CYCLIC, HFULL_CYCLIC>) {
        // Body i's width 2 i + 1, `q_i` along 2 i - 1 (body 0: none, its rotation a constant).
        let ScratchesCyclic {
            s1,
            s3,
            s5,
            s7,
            s9,
            s11,
        } = self;
        const W: usize = WIDTH_CYCLIC;
        const H: usize = HFULL_CYCLIC;
        match i {
            0 => forward_body::<1, 1, NONE, 0, 1, 1, W, H>(o, None, s1),
            1 => forward_body::<3, 6, 1, 2, 1, 1, W, H>(o, Some(s1), s3),
            2 => forward_body::<5, 15, 3, 4, 3, 6, W, H>(o, Some(s3), s5),
            3 => forward_body::<7, 28, 5, 6, 5, 15, W, H>(o, Some(s5), s7),
            4 => forward_body::<9, 45, 7, 8, 7, 28, W, H>(o, Some(s7), s9),
            _ => forward_body::<11, 66, 9, 10, 9, 45, W, H>(o, Some(s9), s11),
        }
    }
    #[inline(always)]
    fn add_force(&self, i: usize, out: &mut Sv<WIDTH_CYCLIC, HFULL_CYCLIC>) {
        match i {
            0 => add_force(&self.s1, out),
            1 => add_force(&self.s3, out),
            2 => add_force(&self.s5, out),
            3 => add_force(&self.s7, out),
            4 => add_force(&self.s9, out),
            _ => add_force(&self.s11, out),
        }
    }
}

/// One direction layout's forward-pass quantities zero-padded to its full width `FW` and its
/// width-specific scratch `S`.
///
/// The tails of `v[i]` and `a[i]` beyond body `i`'s width are zeroed here once and never
/// written (the forward pass writes the prefix only); `f[i]`'s tail receives the children's
/// forces in the backward pass, so the forward pass re-zeroes it, except where body `i + 1`
/// is `i`'s only child ([`Forward::own`]): that child's step overwrites `f[i]`. After the pass `f[i][2]`
/// (the `z` moment, not read again once passed to the parent) holds `tau_i`; the motor's
/// curvature `d2 tau_i / dqd_i^2` is left out of its Hessian (kept in
/// [`Chain2Buffers::motor_curvature`]), so that this Hessian is the rigid body's.
#[derive(Clone, Debug)]
struct LayoutBuffers<const FW: usize, const FH: usize, S> {
    v: Vec<Sv<FW, FH>>,
    a: Vec<Sv<FW, FH>>,
    f: Vec<Sv<FW, FH>>,
    /// Width-specific forward scratch (boxed: 48 kB for 12 directions, 39 kB for 11).
    scratch: Box<S>,
}

impl<const FW: usize, const FH: usize, S: Bodies<FW, FH>> LayoutBuffers<FW, FH, S> {
    fn new(n: usize) -> Self {
        let z = [Taylor2::constant(0.0); 6];
        LayoutBuffers {
            v: vec![z; n],
            a: vec![z; n],
            f: vec![z; n],
            scratch: Box::new(S::new()),
        }
    }
}

/// The last pass's forces in the layout it ran in: `tau_i` is `[i][2]` (see
/// [`LayoutBuffers`]).
pub(crate) enum Tau<'a> {
    /// `q_0` a direction ([`WIDTH`]).
    All(&'a [Sv<WIDTH, HFULL>]),
    /// `q_0` cyclic, not a direction ([`WIDTH_CYCLIC`]).
    Cyclic(&'a [Sv<WIDTH_CYCLIC, HFULL_CYCLIC>]),
}

/// Per-pass state: both direction layouts' buffers and what they share.
#[derive(Clone, Debug)]
pub(crate) struct Chain2Buffers {
    all: LayoutBuffers<WIDTH, HFULL, Scratches>,
    cyclic: LayoutBuffers<WIDTH_CYCLIC, HFULL_CYCLIC, ScratchesCyclic>,
    /// Whether the last pass ran with `q_0` cyclic.
    last_cyclic: bool,
    /// `(sin q_i, cos q_i)`.
    rot: Vec<(OneHot2, OneHot2)>,
    /// The base's acceleration in each root body's frame before its joint
    /// ([`base_acceleration`]; the other entries are not read).
    base: Vec<[f64; 3]>,
    /// Keep `q_0` a direction even where it is cyclic (the tests compare the two layouts).
    pub(crate) keep_q0_direction: bool,
    /// `d2 motor_i / dqd_i^2` (nonzero for smooth Coulomb friction).
    pub(crate) motor_curvature: Vec<f64>,
}

impl Chain2Buffers {
    pub(crate) fn new(n: usize) -> Self {
        let (s, c) = OneHot2::sin_cos(0.0);
        Chain2Buffers {
            all: LayoutBuffers::new(n),
            cyclic: LayoutBuffers::new(n),
            last_cyclic: false,
            rot: vec![(s, c); n],
            base: vec![[0.0; 3]; n],
            keep_q0_direction: false,
            motor_curvature: vec![0.0; n],
        }
    }

    /// `tau` of the last pass: `[i][2]` of what this returns.
    pub(crate) fn tau(&self) -> Tau<'_> {
        if self.last_cyclic {
            Tau::Cyclic(&self.cyclic.f)
        } else {
            Tau::All(&self.all.f)
        }
    }
}

/// `out = sum_c row_c x_c` (`ADD = false`) or `out += sum_c row_c x_c` (`ADD = true`) for
/// constants `row`, skipping zeros (on a 91-part number a skipped product saves 91
/// multiplications; DH placements are mostly signed permutations): the nonzero terms are
/// gathered and summed in one sweep over the parts ([`Taylor2::lin_comb_prefix`], dispatched on their count), so
/// `out` is stored once and needs no zeroing first. `x_c` may be wider than `out` (read
/// through its prefix) or narrower (zero-padded).
#[inline(always)]
pub(crate) fn set_lin<
    const ADD: bool,
    const W: usize,
    const H: usize,
    const M: usize,
    const HM: usize,
>(
    out: &mut Taylor2<W, H>,
    row: [f64; 6],
    x: [&Taylor2<M, HM>; 6],
) {
    let (c, xs, n) = nonzero_terms(row, x);
    /// The first `P` gathered terms.
    macro_rules! terms {
        ($p:literal) => {
            out.lin_comb_prefix::<ADD, $p, M, HM>(
                core::array::from_fn(|k| c[k]),
                core::array::from_fn(|k| xs[k]),
            )
        };
    }
    match n {
        0 => {
            if !ADD {
                out.set_constant(0.0);
            }
        }
        1 => terms!(1),
        2 => terms!(2),
        3 => terms!(3),
        4 => terms!(4),
        5 => terms!(5),
        _ => terms!(6),
    }
}

/// [`set_lin`] on the first `W` directions of `out` and the `x_c`, all on wider numbers (the
/// other parts neither read nor written; [`Taylor2::lin_comb_on`]).
#[inline(always)]
pub(crate) fn set_lin_on<
    const ADD: bool,
    const W: usize,
    const H: usize,
    const N: usize,
    const HN: usize,
    const M: usize,
    const HM: usize,
>(
    out: &mut Taylor2<N, HN>,
    row: [f64; 6],
    x: [&Taylor2<M, HM>; 6],
) {
    let (c, xs, n) = nonzero_terms(row, x);
    macro_rules! terms {
        ($p:literal) => {
            out.lin_comb_on::<ADD, $p, W, H, M, HM>(
                core::array::from_fn(|k| c[k]),
                core::array::from_fn(|k| xs[k]),
            )
        };
    }
    match n {
        0 => {
            if !ADD {
                out.re = 0.0;
                out.grad[..W].fill(0.0);
                out.hess[..H].fill(0.0);
            }
        }
        1 => terms!(1),
        2 => terms!(2),
        3 => terms!(3),
        4 => terms!(4),
        5 => terms!(5),
        _ => terms!(6),
    }
}

/// The nonzero coefficients of `row` and their inputs, first, and their count.
#[inline(always)]
fn nonzero_terms<T>(row: [f64; 6], x: [&T; 6]) -> ([f64; 6], [&T; 6], usize) {
    let (mut c, mut xs) = ([0.0; 6], [x[0]; 6]);
    let mut n = 0;
    for (&r, xr) in row.iter().zip(x) {
        if r != 0.0 {
            c[n] = r;
            xs[n] = xr;
            n += 1;
        }
    }
    (c, xs, n)
}

/// `[m_r0, m_r1, m_r2, n_r0, n_r1, n_r2]`: row `r` of the block row `[m n]`.
#[inline(always)]
pub(crate) fn row2(m: &[[f64; 3]; 3], n: &[[f64; 3]; 3], r: usize) -> [f64; 6] {
    [m[r][0], m[r][1], m[r][2], n[r][0], n[r][1], n[r][2]]
}

/// Motion from the parent frame into `o`: `w' = R^T w`, `v' = R^T v - R^T [p]x w`, from the
/// parent's width `M` (a full-width buffer read through its prefix, or the parent's own
/// narrower width, zero-padded).
#[inline(always)]
pub(crate) fn act_inv_motion<const W: usize, const H: usize, const M: usize, const HM: usize>(
    x: &Placement,
    m: &Sv<M, HM>,
    o: &mut Sv<W, H>,
) {
    let uw = [&m[3], &m[4], &m[5], &m[0], &m[1], &m[2]];
    let zero = [[0.0; 3]; 3];
    for r in 0..3 {
        set_lin::<false, W, H, M, HM>(&mut o[r], row2(&zero, &x.rt, r), uw);
        set_lin::<false, W, H, M, HM>(&mut o[3 + r], row2(&x.rt, &x.neg_rt_px, r), uw);
    }
}

/// `o = (I_c w, m u_c)` with `u_c = u - c x w`: the momentum about the centre of mass `c` of
/// the body moving with twist `v = (w, u)` (or, for an acceleration, `I_c alpha` and `m a_c`).
#[inline(always)]
pub(crate) fn central_mul<const W: usize, const H: usize>(
    y: &CentralInertia,
    v: &Sv<W, H>,
    o: &mut Sv<W, H>,
) {
    let neg_mcx = Mat3::skew(&y.com).0.map(|r| r.map(|c| -y.mass * c));
    let mut m_one = [[0.0; 3]; 3];
    for r in 0..3 {
        m_one[r][r] = y.mass;
    }
    let zero = [[0.0; 3]; 3];
    let wu = [&v[0], &v[1], &v[2], &v[3], &v[4], &v[5]];
    for r in 0..3 {
        set_lin::<false, W, H, W, H>(&mut o[r], row2(&y.rot_com.0, &zero, r), wu);
        set_lin::<false, W, H, W, H>(&mut o[3 + r], row2(&neg_mcx, &m_one, r), wu);
    }
}

/// `f = I a + v x* I v` about the centre of mass (see `chain_pass::body_force`), `hv` a
/// temporary: `hv = (I_c w, m u_c)`, `f_l = m a_c + w x m u_c`,
/// `n = I_c alpha + w x I_c w + c x f_l`.
#[inline(always)]
pub(crate) fn body_force<const W: usize, const H: usize>(
    inertia: &CentralInertia,
    v: &Sv<W, H>,
    a: &Sv<W, H>,
    hv: &mut Sv<W, H>,
    f: &mut Sv<W, H>,
) {
    central_mul(inertia, v, hv);
    central_mul(inertia, a, f);
    for r in 0..3 {
        let (r1, r2) = ((r + 1) % 3, (r + 2) % 3);
        // (x x y)_r = x_r1 y_r2 - x_r2 y_r1.
        f[r].add_mul_diff([(&v[r1], &hv[r2])], [(&v[r2], &hv[r1])]);
        f[3 + r].add_mul_diff([(&v[r1], &hv[3 + r2])], [(&v[r2], &hv[3 + r1])]);
    }
    let (n, fl) = f.split_at_mut(3);
    let cx = Mat3::skew(&inertia.com).0;
    let fl = [&fl[0], &fl[1], &fl[2], &fl[0], &fl[1], &fl[2]];
    for (r, nr) in n.iter_mut().enumerate() {
        set_lin::<true, W, H, W, H>(nr, row2(&cx, &[[0.0; 3]; 3], r), fl);
    }
}

/// The base's acceleration in a root body's frame before its joint: at rest, accelerating by
/// `-g` (gravity enters as a base acceleration), so `a = (0, R^T (-g))`.
#[inline(always)]
pub(crate) fn base_acceleration(xf: &Placement, gravity: &[f64; 3]) -> [f64; 3] {
    let mut a = [0.0; 3];
    for (ar, rt) in a.iter_mut().zip(&xf.rt) {
        for (&r, &g) in rt.iter().zip(gravity) {
            if r != 0.0 {
                *ar += r * -g;
            }
        }
    }
    a
}

/// Whether `tau` does not depend on `q_0` at all (a cyclic coordinate): the first body hangs
/// from the fixed base and its joint axis is parallel to gravity (the usual floor-mounted arm,
/// the PUMA-560), or there is no gravity. Turning joint 0 then turns the whole arm about the
/// gravity axis, and every body-frame velocity, acceleration and force stays the same. In the
/// pass, exactly: the base acceleration has zero `x`, `y` in body 0's frame, so `Rz(q_0)`
/// leaves it as it is and no part along `q_0` is ever nonzero; the pass then runs without that
/// direction (11 instead of 12, widths `2 i + 1`: 18 % fewer Hessian parts), the other parts
/// bit for bit those of the 12-direction pass.
pub(crate) fn q0_is_cyclic(base_acceleration_0: &[f64; 3]) -> bool {
    base_acceleration_0[0] == 0.0 && base_acceleration_0[1] == 0.0
}

simd::dispatched! {
    /// `tau(q, qd, qdd)` with its gradient and Hessian in `(q, qd)` (interleaved directions, see
    /// the module doc; without `q_0` when it is cyclic, see [`q0_is_cyclic`]) into `buf`
    /// ([`Chain2Buffers::tau`]), armature and friction included. Requires `Kernel::second` is `Chain` (`Model::kernel`). Built for
    /// each instruction set, run in the CPU's best ([`simd`]), bit for bit the baseline's.
    pub(crate) fn chain_rnea2['a][](
        model: &'a Model,
        buf: &'a mut Chain2Buffers,
        q: &'a [f64],
        qd: &'a [f64],
        qdd: &'a [f64],
    ) {
        for (i, b) in model.bodies.iter().enumerate() {
            buf.rot[i] = OneHot2::sin_cos(b.joint_angle(q[i]));
            if b.parent.is_none() {
                buf.base[i] = base_acceleration(&model.placements[i], &model.gravity.0);
            }
        }
        let Chain2Buffers {
            all,
            cyclic,
            last_cyclic,
            rot,
            base,
            keep_q0_direction,
            motor_curvature,
        } = buf;
        let shared = Shared {
            rot,
            base,
            motor_curvature,
        };
        *last_cyclic = !*keep_q0_direction && base.first().is_some_and(q0_is_cyclic);
        if *last_cyclic {
            pass(model, shared, cyclic, qd, qdd);
        } else {
            pass(model, shared, all, qd, qdd);
        }
    }
}

/// The state both layouts share.
struct Shared<'a> {
    rot: &'a [(OneHot2, OneHot2)],
    base: &'a [[f64; 3]],
    motor_curvature: &'a mut [f64],
}

/// The forward and backward passes in one layout.
#[inline(always)]
fn pass<const FW: usize, const FH: usize, S: Bodies<FW, FH>>(
    model: &Model,
    shared: Shared<'_>,
    buf: &mut LayoutBuffers<FW, FH, S>,
    qd: &[f64],
    qdd: &[f64],
) {
    let Shared {
        rot,
        base,
        motor_curvature,
    } = shared;
    let central = model.central.as_deref().unwrap_or_default();
    for (i, inertia) in central.iter().enumerate() {
        let LayoutBuffers {
            v, a, f, scratch, ..
        } = &mut *buf;
        let o = Forward {
            model,
            i,
            qd: qd[i],
            qdd: qdd[i],
            xf: &model.placements[i],
            inertia,
            base: &base[i],
            rot: rot[i],
            v,
            a,
            f: &mut f[i],
            full: model.has_other_child[i],
            own: model.only_child_is_next[i],
        };
        scratch.forward(i, o);
    }
    for i in (0..model.bodies.len()).rev() {
        let back = Backward {
            model,
            i,
            qd: qd[i],
            qdd: qdd[i],
            xf: &model.placements[i],
            rot: rot[i],
            motor_curvature: &mut motor_curvature[i],
        };
        let own_parent = model.bodies[i]
            .parent
            .filter(|&p| model.only_child_is_next[p]);
        backward_body::<FW, FH>(back, S::DROPPED, own_parent.is_some(), &mut buf.f);
        if let Some(p) = own_parent {
            buf.scratch.add_force(p, &mut buf.f[p]);
        }
    }
}

/// Body `i`'s inputs and full-width outputs in the forward pass.
struct Forward<'a, const FW: usize, const FH: usize> {
    model: &'a Model,
    i: usize,
    qd: f64,
    qdd: f64,
    xf: &'a Placement,
    /// Body `i`'s inertia about its centre of mass.
    inertia: &'a CentralInertia,
    /// The base's acceleration, read if body `i` is a root.
    base: &'a [f64; 3],
    rot: (OneHot2, OneHot2),
    /// Every body's `v` (the parent's is read, body `i`'s prefix written).
    v: &'a mut [Sv<FW, FH>],
    /// Every body's `a` (likewise).
    a: &'a mut [Sv<FW, FH>],
    /// Body `i`'s `f`, written zero-padded.
    f: &'a mut Sv<FW, FH>,
    /// Whether `v[i]` and `a[i]` are written: only when a body other than `i + 1` has `i` for
    /// parent (`Model::has_other_child`; body `i + 1` reads them from `i`'s scratch).
    full: bool,
    /// Whether `f` stays in the scratch, not written: body `i + 1` is `i`'s only child
    /// (`Model::only_child_is_next`). Its backward step then writes its transmitted force over
    /// `f[i]` and adds `f_i` to it: no zero-padded copy, no reading of `f[i]` before the sum.
    own: bool,
}

/// Forward pass of body `i` on width `W` (`H = W (W + 1) / 2`), `q_i` along `K = W - 2`
/// ([`NONE`] for a cyclic `q_0`), `qd_i` along `KD = W - 1`, in the scratch `s` of that width;
/// `prev` is body `i - 1`'s scratch (width `MP = W - 2`), read when it is the parent. `FW`,
/// `FH`: the layout's full width.
#[inline(always)]
fn forward_body<
    const W: usize,
    const H: usize,
    const K: usize,
    const KD: usize,
    const MP: usize,
    const HMP: usize,
    const FW: usize,
    const FH: usize,
>(
    o: Forward<'_, FW, FH>,
    prev: Option<&Scratch<MP, HMP>>,
    s: &mut Scratch<W, H>,
) {
    let Forward {
        model,
        i,
        qd,
        qdd,
        xf,
        inertia,
        base,
        rot: (sn, c),
        v: vs,
        a: accs,
        f: f_out,
        full,
        own,
    } = o;
    let b = &model.bodies[i];
    let Scratch { v, a, hv, f } = s;
    let (v_done, v_rest) = vs.split_at_mut(i);
    let (a_done, a_rest) = accs.split_at_mut(i);
    match (b.parent, prev) {
        // The chain's case: the parent's own width, zero-padded by the sums.
        (Some(p), Some(ps)) if p + 1 == i => {
            act_inv_motion(xf, &ps.v, v);
            act_inv_motion(xf, &ps.a, a);
        }
        (Some(p), _) => {
            act_inv_motion(xf, &v_done[p], v);
            act_inv_motion(xf, &a_done[p], a);
        }
        (None, _) => {
            // The base: v = 0, w' = 0 (see `base_acceleration`).
            for r in 0..3 {
                v[r].set_constant(0.0);
                v[3 + r].set_constant(0.0);
                a[r].set_constant(0.0);
                a[3 + r].set_constant(base[r]);
            }
        }
    }
    // Rz^T x = (c x0 + s x1, c x1 - s x0, x2), in place.
    let (w01, rest) = v.split_at_mut(1);
    c.rotate_pair::<W, H>(sn, K, &mut w01[0], &mut rest[0]);
    let (u01, rest) = v[3..].split_at_mut(1);
    c.rotate_pair::<W, H>(sn, K, &mut u01[0], &mut rest[0]);
    // + z qd_i (direction KD).
    v[2].re += qd;
    v[2].grad[KD] += 1.0;
    let (w01, rest) = a.split_at_mut(1);
    c.rotate_pair::<W, H>(sn, K, &mut w01[0], &mut rest[0]);
    let (u01, rest) = a[3..].split_at_mut(1);
    c.rotate_pair::<W, H>(sn, K, &mut u01[0], &mut rest[0]);
    a[2].re += qdd;
    // + v x (z qd) = (w x z, u x z) qd, with w x z = (w_y, -w_x, 0).
    let qdk = OneHot2::variable(qd);
    let nqdk = qdk.neg();
    qdk.add_mul_to::<KD, W, H>(&v[1], &mut a[0]);
    nqdk.add_mul_to::<KD, W, H>(&v[0], &mut a[1]);
    qdk.add_mul_to::<KD, W, H>(&v[4], &mut a[3]);
    nqdk.add_mul_to::<KD, W, H>(&v[3], &mut a[4]);
    body_force(inertia, v, a, hv, f);
    // v and a: prefix only (their tails stay zero, see `Chain2Buffers`), and only for a child
    // other than i + 1; f: zero-padded.
    if full {
        for r in 0..6 {
            v[r].copy_into_prefix(&mut v_rest[0][r]);
            a[r].copy_into_prefix(&mut a_rest[0][r]);
        }
    }
    if !own {
        for r in 0..6 {
            f[r].widen_into(&mut f_out[r]);
        }
    }
}

/// Body `i`'s inputs in the backward pass.
struct Backward<'a> {
    model: &'a Model,
    i: usize,
    qd: f64,
    qdd: f64,
    xf: &'a Placement,
    rot: (OneHot2, OneHot2),
    /// Body `i`'s `d2 motor_i / dqd_i^2`, written.
    motor_curvature: &'a mut f64,
}

/// Backward pass of body `i` (full width `FW`, `q_i` along `k = 2 i - dropped`, or none,
/// `qd_i` along `k + 1`): `f_p += X Rz f_i` with
/// `X f = (R n + [p]x R l, R l)`. One build for every body (the directions are run-time
/// values): six builds of this code ran slower. Then `tau_i = z . n_i + motor` into `f_i[2]`.
#[inline(always)]
fn backward_body<const FW: usize, const FH: usize>(
    o: Backward<'_>,
    dropped: usize,
    overwrite_parent: bool,
    f: &mut [Sv<FW, FH>],
) {
    let Backward {
        model,
        i,
        qd,
        qdd,
        xf,
        rot: (s, c),
        motor_curvature,
    } = o;
    let kd = 2 * i + 1 - dropped;
    let k = if kd > 0 { kd - 1 } else { NONE };
    let b = &model.bodies[i];
    let (f_done, f_rest) = f.split_at_mut(i);
    let fi = &mut f_rest[0];
    if let Some(p) = b.parent {
        // Rz x = (c x0 - s x1, s x0 + c x1, x2), in place (f_i is not read again).
        let (n0, rest) = fi.split_at_mut(1);
        c.rotate_pair::<FW, FH>(s.neg(), k, &mut n0[0], &mut rest[0]);
        let (l0, rest) = fi[3..].split_at_mut(1);
        c.rotate_pair::<FW, FH>(s.neg(), k, &mut l0[0], &mut rest[0]);
        let fp = &mut f_done[p];
        // n_p += R n + [p]x R l, l_p += R l, each row in one sweep.
        let nl = [&fi[0], &fi[1], &fi[2], &fi[3], &fi[4], &fi[5]];
        let zero = [[0.0; 3]; 3];
        // Over a parent's own force left in its scratch ([`Forward::own`]), added next.
        if overwrite_parent {
            for r in 0..3 {
                set_lin::<false, FW, FH, FW, FH>(&mut fp[r], row2(&xf.r, &xf.px_r, r), nl);
                set_lin::<false, FW, FH, FW, FH>(&mut fp[3 + r], row2(&zero, &xf.r, r), nl);
            }
        } else {
            for r in 0..3 {
                set_lin::<true, FW, FH, FW, FH>(&mut fp[r], row2(&xf.r, &xf.px_r, r), nl);
                set_lin::<true, FW, FH, FW, FH>(&mut fp[3 + r], row2(&zero, &xf.r, r), nl);
            }
        }
    }
    // The motor terms depend on qd_i alone: value, slope and curvature by a hyper-dual
    // evaluation of the generic law, value and slope entered along direction kd; the curvature
    // is kept apart (see `LayoutBuffers`).
    let x = Dual::new(Dual::variable(qd, 0), [Dual::constant(1.0)]);
    let m: Dual<Dual<f64, 1>, 1> = motor_torque(model, &b.actuator, x, qdd);
    let tau = &mut fi[2];
    tau.re += m.re.re;
    tau.grad[kd] += m.re.eps[0];
    *motor_curvature = m.eps[0].eps[0];
}
