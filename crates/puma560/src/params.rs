//! The PUMA-560 parameter table, typed in from Robotics Toolbox for Python 1.5.0
//! `rtb.models.DH.Puma560()` (Corke & Armstrong-Hélouvry, ICRA 1994), as tabulated in
//! `shared/reference/puma560_rtb_model.json`. Standard DH, SI units; motor parameters at the
//! motor side.

/// One link's row: DH parameters, inertial parameters in link frame {i}, motor parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkParams {
    /// DH `a` (m).
    pub a: f64,
    /// DH `d` (m).
    pub d: f64,
    /// DH `alpha` (rad).
    pub alpha: f64,
    /// Joint offset (rad).
    pub offset: f64,
    /// `[min, max]` joint angle (rad).
    pub qlim: [f64; 2],
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass in {i} (m).
    pub com: [f64; 3],
    /// Inertia about the centre of mass, axes of {i} (kg m^2).
    pub inertia: [[f64; 3]; 3],
    /// Motor inertia `Jm` (kg m^2), motor side.
    pub motor_inertia: f64,
    /// Gear ratio `G` (motor speed / joint speed); negative for joints 1 and 3.
    pub gear_ratio: f64,
    /// Viscous friction `B` at the motor (N m s/rad).
    pub motor_viscous: f64,
    /// Coulomb friction `[Tc+, Tc-]` at the motor (N m).
    pub motor_coulomb: [f64; 2],
}

const fn diag(x: f64, y: f64, z: f64) -> [[f64; 3]; 3] {
    [[x, 0.0, 0.0], [0.0, y, 0.0], [0.0, 0.0, z]]
}

const PI_2: f64 = core::f64::consts::FRAC_PI_2;

/// Joints 1..6. Joint limits are RTB's degrees converted with `deg * pi / 180`
/// (-160..160, -45..225, -225..45, -110..170, -100..100, -266..266 degrees).
#[allow(clippy::approx_constant)]
pub const LINKS: [LinkParams; 6] = [
    LinkParams {
        a: 0.0,
        d: 0.6718299999999999, // 26.45 in
        alpha: PI_2,
        offset: 0.0,
        qlim: [-2.792526803190927, 2.792526803190927],
        mass: 0.0,
        com: [0.0, 0.0, 0.0],
        inertia: diag(0.0, 0.35, 0.0),
        motor_inertia: 200e-6,
        gear_ratio: -62.6111,
        motor_viscous: 1.48e-3,
        motor_coulomb: [0.395, -0.435],
    },
    LinkParams {
        a: 0.4318,
        d: 0.0,
        alpha: 0.0,
        offset: 0.0,
        qlim: [-0.7853981633974483, 3.9269908169872414],
        mass: 17.4,
        com: [-0.3638, 0.006, 0.2275],
        inertia: diag(0.13, 0.524, 0.539),
        motor_inertia: 200e-6,
        gear_ratio: 107.815,
        motor_viscous: 0.817e-3,
        motor_coulomb: [0.126, -0.071],
    },
    LinkParams {
        a: 0.0203,
        d: 0.15005,
        alpha: -PI_2,
        offset: 0.0,
        qlim: [-3.9269908169872414, 0.7853981633974483],
        mass: 4.8,
        com: [-0.0203, -0.0141, 0.070],
        inertia: diag(0.066, 0.086, 0.0125),
        motor_inertia: 200e-6,
        gear_ratio: -53.7063,
        motor_viscous: 1.38e-3,
        motor_coulomb: [0.132, -0.105],
    },
    LinkParams {
        a: 0.0,
        d: 0.4318,
        alpha: PI_2,
        offset: 0.0,
        qlim: [-1.9198621771937625, 2.9670597283903604],
        mass: 0.82,
        com: [0.0, 0.019, 0.0],
        inertia: diag(1.8e-3, 1.3e-3, 1.8e-3),
        motor_inertia: 33e-6,
        gear_ratio: 76.0364,
        motor_viscous: 71.2e-6,
        motor_coulomb: [11.2e-3, -16.9e-3],
    },
    LinkParams {
        a: 0.0,
        d: 0.0,
        alpha: -PI_2,
        offset: 0.0,
        qlim: [-1.7453292519943295, 1.7453292519943295],
        mass: 0.34,
        com: [0.0, 0.0, 0.0],
        inertia: diag(0.3e-3, 0.4e-3, 0.3e-3),
        motor_inertia: 33e-6,
        gear_ratio: 71.923,
        motor_viscous: 82.6e-6,
        motor_coulomb: [9.26e-3, -14.5e-3],
    },
    LinkParams {
        a: 0.0,
        d: 0.0,
        alpha: 0.0,
        offset: 0.0,
        qlim: [-4.642575810304916, 4.642575810304916],
        mass: 0.09,
        com: [0.0, 0.0, 0.032],
        inertia: diag(0.15e-3, 0.15e-3, 0.04e-3),
        motor_inertia: 33e-6,
        gear_ratio: 76.686,
        motor_viscous: 36.7e-6,
        motor_coulomb: [3.96e-3, -10.5e-3],
    },
];
