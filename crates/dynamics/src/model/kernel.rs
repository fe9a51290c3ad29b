//! The one dispatch point: which kernels a model's passes run, chosen once by `Model::finish`
//! from the model's structure and read by every entry point.

use super::{JointKind, Model};

/// The kernels of a model (see [`Model::kernel`]). Every kernel computes the same quantities
/// as the generic code on the same recursion (tested equal, to rounding); they differ only in
/// what structure they exploit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kernel {
    /// A serial chain of at most 6 revolute joints whose placements (after the root's) are
    /// signed permutations (every DH arm with twists in multiples of `pi/2`, the PUMA-560; URDF
    /// arms whose turns about the joint axes `Model::finish` moves into the angles, the UR5):
    /// the f64 chain kernels (`algorithm::rnea_chain`, `crba_chain`), the first-order
    /// chain pass (`derivatives::chain_pass`) and the second-order chain pass
    /// (`derivatives::chain_pass2`).
    PermChain6,
    /// Such a chain of 7 or 8 joints: the f64 chain kernels, the first-order chain pass and
    /// the second-order tree passes (`derivatives::tree_pass2`).
    PermChain,
    /// A tree of at most 6 revolute joints, any placements: the generic f64 kernels, the
    /// first- and second-order chain passes.
    Revolute6,
    /// Any other tree of revolute and prismatic joints whose bodies have a centre of mass:
    /// the generic f64 kernels, the first-order chain pass and the second-order tree passes.
    Tree,
    /// A body with a first moment but no mass (no centre of mass): the generic code
    /// everywhere, on nested dual numbers for the derivatives.
    Generic,
}

/// The second-order kernel of a [`Kernel`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum SecondPass {
    Chain,
    Tree,
    Nested,
}

impl Kernel {
    /// The kernel for a model whose other derived fields are set.
    pub(crate) fn choose(model: &Model) -> Kernel {
        if model.central.is_none() {
            return Kernel::Generic;
        }
        let revolute = model.bodies.iter().all(|b| b.kind == JointKind::Revolute);
        let small = model.bodies.len() <= 6;
        match (
            crate::algorithm::detect_rev_z_perm_chain(model),
            small && revolute,
        ) {
            (true, true) => Kernel::PermChain6,
            (true, false) => Kernel::PermChain,
            (false, true) => Kernel::Revolute6,
            (false, false) => Kernel::Tree,
        }
    }

    /// Whether the f64 chain kernels run.
    #[inline(always)]
    pub(crate) fn f64_chain(self) -> bool {
        matches!(self, Kernel::PermChain6 | Kernel::PermChain)
    }

    /// Whether the first-order chain pass runs (else the generic `Dual<f64, 12>` RNEA).
    #[inline(always)]
    pub(crate) fn first_order_chain(self) -> bool {
        self != Kernel::Generic
    }

    /// The second-order kernel.
    #[inline(always)]
    pub(crate) fn second(self) -> SecondPass {
        match self {
            Kernel::PermChain6 | Kernel::Revolute6 => SecondPass::Chain,
            Kernel::PermChain | Kernel::Tree => SecondPass::Tree,
            Kernel::Generic => SecondPass::Nested,
        }
    }
}
