//! PUMA-560 parameters: the Corke & Armstrong-Hélouvry (1994) consensus set, standard DH, SI
//! units, built through the dynamics crate's public builder (nothing PUMA-specific lives in
//! `dynamics`).
//!
//! Source: Robotics Toolbox for Python 1.5.0, `roboticstoolbox.models.DH.Puma560()`, which cites
//! P. Corke and B. Armstrong-Hélouvry, "A search for consensus among model parameters reported
//! for the PUMA 560 robot", Proc. IEEE ICRA 1994, pp. 1608-1613 (kinematic and dynamic
//! parameters), and Wang & Chen, IEEE Trans. RA 7(4) 1991 (joint limits). The pedestal
//! `d1 = 0.67183 m` is included (it changes kinematics only).
//!
//! Motor parameters are referred to the joint side as RTB does: armature `G^2 Jm`, viscous
//! friction `G^2 B`, Coulomb friction `|G| Tc`. The gear ratio `G` is negative for joints 1
//! and 3, which matters only through `|G|` for Coulomb friction.
//!
//! ```
//! let model = puma560::model();
//! assert_eq!(model.dof(), 6);
//! let mut ws = dynamics::Workspace::new(&model);
//! let g = ws.gravity_torques(&model, &puma560::QN).unwrap();
//! assert!(g[1].abs() > 10.0);
//! ```

mod params;

use dynamics::{Actuator, DhLink, DhModelBuilder, JointLimits, Model, ModelError};
pub use params::{LINKS, LinkParams};

/// Zero joint angles ("L" shape; wrist singular).
pub const QZ: [f64; 6] = [0.0; 6];
/// Vertical "READY" configuration (wrist singular).
pub const QR: [f64; 6] = [
    0.0,
    core::f64::consts::FRAC_PI_2,
    -core::f64::consts::FRAC_PI_2,
    0.0,
    0.0,
    0.0,
];
/// Arm stretched out along x (wrist singular).
pub const QS: [f64; 6] = [0.0, 0.0, -core::f64::consts::FRAC_PI_2, 0.0, 0.0, 0.0];
/// Nominal table-top picking pose (non-singular).
pub const QN: [f64; 6] = [
    0.0,
    core::f64::consts::FRAC_PI_4,
    -core::f64::consts::PI,
    0.0,
    core::f64::consts::FRAC_PI_4,
    0.0,
];

/// Maximum joint torques (N m), Armstrong, Khatib & Burdick (1986).
pub const TORQUE_LIMITS: [f64; 6] = [97.6, 186.4, 89.4, 24.2, 20.1, 21.3];

/// Gravity (m/s^2), base frame, z up.
pub const GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];

/// The URDF of the same robot, written from the DH table (link frames = joint frames, the
/// same inertias; no armature or friction, which URDF cannot express).
pub const URDF: &str = include_str!("../urdf/puma560.urdf");

/// The rigid-body model parsed from [`URDF`] (for cross-checking the URDF builder).
pub fn urdf_rigid_model() -> Result<Model, ModelError> {
    dynamics::from_urdf_str(URDF)
}

/// The full model: rigid bodies, armature `G^2 Jm`, viscous `G^2 B` and exact-sign Coulomb
/// `|G| Tc` friction, joint and torque limits.
pub fn model() -> Model {
    try_model().expect("the built-in PUMA-560 parameters are valid")
}

/// [`model`] without the `expect` (it cannot fail for the built-in parameters).
pub fn try_model() -> Result<Model, ModelError> {
    let mut b = DhModelBuilder::standard().gravity(GRAVITY);
    for (i, p) in LINKS.iter().enumerate() {
        let link = DhLink::revolute(p.a, p.d, p.alpha)
            .name(format!("link{}", i + 1))
            .offset(p.offset)
            .inertial(p.mass, p.com, p.inertia)
            .actuator(Actuator::from_motor(
                p.motor_inertia,
                p.gear_ratio,
                p.motor_viscous,
                p.motor_coulomb,
            ))
            .limits(JointLimits {
                position: p.qlim,
                velocity: f64::INFINITY,
                torque: TORQUE_LIMITS[i],
            });
        b = b.link(link);
    }
    b.build()
}

/// The rigid-body model (no armature, no friction).
pub fn rigid_model() -> Model {
    model().rigid()
}
