//! Dual (first order) and hyper-dual (second order) derivatives of a family of composite functions
//! that together use every listed elementary function, against
//! - hand-written analytic first and second derivatives (tight: ~1e-13 relative),
//! - central finite differences of the `f64` function (gradient) and of the dual gradient
//!   (Hessian), with a tolerance from the step's truncation and rounding errors,
//! - Hessian symmetry.
//!
//! Each unary case is `F(x, y) = g(u)`, `u = c + s·w(x, y)`, `w = x y + x/2`, so the analytic
//! derivatives come from a hand-written table `(g, g', g'')` and the chain rule
//! `∇F = g'(u) s ∇w`, `∇²F = g''(u) s² ∇w ∇wᵀ + g'(u) s ∇²w`. Binary cases `h(a, b)` with
//! `a = ca + sa x`, `b = cb + sb y` have their own partials.

use dual::{Dual, Scalar, gradient, hessian};
use num_traits::Float;
use proptest::prelude::*;
use std::f64::consts::{LN_2, LN_10, PI};

type G = (f64, [f64; 2], [[f64; 2]; 2]);

/// Unary cases: (name, c, s). `u = c + s (x y + x/2)`, `x, y ∈ [-1, 1]` so `x y + x/2 ∈ [-1.5, 1.5]`.
const UNARY: &[(&str, f64, f64)] = &[
    ("sin", 0.0, 2.0),
    ("cos", 0.0, 2.0),
    ("tan", 0.0, 0.8),
    ("sin_cos", 0.0, 2.0),
    ("asin", 0.0, 0.6),
    ("acos", 0.0, 0.6),
    ("atan", 0.0, 2.0),
    ("sinh", 0.0, 1.5),
    ("cosh", 0.0, 1.5),
    ("tanh", 0.0, 1.5),
    ("asinh", 0.0, 2.0),
    ("acosh", 3.0, 1.0),
    ("atanh", 0.0, 0.6),
    ("exp", 0.0, 1.5),
    ("exp2", 0.0, 1.5),
    ("exp_m1", 0.0, 1.5),
    ("ln", 2.0, 1.0),
    ("log2", 2.0, 1.0),
    ("log10", 2.0, 1.0),
    ("ln_1p", 0.0, 0.5),
    ("sqrt", 2.0, 1.0),
    ("cbrt_pos", 2.0, 1.0),
    ("cbrt_neg", -2.0, 1.0),
    ("powi3", 0.0, 1.0),
    ("powi_m2", 2.5, 1.0),
    ("powf_2.5", 2.0, 1.0),
    ("powf_m1.3", 2.0, 1.0),
    ("powf_int_neg_base", -2.0, 1.0),
    ("recip", 2.0, 1.0),
    ("abs", 0.0, 1.0),
    ("fract", 0.0, 2.0),
    ("floor", 0.0, 2.0),
    ("ceil", 0.0, 2.0),
    ("round", 0.0, 2.0),
    ("trunc", 0.0, 2.0),
    ("signum", 0.0, 1.0),
    ("to_degrees", 0.0, 1.0),
    ("to_radians", 0.0, 1.0),
    ("copysign", 0.0, 1.0),
];

