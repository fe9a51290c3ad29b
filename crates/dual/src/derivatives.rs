//! Convenience drivers: seed dual inputs, evaluate a closure once, read off the derivatives.
//!
//! All are allocation-free (fixed-size arrays) and cost one evaluation of `f` on dual numbers.
//! First order uses `Dual<f64, N>`; second order nests `Dual<Dual<f64, N>, N>` (hyper-dual):
//! with inputs `x_i = (x_i + ε_i) + (ε'_i)`, the result's `eps[j].eps[i]` is `∂²f/∂x_j∂x_i`.

use crate::Dual;

/// The `N` seeded inputs `Dual::variable(x[i], i)`.
///
/// ```
/// let [x, y] = dual::variables([1.0, 2.0]);
/// let f = x * y;
/// assert_eq!(f.eps, [2.0, 1.0]);
/// ```
#[inline]
pub fn variables<const N: usize>(x: [f64; N]) -> [Dual<f64, N>; N] {
    core::array::from_fn(|i| Dual::variable(x[i], i))
}

/// The `N` doubly seeded (hyper-dual) inputs for second derivatives: the inner and the outer
/// dual parts both seed direction `i`.
#[inline]
pub fn hyper_variables<const N: usize>(x: [f64; N]) -> [Dual<Dual<f64, N>, N>; N] {
    core::array::from_fn(|i| {
        let mut eps = [Dual::constant(0.0); N];
        eps[i] = Dual::constant(1.0);
        Dual::new(Dual::variable(x[i], i), eps)
    })
}

/// Value and derivative `(f(x), f'(x))` of a scalar function.
///
/// ```
/// use num_traits::Float;
/// let (v, d) = dual::derivative(|x| x.sin() * x, 2.0);
/// assert!((v - 2.0f64.sin() * 2.0).abs() < 1e-15);
/// assert!((d - (2.0f64.cos() * 2.0 + 2.0f64.sin())).abs() < 1e-15);
/// ```
#[inline]
pub fn derivative(f: impl Fn(Dual<f64, 1>) -> Dual<f64, 1>, x: f64) -> (f64, f64) {
    let y = f(Dual::variable(x, 0));
    (y.re, y.eps[0])
}

/// Value, first and second derivative `(f(x), f'(x), f''(x))` of a scalar function (nesting).
///
/// ```
/// use num_traits::Float;
/// let (v, d, dd) = dual::second_derivative(|x| x.exp() * x * x, 1.0);
/// let e = 1.0f64.exp();
/// assert!((v - e).abs() < 1e-15 && (d - 3.0 * e).abs() < 1e-14 && (dd - 7.0 * e).abs() < 1e-14);
/// ```
#[inline]
pub fn second_derivative(
    f: impl Fn(Dual<Dual<f64, 1>, 1>) -> Dual<Dual<f64, 1>, 1>,
    x: f64,
) -> (f64, f64, f64) {
    let [xd] = hyper_variables([x]);
    let y = f(xd);
    (y.re.re, y.re.eps[0], y.eps[0].eps[0])
}

/// Value and gradient `(f(x), ∇f(x))` of `f: Rᴺ → R`.
///
/// ```
/// use num_traits::Float;
/// // f(x, y) = x² y + sin(y)
/// let (v, g) = dual::gradient(|[x, y]| x * x * y + y.sin(), [3.0, 0.5]);
/// assert_eq!(v, 9.0 * 0.5 + 0.5f64.sin());
/// assert_eq!(g[0], 2.0 * 3.0 * 0.5);
/// assert_eq!(g[1], 9.0 + 0.5f64.cos());
/// ```
#[inline]
pub fn gradient<const N: usize>(
    f: impl Fn([Dual<f64, N>; N]) -> Dual<f64, N>,
    x: [f64; N],
) -> (f64, [f64; N]) {
    let y = f(variables(x));
    (y.re, y.eps)
}

/// Value and Jacobian `(f(x), J)` of `f: Rᴺ → Rᴹ`, with `J[i][j] = ∂f_i/∂x_j` (row = output).
///
/// ```
/// use num_traits::Float;
/// // polar to Cartesian
/// let (v, j) = dual::jacobian(|[r, t]| [r * t.cos(), r * t.sin()], [2.0, 0.3]);
/// assert_eq!(v, [2.0 * 0.3f64.cos(), 2.0 * 0.3f64.sin()]);
/// assert_eq!(j[0], [0.3f64.cos(), -2.0 * 0.3f64.sin()]);
/// assert_eq!(j[1], [0.3f64.sin(), 2.0 * 0.3f64.cos()]);
/// ```
#[inline]
pub fn jacobian<const N: usize, const M: usize>(
    f: impl Fn([Dual<f64, N>; N]) -> [Dual<f64, N>; M],
    x: [f64; N],
) -> ([f64; M], [[f64; N]; M]) {
    let y = f(variables(x));
    (y.map(|d| d.re), y.map(|d| d.eps))
}

/// Value, gradient and Hessian `(f(x), ∇f(x), ∇²f(x))` of `f: Rᴺ → R`, by one evaluation on
/// hyper-dual numbers `Dual<Dual<f64, N>, N>`; `H[i][j] = ∂²f/∂x_i∂x_j`.
///
/// The Hessian comes from `eps[i].eps[j]`; it is symmetric up to rounding (both triangles are
/// computed, not mirrored, so the symmetry is a check of the arithmetic).
///
/// ```
/// use num_traits::Float;
/// // f(x, y) = x³ y + exp(y)
/// let (v, g, h) = dual::hessian(|[x, y]| x.powi(3) * y + y.exp(), [2.0, 0.0]);
/// assert_eq!(v, 1.0);
/// assert_eq!(g, [0.0, 9.0]);
/// assert_eq!(h, [[0.0, 12.0], [12.0, 1.0]]);
/// ```
#[inline]
pub fn hessian<const N: usize>(
    f: impl Fn([Dual<Dual<f64, N>, N>; N]) -> Dual<Dual<f64, N>, N>,
    x: [f64; N],
) -> (f64, [f64; N], [[f64; N]; N]) {
    let y = f(hyper_variables(x));
    (y.re.re, y.re.eps, y.eps.map(|e| e.eps))
}
