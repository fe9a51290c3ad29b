//! 6-D spatial algebra (Featherstone / Pinocchio): 3-vectors and 3x3 matrices over a generic
//! scalar, motion and force vectors, spatial inertia and rigid transforms.
//!
//! All types are small `Copy` values on the stack: nothing here allocates.

mod force;
mod inertia;
mod mat3;
mod mixed;
mod motion;
mod placement;
pub(crate) mod sparse;
mod transform;
mod vec3;

pub use force::Force;
pub(crate) use inertia::CentralInertia;
pub use inertia::Inertia;
pub use mat3::Mat3;
pub use motion::Motion;
pub(crate) use placement::Placement;
pub(crate) use sparse::{ConstXf, cross_c, mulc};
pub use transform::Transform;
pub use vec3::Vec3;
