//! Joint kinds, joint-side actuator parameters (armature, friction) and limits.

/// A one-degree-of-freedom joint about (revolute) or along (prismatic) a unit axis of its frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation `q` (rad) about the axis.
    Revolute,
    /// Translation `q` (m) along the axis.
    Prismatic,
}

/// Coulomb friction at the joint side: `tau_c = positive` if `qd > 0`, `negative` if `qd < 0`
/// (so `positive >= 0 >= negative`), 0 at rest (no stiction).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Coulomb {
    /// Friction torque for positive velocity (>= 0).
    pub positive: f64,
    /// Friction torque for negative velocity (<= 0).
    pub negative: f64,
}

impl Coulomb {
    /// Symmetric friction of magnitude `c >= 0`.
    pub fn symmetric(c: f64) -> Self {
        Coulomb {
            positive: c,
            negative: -c,
        }
    }
}

/// How the Coulomb step is evaluated.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum CoulombMode {
    /// The exact step (for simulation): `sign(qd)`, 0 at `qd == 0`; derivative 0.
    #[default]
    Exact,
    /// The smooth form `tanh(qd / eps)` blending `negative` and `positive` (for derivatives):
    /// `tau_c = (p - n)/2 tanh(qd/eps) + (p + n)/2 * tanh(qd/eps)^2`.
    Smooth {
        /// Velocity scale `eps > 0` (rad/s or m/s).
        eps: f64,
    },
}

/// Per-joint limits; `f64::INFINITY` (and `-INFINITY`) mean unlimited.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointLimits {
    /// `[min, max]` position.
    pub position: [f64; 2],
    /// Maximum absolute velocity.
    pub velocity: f64,
    /// Maximum absolute torque (force for prismatic joints).
    pub torque: f64,
}

impl Default for JointLimits {
    fn default() -> Self {
        JointLimits {
            position: [f64::NEG_INFINITY, f64::INFINITY],
            velocity: f64::INFINITY,
            torque: f64::INFINITY,
        }
    }
}

/// Joint-side actuator parameters.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Actuator {
    /// Reflected rotor inertia `Jm G^2`, added to the mass-matrix diagonal.
    pub armature: f64,
    /// Viscous friction coefficient `B G^2` (torque per unit velocity).
    pub viscous: f64,
    /// Coulomb friction `|G| Tc`.
    pub coulomb: Coulomb,
}

impl Actuator {
    /// Joint-side parameters from motor-side ones through a gear ratio `gear` (motor speed /
    /// joint speed, may be negative): armature `G^2 Jm`, viscous `G^2 B`, Coulomb `|G| Tc`.
    pub fn from_motor(
        motor_inertia: f64,
        gear: f64,
        motor_viscous: f64,
        motor_coulomb: [f64; 2],
    ) -> Self {
        let g2 = gear * gear;
        let ga = gear.abs();
        Actuator {
            armature: g2 * motor_inertia,
            viscous: g2 * motor_viscous,
            coulomb: Coulomb {
                positive: ga * motor_coulomb[0],
                negative: ga * motor_coulomb[1],
            },
        }
    }
}