/// `g(u)` for unary case `k`, generic so that f64, `Dual<f64, 2>` and `Dual<Dual<f64, 2>, 2>` run
/// the same code.
fn g<S: Scalar>(k: usize, u: S) -> S {
    let c = S::from_real;
    match UNARY[k].0 {
        "sin" => u.sin(),
        "cos" => u.cos(),
        "tan" => u.tan(),
        "sin_cos" => {
            let (s, co) = u.sin_cos();
            c(2.0) * s + co
        }
        "asin" => u.asin(),
        "acos" => u.acos(),
        "atan" => u.atan(),
        "sinh" => u.sinh(),
        "cosh" => u.cosh(),
        "tanh" => u.tanh(),
        "asinh" => u.asinh(),
        "acosh" => u.acosh(),
        "atanh" => u.atanh(),
        "exp" => u.exp(),
        "exp2" => u.exp2(),
        "exp_m1" => u.exp_m1(),
        "ln" => u.ln(),
        "log2" => u.log2(),
        "log10" => u.log10(),
        "ln_1p" => u.ln_1p(),
        "sqrt" => u.sqrt(),
        "cbrt_pos" | "cbrt_neg" => u.cbrt(),
        "powi3" => u.powi(3),
        "powi_m2" => u.powi(-2),
        "powf_2.5" => u.powf(c(2.5)),
        "powf_m1.3" => u.powf(c(-1.3)),
        "powf_int_neg_base" => u.powf(c(3.0)),
        "recip" => u.recip(),
        "abs" => u.abs(),
        "fract" => u.fract(),
        "floor" => u.floor() * u,
        "ceil" => u.ceil() * u,
        "round" => u.round() * u,
        "trunc" => u.trunc() * u,
        "signum" => u.signum() * u * u,
        "to_degrees" => u.to_degrees() * u,
        "to_radians" => u.to_radians() * u,
        "copysign" => (u * u + c(1.0)).copysign(u),
        other => unreachable!("{other}"),
    }
}

/// Hand-written `(g, g', g'')` in f64.
fn g_table(k: usize, u: f64) -> (f64, f64, f64) {
    let q = 1.0 - u * u;
    match UNARY[k].0 {
        "sin" => (u.sin(), u.cos(), -u.sin()),
        "cos" => (u.cos(), -u.sin(), -u.cos()),
        "tan" => {
            let t = u.tan();
            let sec2 = 1.0 / (u.cos() * u.cos());
            (t, sec2, 2.0 * t * sec2)
        }
        "sin_cos" => (
            2.0 * u.sin() + u.cos(),
            2.0 * u.cos() - u.sin(),
            -2.0 * u.sin() - u.cos(),
        ),
        "asin" => (u.asin(), 1.0 / q.sqrt(), u / (q * q.sqrt())),
        "acos" => (u.acos(), -1.0 / q.sqrt(), -u / (q * q.sqrt())),
        "atan" => (
            u.atan(),
            1.0 / (1.0 + u * u),
            -2.0 * u / (1.0 + u * u).powi(2),
        ),
        "sinh" => (u.sinh(), u.cosh(), u.sinh()),
        "cosh" => (u.cosh(), u.sinh(), u.cosh()),
        "tanh" => {
            let ch = u.cosh();
            (u.tanh(), 1.0 / (ch * ch), -2.0 * u.sinh() / (ch * ch * ch))
        }
        "asinh" => {
            let p = 1.0 + u * u;
            (u.asinh(), 1.0 / p.sqrt(), -u / (p * p.sqrt()))
        }
        "acosh" => {
            let p = u * u - 1.0;
            (u.acosh(), 1.0 / p.sqrt(), -u / (p * p.sqrt()))
        }
        "atanh" => (u.atanh(), 1.0 / q, 2.0 * u / (q * q)),
        "exp" => (u.exp(), u.exp(), u.exp()),
        "exp2" => (u.exp2(), u.exp2() * LN_2, u.exp2() * LN_2 * LN_2),
        "exp_m1" => (u.exp_m1(), u.exp(), u.exp()),
        "ln" => (u.ln(), 1.0 / u, -1.0 / (u * u)),
        "log2" => (u.log2(), 1.0 / (u * LN_2), -1.0 / (u * u * LN_2)),
        "log10" => (u.log10(), 1.0 / (u * LN_10), -1.0 / (u * u * LN_10)),
        "ln_1p" => (u.ln_1p(), 1.0 / (1.0 + u), -1.0 / ((1.0 + u) * (1.0 + u))),
        "sqrt" => (u.sqrt(), 0.5 / u.sqrt(), -0.25 / (u * u.sqrt())),
        "cbrt_pos" | "cbrt_neg" => {
            let r = u.cbrt();
            (r, 1.0 / (3.0 * r * r), -2.0 / (9.0 * r.powi(5)))
        }
        "powi3" => (u * u * u, 3.0 * u * u, 6.0 * u),
        "powi_m2" => (1.0 / (u * u), -2.0 / (u * u * u), 6.0 / (u * u * u * u)),
        "powf_2.5" => (u.powf(2.5), 2.5 * u.powf(1.5), 3.75 * u.sqrt()),
        "powf_m1.3" => (u.powf(-1.3), -1.3 * u.powf(-2.3), 2.99 * u.powf(-3.3)),
        "powf_int_neg_base" => (u * u * u, 3.0 * u * u, 6.0 * u),
        "recip" => (1.0 / u, -1.0 / (u * u), 2.0 / (u * u * u)),
        "abs" => (u.abs(), u.signum(), 0.0),
        "fract" => (u.fract(), 1.0, 0.0),
        "floor" => (u.floor() * u, u.floor(), 0.0),
        "ceil" => (u.ceil() * u, u.ceil(), 0.0),
        "round" => (u.round() * u, u.round(), 0.0),
        "trunc" => (u.trunc() * u, u.trunc(), 0.0),
        "signum" => (u.signum() * u * u, 2.0 * u.signum() * u, 2.0 * u.signum()),
        "to_degrees" => (u * u * 180.0 / PI, 2.0 * u * 180.0 / PI, 360.0 / PI),
        "to_radians" => (u * u * PI / 180.0, 2.0 * u * PI / 180.0, PI / 90.0),
        "copysign" => {
            let s = u.signum();
            (s * (u * u + 1.0), s * 2.0 * u, s * 2.0)
        }
        other => unreachable!("{other}"),
    }
}

