//! [`Data`]: the reusable workspace of one scalar type, preallocated for a model's size, so
//! that no algorithm call allocates.

use crate::model::Model;
use crate::spatial::{Force, Inertia, Motion, Transform};

/// Preallocated buffers for the recursive algorithms over scalar `S`.
///
/// Make one per model size and thread, then reuse it: `Data::<f64>::new(&model)`.
#[derive(Clone, Debug)]
pub struct Data<S> {
    pub(crate) n: usize,
    pub(crate) li_m_i: Vec<Transform<S>>,
    pub(crate) joint: Vec<crate::algorithm::JointXf<S>>,
    /// `liMi(q)` folded for the f64 kernels (unused by other scalars).
    pub(crate) local: Vec<crate::algorithm::LocalXf>,
    /// `[cos, sin]` of each revolute joint's angle, from the f64 tree RNEA's forward pass to
    /// its backward pass.
    pub(crate) cs: Vec<[f64; 2]>,
    /// ABA (f64): articulated inertias `I^A`, `U = I^A S` and `D = S^T U + armature`.
    pub(crate) art: Vec<crate::algorithm::ArtInertia>,
    pub(crate) aba_u: Vec<Force<f64>>,
    pub(crate) aba_d: Vec<f64>,
    pub(crate) o_m_i: Vec<Transform<S>>,
    pub(crate) link_frames: Vec<Transform<S>>,
    pub(crate) tool: Transform<S>,
    pub(crate) v: Vec<Motion<S>>,
    pub(crate) a: Vec<Motion<S>>,
    pub(crate) f: Vec<Force<S>>,
    pub(crate) ycrb: Vec<Inertia<S>>,
    pub(crate) tau: Vec<S>,
    pub(crate) mass: Vec<S>,
    pub(crate) chol: Vec<S>,
    pub(crate) h: Vec<S>,
    pub(crate) qdd: Vec<S>,
}

impl<S: crate::Real> Data<S> {
    /// Buffers sized for `model`.
    pub fn new(model: &Model) -> Self {
        Self::with_dof(model.dof())
    }

    /// Buffers for `n` joints.
    pub fn with_dof(n: usize) -> Self {
        let z = S::zero();
        Data {
            n,
            li_m_i: vec![Transform::identity(); n],
            joint: vec![crate::algorithm::JointXf::RevZ { c: S::one(), s: z }; n],
            local: vec![crate::algorithm::LocalXf::identity(); n],
            cs: vec![[1.0, 0.0]; n],
            art: vec![crate::algorithm::ArtInertia::zeros(); n],
            aba_u: vec![Force::zeros(); n],
            aba_d: vec![0.0; n],
            o_m_i: vec![Transform::identity(); n],
            link_frames: vec![Transform::identity(); n],
            tool: Transform::identity(),
            v: vec![Motion::zeros(); n],
            a: vec![Motion::zeros(); n],
            f: vec![Force::zeros(); n],
            ycrb: vec![Inertia::zeros(); n],
            tau: vec![z; n],
            mass: vec![z; n * n],
            chol: vec![z; n * n],
            h: vec![z; n],
            qdd: vec![z; n],
        }
    }

    /// Number of joints the buffers are sized for.
    pub fn dof(&self) -> usize {
        self.n
    }

    /// Joint frames in the base frame from the last kinematics update (`oMi`).
    pub fn joint_frames(&self) -> &[Transform<S>] {
        &self.o_m_i
    }

    /// Link frames (e.g. DH frames {i}) in the base frame from the last
    /// [`forward_kinematics`](crate::algorithm::forward_kinematics).
    pub fn link_frames(&self) -> &[Transform<S>] {
        &self.link_frames
    }

    /// The tool frame in the base frame from the last
    /// [`forward_kinematics`](crate::algorithm::forward_kinematics).
    pub fn tool_frame(&self) -> &Transform<S> {
        &self.tool
    }

    /// Spatial velocities of the joint frames (joint-frame coordinates) from the last rnea.
    pub fn velocities(&self) -> &[Motion<S>] {
        &self.v
    }

    /// The mass matrix from the last crba, row-major `n x n`.
    pub fn mass_matrix(&self) -> &[S] {
        &self.mass
    }

    /// This buffer as `Data<f64>` when `S` is `f64` (the type test folds at compile time), so
    /// the generic entry points can hand f64 calls to the f64 kernels.
    #[inline(always)]
    pub(crate) fn as_f64(&mut self) -> Option<&mut Data<f64>> {
        (self as &mut dyn core::any::Any).downcast_mut::<Data<f64>>()
    }

    pub(crate) fn check(&self, model: &Model) -> Result<(), crate::DynamicsError> {
        if self.n != model.dof() {
            return Err(crate::DynamicsError::ModelMismatch {
                workspace: self.n,
                model: model.dof(),
            });
        }
        Ok(())
    }
}
