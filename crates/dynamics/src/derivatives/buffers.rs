//! Preallocated dual-number workspaces and result buffers.

use super::chain_pass::ChainBuffers;
use super::chain_pass2::Chain2Buffers;
use super::seed::{HYPER_WIDTH, Hyper, Tangent};
use super::tree_pass2::{SecondWriter, TreeBuffers};
use super::types::{CostateHessian, Linearization, SecondOrder, StateSpace};
use crate::data::Data;
use crate::model::Model;
use dual::Dual;

/// Everything the derivative passes need, allocated once per model size.
#[derive(Clone, Debug)]
pub(crate) struct DerivativeBuffers {
    pub(crate) tangent: Data<Tangent>,
    pub(crate) chain: ChainBuffers,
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
    /// The second-order state, allocated by the first call that needs it (`4 n^3` doubles of
    /// tensors and the passes' buffers).
    pub(crate) second: Option<Box<SecondBuffers>>,
    pub(crate) ch: CostateHessian,
}

impl DerivativeBuffers {
    pub(crate) fn new(n: usize) -> Self {
        let t = vec![Tangent::constant(0.0); n];
        let h = vec![Hyper::constant(Dual::constant(0.0)); n];
        DerivativeBuffers {
            tangent: Data::with_dof(n),
            chain: ChainBuffers::new(n),
            hyper: Data::with_dof(n),
            q_tangent: Data::with_dof(n),
            q_in: vec![Dual::constant(0.0); n],
            t_in: [t.clone(), t.clone(), t],
            h_in: [h.clone(), h.clone(), h],
            hess: vec![0.0; 9 * n * n],
            lin: Linearization::zeros(n),
            ss: StateSpace::zeros(n),
            ss_rhs: vec![0.0; 3 * n * n],
            second: None,
            ch: CostateHessian::zeros(n),
        }
    }
}

/// The second-order passes' buffers and their result.
#[derive(Clone, Debug)]
pub(crate) struct SecondBuffers {
    /// The second-order chain pass ([`super::chain_pass2`]).
    pub(crate) chain2: Chain2Buffers,
    /// The second-order tree passes ([`super::tree_pass2`]).
    pub(crate) tree: TreeBuffers,
    pub(crate) so: SecondOrder,
    /// Which kernel wrote `so` last (the tree passes leave the entries outside their plan's
    /// pattern as they are).
    pub(crate) writer: SecondWriter,
}

impl DerivativeBuffers {
    /// The second-order state, allocated on first use. Both passes' buffers are sized for
    /// `n`: a workspace may be handed another model of the same dof whose kernel differs.
    pub(crate) fn second(&mut self, model: &Model) -> &mut SecondBuffers {
        self.second.get_or_insert_with(|| {
            let n = model.dof();
            Box::new(SecondBuffers {
                chain2: Chain2Buffers::new(n),
                tree: TreeBuffers::new(n),
                so: SecondOrder::zeros(n),
                writer: None,
            })
        })
    }
}