/// Distance from the nearest point where case `k` is not smooth (kinks, jumps); FD across it
/// would be meaningless.
fn kink_distance(k: usize, u: f64) -> f64 {
    let to_int = (u - u.round()).abs();
    match UNARY[k].0 {
        "abs" | "signum" | "copysign" => u.abs(),
        "fract" | "floor" | "ceil" | "trunc" => to_int,
        "round" => (u - u.floor() - 0.5).abs(),
        _ => f64::INFINITY,
    }
}

fn w<S: Scalar>(x: S, y: S) -> S {
    x * y + x / S::from_real(2.0)
}

fn unary_f<S: Scalar>(k: usize, x: S, y: S) -> S {
    let (c, s) = (UNARY[k].1, UNARY[k].2);
    g(k, S::from_real(c) + S::from_real(s) * w(x, y))
}

fn unary_analytic(k: usize, x: f64, y: f64) -> G {
    let (c, s) = (UNARY[k].1, UNARY[k].2);
    let u = c + s * w(x, y);
    let (v, d1, d2) = g_table(k, u);
    let gw = [y + 0.5, x];
    let hw = [[0.0, 1.0], [1.0, 0.0]];
    let grad = [d1 * s * gw[0], d1 * s * gw[1]];
    let mut h = [[0.0; 2]; 2];
    for i in 0..2 {
        for j in 0..2 {
            h[i][j] = d2 * s * s * gw[i] * gw[j] + d1 * s * hw[i][j];
        }
    }
    (v, grad, h)
}

/// Binary cases: (name, ca, sa, cb, sb), `a = ca + sa x`, `b = cb + sb y`.
const BINARY: &[(&str, f64, f64, f64, f64)] = &[
    ("atan2", 0.0, 1.0, 1.5, 1.0),
    ("powf_dual", 1.5, 1.0, 0.0, 1.5),
    ("hypot", 0.0, 1.0, 1.2, 1.0),
    ("log_base", 1.5, 1.0, 3.0, 1.0),
    ("mul_add", 0.0, 1.0, 0.0, 1.0),
    ("max_min", 0.0, 1.0, 0.0, 1.0),
    ("rem", 3.0, 2.0, 1.2, 0.5),
    ("div_mix", 0.0, 1.0, 2.0, 0.5),
    ("composite", 0.0, 1.0, 0.0, 1.0),
];

