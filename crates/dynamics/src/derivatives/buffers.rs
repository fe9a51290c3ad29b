//! Preallocated dual-number workspaces and result buffers.

use super::chain_pass::ChainBuffers;
use super::chain_pass2::Chain2Buffers;
use super::seed::{HYPER_WIDTH, Hyper, Tangent};
use super::types::{CostateHessian, Linearization, SecondOrder, StateSpace};
use crate::data::Data;
use dual::Dual;

/// Everything the derivative passes need, allocated once per model size.
#[derive(Clone, Debug)]
pub(crate) struct DerivativeBuffers {
    pub(crate) tangent: Data<Tangent>,
    pub(crate) chain: ChainBuffers,
    /// The second-order chain pass ([`super::chain_pass2`]).
    pub(crate) chain2: Chain2Buffers,
    pub(crate) hyper: Data<Hyper>,
    /// `Dual<f64, 6>` CRBA for `dM/dq` (6 directions per chunk: `q` only).
    pub(crate) q_tangent: Data<Dual<f64, HYPER_WIDTH>>,
    pub(crate) q_in: Vec<Dual<f64, HYPER_WIDTH>>,
    pub(crate) t_in: [Vec<Tangent>; 3],
    pub(crate) h_in: [Vec<Hyper>; 3],
    pub(crate) hess: Vec<f64>,
    pub(crate) lin: Linearization,
    pub(crate) ss: StateSpace,
    /// Row-major `n x 3n` right-hand sides / solutions `[-C | -B | I]` of the state-space solve.
    pub(crate) ss_rhs: Vec<f64>,
    pub(crate) so: SecondOrder,
    pub(crate) ch: CostateHessian,
}

impl DerivativeBuffers {
    pub(crate) fn new(n: usize) -> Self {
        let t = vec![Tangent::constant(0.0); n];
        let h = vec![Hyper::constant(Dual::constant(0.0)); n];
        DerivativeBuffers {
            tangent: Data::with_dof(n),
            chain: ChainBuffers::new(n),
            chain2: Chain2Buffers::new(n),
            hyper: Data::with_dof(n),
            q_tangent: Data::with_dof(n),
            q_in: vec![Dual::constant(0.0); n],
            t_in: [t.clone(), t.clone(), t],
            h_in: [h.clone(), h.clone(), h],
            hess: vec![0.0; 9 * n * n],
            lin: Linearization::zeros(n),
            ss: StateSpace::zeros(n),
            ss_rhs: vec![0.0; 3 * n * n],
            so: SecondOrder::zeros(n),
            ch: CostateHessian::zeros(n),
        }
    }
}
