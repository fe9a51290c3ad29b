//! Pinocchio's ladder as free functions on `(model, data, q, v, a)`: [`rnea`](super::rnea)
//! (on any scalar, `Data<S>`), then its exact first and second derivatives by the dual-number
//! passes of a [`Workspace`] (its data for the derivatives; the second-order tensors are
//! allocated by the first call that asks for them).

use crate::derivatives::{Linearization, SecondOrder};
use crate::error::DynamicsError;
use crate::model::Model;
use crate::workspace::Workspace;

/// Pinocchio's `computeRNEADerivatives`: `d tau / dq` (`c`), `d tau / dv` (`b`) and
/// `d tau / da = M` (`a`) at `(q, v, a)`, with `tau` itself; see [`Workspace::linearize`].
///
/// ```
/// use dynamics::{DhLink, DhModelBuilder, Workspace, algorithm};
/// let m = DhModelBuilder::standard()
///     .gravity([0.0, -9.81, 0.0])
///     .link(DhLink::revolute(1.0, 0.0, 0.0).inertial(1.0, [0.0; 3], [[0.0; 3]; 3]))
///     .build()
///     .unwrap();
/// let mut ws = Workspace::new(&m);
/// let d = algorithm::rnea_derivatives(&m, &mut ws, &[0.3], &[0.0], &[0.0]).unwrap();
/// assert!(0.3f64.sin().mul_add(9.81, d.c[(0, 0)]).abs() < 1e-12);
/// ```
pub fn rnea_derivatives<'w>(
    model: &Model,
    data: &'w mut Workspace,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) -> Result<&'w Linearization, DynamicsError> {
    data.linearize(model, q, v, a)
}

/// Pinocchio's `ComputeRNEASecondOrderDerivatives`: `d2 tau / dq2`, `d2 tau / dq dv`,
/// `d2 tau / dv2` and `dM / dq` at `(q, v, a)`; see [`Workspace::second_order`].
pub fn rnea_second_order_derivatives<'w>(
    model: &Model,
    data: &'w mut Workspace,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) -> Result<&'w SecondOrder, DynamicsError> {
    data.second_order(model, q, v, a)
}