fn h<S: Scalar>(k: usize, a: S, b: S) -> S {
    let c = S::from_real;
    match BINARY[k].0 {
        "atan2" => a.atan2(b),
        "powf_dual" => a.powf(b),
        "hypot" => a.hypot(b),
        "log_base" => a.log(b),
        "mul_add" => a.mul_add(b, a * a),
        "max_min" => a.max(b) * a.min(b) + a.max(b),
        "rem" => a % b,
        // scalars on both sides of the operators, assign forms
        "div_mix" => {
            let mut r = (a - c(3.0)) / (b * b + c(1.0));
            r += a;
            r *= b;
            r -= a / b;
            r /= c(1.0) + b;
            r
        }
        // exp(sin a) ln(2 + b²) + sqrt(1 + a² b²) / (1 + cosh b)
        "composite" => {
            (a.sin().exp() * (c(2.0) + b * b).ln())
                + (c(1.0) + a * a * b * b).sqrt() / (c(1.0) + b.cosh())
        }
        other => unreachable!("{other}"),
    }
}

/// Hand-written value, partials (h_a, h_b) and second partials (h_aa, h_ab, h_bb) in a, b.
fn h_table(k: usize, a: f64, b: f64) -> (f64, [f64; 2], [f64; 3]) {
    match BINARY[k].0 {
        "atan2" => {
            let r2 = a * a + b * b;
            let r4 = r2 * r2;
            (
                a.atan2(b),
                [b / r2, -a / r2],
                [-2.0 * a * b / r4, (a * a - b * b) / r4, 2.0 * a * b / r4],
            )
        }
        "powf_dual" => {
            let (p, l) = (a.powf(b), a.ln());
            (
                p,
                [b * a.powf(b - 1.0), p * l],
                [
                    b * (b - 1.0) * a.powf(b - 2.0),
                    a.powf(b - 1.0) * (1.0 + b * l),
                    p * l * l,
                ],
            )
        }
        "hypot" => {
            let r = a.hypot(b);
            let r3 = r * r * r;
            (r, [a / r, b / r], [b * b / r3, -a * b / r3, a * a / r3])
        }
        "log_base" => {
            let (la, lb) = (a.ln(), b.ln());
            (
                la / lb,
                [1.0 / (a * lb), -la / (b * lb * lb)],
                [
                    -1.0 / (a * a * lb),
                    -1.0 / (a * b * lb * lb),
                    la * (lb + 2.0) / (b * b * lb * lb * lb),
                ],
            )
        }
        "mul_add" => (a * b + a * a, [b + 2.0 * a, a], [2.0, 1.0, 0.0]),
        "max_min" => {
            let ia = if a > b { 1.0 } else { 0.0 };
            (a * b + a.max(b), [b + ia, a + 1.0 - ia], [0.0, 1.0, 0.0])
        }
        "rem" => {
            let q = (a / b).trunc();
            (a % b, [1.0, -q], [0.0, 0.0, 0.0])
        }
        "div_mix" => {
            // r = ((a-3)/(b²+1) + a) b - a/b, all over (1+b)
            let d = b * b + 1.0;
            let n = ((a - 3.0) / d + a) * b - a / b;
            let n_a = (1.0 / d + 1.0) * b - 1.0 / b;
            let n_b = (a - 3.0) * (1.0 - b * b) / (d * d) + a + a / (b * b);
            let n_aa = 0.0;
            let n_ab = (1.0 - b * b) / (d * d) + 1.0 + 1.0 / (b * b);
            // d/db [(1 - b²)/(1 + b²)²] = (-2b(1+b²) - 4b(1 - b²))/(1+b²)³ = (2b³ - 6b)/(1+b²)³
            let n_bb =
                (a - 3.0) * (2.0 * b * b * b - 6.0 * b) / (d * d * d) - 2.0 * a / (b * b * b);
            let m = 1.0 + b;
            (
                n / m,
                [n_a / m, n_b / m - n / (m * m)],
                [
                    n_aa / m,
                    n_ab / m - n_a / (m * m),
                    n_bb / m - 2.0 * n_b / (m * m) + 2.0 * n / (m * m * m),
                ],
            )
        }
        "composite" => {
            // F = A B + C / D
            let aa = a.sin().exp();
            let (aa1, aa2) = (aa * a.cos(), aa * (a.cos() * a.cos() - a.sin()));
            let p = 2.0 + b * b;
            let (bb, bb1, bb2) = (p.ln(), 2.0 * b / p, (4.0 - 2.0 * b * b) / (p * p));
            let cc = (1.0 + a * a * b * b).sqrt();
            let c_a = a * b * b / cc;
            let c_b = a * a * b / cc;
            let c3 = cc * cc * cc;
            let c_aa = b * b / c3;
            let c_bb = a * a / c3;
            let c_ab = a * b * (2.0 + a * a * b * b) / c3;
            let (dd, dd1, dd2) = (1.0 + b.cosh(), b.sinh(), b.cosh());
            let v = aa * bb + cc / dd;
            let fa = aa1 * bb + c_a / dd;
            let fb = aa * bb1 + c_b / dd - cc * dd1 / (dd * dd);
            let faa = aa2 * bb + c_aa / dd;
            let fab = aa1 * bb1 + c_ab / dd - c_a * dd1 / (dd * dd);
            let fbb = aa * bb2 + c_bb / dd - 2.0 * c_b * dd1 / (dd * dd)
                + cc * (2.0 * dd1 * dd1 / (dd * dd * dd) - dd2 / (dd * dd));
            (v, [fa, fb], [faa, fab, fbb])
        }
        other => unreachable!("{other}"),
    }
}

fn binary_ab(k: usize, x: f64, y: f64) -> (f64, f64) {
    let (_, ca, sa, cb, sb) = BINARY[k];
    (ca + sa * x, cb + sb * y)
}

fn binary_f<S: Scalar>(k: usize, x: S, y: S) -> S {
    let (_, ca, sa, cb, sb) = BINARY[k];
    let c = S::from_real;
    h(k, c(ca) + c(sa) * x, c(cb) + c(sb) * y)
}

fn binary_analytic(k: usize, x: f64, y: f64) -> G {
    let (_, _, sa, _, sb) = BINARY[k];
    let (a, b) = binary_ab(k, x, y);
    let (v, [ha, hb], [haa, hab, hbb]) = h_table(k, a, b);
    (
        v,
        [ha * sa, hb * sb],
        [
            [haa * sa * sa, hab * sa * sb],
            [hab * sa * sb, hbb * sb * sb],
        ],
    )
}

fn binary_smooth_distance(k: usize, x: f64, y: f64) -> f64 {
    let (a, b) = binary_ab(k, x, y);
    match BINARY[k].0 {
        "max_min" => (a - b).abs(),
        "rem" => {
            let r = a / b;
            (r - r.round()).abs()
        }
        _ => f64::INFINITY,
    }
}

/// One function of the family, all three evaluation types through the same generic code.
#[derive(Clone, Copy, Debug)]
enum Case {
    Unary(usize),
    Binary(usize),
}

impl Case {
    fn all() -> impl Iterator<Item = Case> {
        (0..UNARY.len())
            .map(Case::Unary)
            .chain((0..BINARY.len()).map(Case::Binary))
    }
    fn name(self) -> &'static str {
        match self {
            Case::Unary(k) => UNARY[k].0,
            Case::Binary(k) => BINARY[k].0,
        }
    }
    fn eval<S: Scalar>(self, [x, y]: [S; 2]) -> S {
        match self {
            Case::Unary(k) => unary_f(k, x, y),
            Case::Binary(k) => binary_f(k, x, y),
        }
    }
    fn analytic(self, [x, y]: [f64; 2]) -> G {
        match self {
            Case::Unary(k) => unary_analytic(k, x, y),
            Case::Binary(k) => binary_analytic(k, x, y),
        }
    }
    /// Whether FD with step `h` stays on one smooth piece.
    fn smooth_at(self, [x, y]: [f64; 2]) -> bool {
        let d = match self {
            Case::Unary(k) => {
                let (c, s) = (UNARY[k].1, UNARY[k].2);
                kink_distance(k, c + s * w(x, y))
            }
            Case::Binary(k) => binary_smooth_distance(k, x, y),
        };
        d > 1e-3
    }
}

/// Errors of one case at one point: (vs analytic, relative: value, gradient, Hessian),
/// (vs FD, absolute over scale: gradient, Hessian), Hessian asymmetry (relative).
#[derive(Debug, Default, Clone, Copy)]
struct Errors {
    an_val: f64,
    an_grad: f64,
    an_hess: f64,
    fd_grad: f64,
    fd_hess: f64,
    asym: f64,
}

impl Errors {
    fn max(self, o: Errors) -> Errors {
        Errors {
            an_val: self.an_val.max(o.an_val),
            an_grad: self.an_grad.max(o.an_grad),
            an_hess: self.an_hess.max(o.an_hess),
            fd_grad: self.fd_grad.max(o.fd_grad),
            fd_hess: self.fd_hess.max(o.fd_hess),
            asym: self.asym.max(o.asym),
        }
    }
}

/// Relative error with a floor of 1 on the scale.
fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / (1.0 + b.abs())
}

const STEP: f64 = 1e-5;

fn errors(case: Case, p: [f64; 2]) -> Errors {
    let (v0, g0, h0) = case.analytic(p);
    // first order: Dual<f64, 2> via `gradient`
    let (v1, g1) = gradient(|z| case.eval(z), p);
    // second order: Dual<Dual<f64, 2>, 2> via `hessian`
    let (v2, g2, h2) = hessian(|z| case.eval(z), p);
    let f64v = case.eval::<f64>(p);
    let mut e = Errors {
        an_val: rel(v1, v0).max(rel(v2, v0)).max(rel(f64v, v0)),
        ..Errors::default()
    };
    // scale for the FD tolerance: truncation h² |f'''| / 6 and rounding eps |f| / h
    let scale = 1.0 + v0.abs() + g0.iter().map(|g| g.abs()).fold(0.0, f64::max);
    for i in 0..2 {
        e.an_grad = e.an_grad.max(rel(g1[i], g0[i])).max(rel(g2[i], g0[i]));
        let (mut pp, mut pm) = (p, p);
        pp[i] += STEP;
        pm[i] -= STEP;
        let fd = (case.eval::<f64>(pp) - case.eval::<f64>(pm)) / (2.0 * STEP);
        e.fd_grad = e.fd_grad.max((g1[i] - fd).abs() / scale);
        let (_, gp) = gradient(|z| case.eval(z), pp);
        let (_, gm) = gradient(|z| case.eval(z), pm);
        for j in 0..2 {
            e.an_hess = e.an_hess.max(rel(h2[i][j], h0[i][j]));
            let fd2 = (gp[j] - gm[j]) / (2.0 * STEP);
            let hscale = 1.0 + h0[i][j].abs().max(g0[j].abs());
            e.fd_hess = e.fd_hess.max((h2[i][j] - fd2).abs() / hscale);
        }
    }
    e.asym = rel(h2[0][1], h2[1][0]);
    e
}

fn assert_errors(case: Case, p: [f64; 2], e: Errors) -> Result<(), TestCaseError> {
    let n = case.name();
    prop_assert!(e.an_val <= 1e-14, "{n} at {p:?}: value {e:?}");
    prop_assert!(
        e.an_grad <= 1e-13,
        "{n} at {p:?}: gradient vs analytic {e:?}"
    );
    prop_assert!(
        e.an_hess <= 1e-13,
        "{n} at {p:?}: Hessian vs analytic {e:?}"
    );
    prop_assert!(e.fd_grad <= 1e-6, "{n} at {p:?}: gradient vs FD {e:?}");
    prop_assert!(e.fd_hess <= 1e-6, "{n} at {p:?}: Hessian vs FD {e:?}");
    prop_assert!(e.asym <= 1e-14, "{n} at {p:?}: Hessian asymmetry {e:?}");
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 256,
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn every_function_matches_analytic_and_fd(x in -1.0f64..1.0, y in -1.0f64..1.0) {
        for case in Case::all() {
            if case.smooth_at([x, y]) {
                assert_errors(case, [x, y], errors(case, [x, y]))?;
            }
        }
    }
}

/// Deterministic sweep over a grid of points: asserts the same tolerances and prints the worst
/// errors observed (run with `--nocapture`).
#[test]
fn max_errors_over_grid() {
    let mut worst = Errors::default();
    let mut per_case: Vec<(&str, Errors)> = Vec::new();
    let n = 41;
    for case in Case::all() {
        let mut wc = Errors::default();
        for i in 0..n {
            for j in 0..n {
                let p = [
                    -1.0 + 2.0 * i as f64 / (n - 1) as f64,
                    -1.0 + 2.0 * (j as f64 + 0.37) / n as f64,
                ];
                if !case.smooth_at(p) {
                    continue;
                }
                let e = errors(case, p);
                assert_errors(case, p, e).unwrap();
                wc = wc.max(e);
            }
        }
        per_case.push((case.name(), wc));
        worst = worst.max(wc);
    }
    for (name, e) in &per_case {
        println!(
            "{name:>18}: analytic val {:.1e} grad {:.1e} hess {:.1e} | FD grad {:.1e} hess {:.1e} | asym {:.1e}",
            e.an_val, e.an_grad, e.an_hess, e.fd_grad, e.fd_hess, e.asym
        );
    }
    println!("WORST: {worst:?}");
}

#[test]
fn jacobian_matches_gradients_of_components() {
    let p = [0.3, -0.6];
    let (v, jac) = dual::jacobian(
        |z| {
            [
                Case::Unary(0).eval(z),
                Case::Binary(8).eval(z),
                Case::Unary(16).eval(z),
            ]
        },
        p,
    );
    for (row, case) in [Case::Unary(0), Case::Binary(8), Case::Unary(16)]
        .iter()
        .enumerate()
    {
        let (v0, g0, _) = case.analytic(p);
        assert!(rel(v[row], v0) < 1e-15);
        for j in 0..2 {
            assert!(rel(jac[row][j], g0[j]) < 1e-14);
        }
    }
}

#[test]
fn derivative_and_second_derivative_scalar() {
    for k in 0..UNARY.len() {
        let (c, s) = (UNARY[k].1, UNARY[k].2);
        let u0 = c + s * 0.41;
        if kink_distance(k, u0) < 1e-3 {
            continue;
        }
        let (v, d1, d2) = g_table(k, u0);
        let (a, b) = dual::derivative(|u| g(k, u), u0);
        let (a2, b2, c2) = dual::second_derivative(|u| g(k, u), u0);
        let name = UNARY[k].0;
        assert!(rel(a, v) < 1e-15 && rel(a2, v) < 1e-15, "{name}");
        assert!(
            rel(b, d1) < 1e-14 && rel(b2, d1) < 1e-14,
            "{name}: {b} vs {d1}"
        );
        assert!(rel(c2, d2) < 1e-13, "{name}: {c2} vs {d2}");
    }
}

/// Third level of nesting works too: d³/dx³ of sin at 0.3 is -cos(0.3).
#[test]
fn triple_nesting_third_derivative() {
    type D1 = Dual<f64, 1>;
    type D2 = Dual<D1, 1>;
    type D3 = Dual<D2, 1>;
    let x0 = 0.3f64;
    let inner = D2::new(D1::variable(x0, 0), [D1::constant(1.0)]);
    let x = D3::new(inner, [D2::constant(D1::constant(1.0))]);
    let y = x.sin();
    assert!((y.eps[0].eps[0].eps[0] + x0.cos()).abs() < 1e-15);
    assert!((y.re.re.re - x0.sin()).abs() < 1e-16);
}
