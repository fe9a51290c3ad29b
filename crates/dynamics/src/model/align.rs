//! Joint frames aligned with their axes, once, when the model is built.
//!
//! Every joint frame is turned so that its axis is `+z` (the rotation folded into the joint's
//! placement, its children's placements, its link's inertia, its link frame and the tool), so
//! every revolute joint is a rotation about `z` and every prismatic joint a translation along
//! `z`: Pinocchio's `RZ` / `PZ` joints. The passes then need one joint form per kind instead of
//! an arbitrary axis, and the structured derivative passes apply to every arm. A joint whose
//! axis is a signed basis vector (`+-x`, `+-y`, `+-z`, as in most URDF files) is turned by a
//! signed permutation, so axis-aligned placements stay axis-aligned; another axis by the
//! smallest rotation taking `z` onto it. Where the axis already is `+z` nothing changes, so
//! aligning an aligned model is the identity.
//!
//! What a user observes does not change: torques, mass matrix and derivatives are in joint
//! coordinates, and the link frames and the tool frame are the same transforms of the base.
//! Only [`crate::Data::joint_frames`] and the fields of [`super::Body`] are expressed in the
//! aligned frames.

use super::{Body, JointKind};
use crate::spatial::{ConstXf, Mat3, Transform, Vec3};

/// An axis within this distance of a signed basis vector is that basis vector.
const BASIS_TOLERANCE: f64 = 1e-12;

/// The rotation `R` with `R e_z = axis` (columns: the new frame's `x`, `y`, `z` in the old
/// frame): a signed permutation for a signed basis vector, else the smallest rotation.
pub(crate) fn rotation_to_axis(axis: &Vec3<f64>) -> Mat3<f64> {
    let [x, y, z] = axis.0;
    let e = |v: [f64; 3]| (0..3).all(|k| (axis.0[k] - v[k]).abs() <= BASIS_TOLERANCE);
    // Columns (x', y', z') with z' = axis, right-handed (each is a cyclic permutation with
    // signs, det = +1).
    let cols: Option<[[f64; 3]; 3]> = if e([0.0, 0.0, 1.0]) {
        Some([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    } else if e([0.0, 0.0, -1.0]) {
        Some([[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]])
    } else if e([1.0, 0.0, 0.0]) {
        Some([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])
    } else if e([-1.0, 0.0, 0.0]) {
        Some([[0.0, 1.0, 0.0], [0.0, 0.0, -1.0], [-1.0, 0.0, 0.0]])
    } else if e([0.0, 1.0, 0.0]) {
        Some([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    } else if e([0.0, -1.0, 0.0]) {
        Some([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])
    } else {
        None
    };
    if let Some(c) = cols {
        let mut r = [[0.0; 3]; 3];
        for (j, col) in c.iter().enumerate() {
            for (i, &v) in col.iter().enumerate() {
                r[i][j] = v;
            }
        }
        return Mat3(r);
    }
    // Rodrigues: R = I + [k]x + [k]x^2 / (1 + c), k = e_z x axis, c = e_z . axis (> -1 here:
    // the antipode -z was a basis case).
    let k = Vec3([-y, x, 0.0]);
    let kx = Mat3::skew(&k);
    let kx2 = kx * kx;
    Mat3::identity() + kx + kx2.scale(1.0 / (1.0 + z))
}

/// Aligns every joint frame with its axis (see the module doc). `tool` is the tool frame in
/// body `tool_body`'s joint frame.
pub(super) fn align_joint_frames(bodies: &mut [Body], tool_body: usize, tool: &mut Transform<f64>) {
    let rot: Vec<Mat3<f64>> = bodies.iter().map(|b| rotation_to_axis(&b.axis)).collect();
    for (i, b) in bodies.iter_mut().enumerate() {
        let r = rot[i];
        if r == Mat3::identity() && b.parent.is_none_or(|p| rot[p] == Mat3::identity()) {
            continue;
        }
        // parent'M_i' = (R_p^T, 0) parentM_i (R_i, 0).
        let rp_t = b.parent.map_or(Mat3::identity(), |p| rot[p].transpose());
        b.placement = Transform::new(
            rp_t * b.placement.rotation * r,
            rp_t.mul_vec(&b.placement.translation),
        );
        let to_aligned = Transform::from_rotation(r.transpose());
        b.inertia = to_aligned.act_inertia(&b.inertia);
        b.frame = to_aligned * b.frame;
        b.axis = Vec3([0.0, 0.0, 1.0]);
    }
    if let Some(r) = rot.get(tool_body) {
        *tool = Transform::from_rotation(r.transpose()) * *tool;
    }
}

/// Moves into the joint angle the turn of each revolute joint's aligned placement about the
/// joint's own axis, where that leaves a signed permutation ([`permutation_by_turn`]):
/// `E Rz(q) = P Rz(q + offset)` with `P = E Rz(-offset)`, the link frame unchanged. URDF files
/// write quarter turns as `rpy = 1.57079632679`, 4.9e-12 short of `pi/2`, about the joint's
/// axis (the UR5's shoulder and wrist): their placements become exact signed permutations,
/// and the chain kernels of signed-permutation placements apply.
pub(super) fn move_turns_into_joints(bodies: &mut [Body]) {
    for b in bodies.iter_mut().filter(|b| b.kind == JointKind::Revolute) {
        if let Some((turn, p)) = permutation_by_turn(&b.placement.rotation) {
            // P = E Rz(phi): E Rz(q) = P Rz(q - phi).
            b.angle_offset -= turn.0[1][0].atan2(turn.0[0][0]);
            b.placement = Transform::new(p, b.placement.translation);
        }
    }
}

/// For `E`, the rotation of an aligned joint frame in its aligned parent frame, that takes the
/// joint axis `e_z` to a signed basis vector `b` of the parent frame: the turn `Rz(phi)` about
/// the joint axis that makes `P = E Rz(phi)` a signed permutation, and `P` (columns `u`,
/// `b x u`, `b`, with `u` the basis vector orthogonal to `b` nearest to `E e_x`, so the turn
/// is at most an eighth of a turn). `None` where `E` already is one up to round-off, or `E e_z`
/// is not a basis vector.
fn permutation_by_turn(e: &Mat3<f64>) -> Option<(Mat3<f64>, Mat3<f64>)> {
    // The placements' own test of a signed permutation up to round-off.
    if ConstXf::new(&Transform::from_rotation(*e)).is_permutation() {
        return None;
    }
    let m = &e.0;
    let col = |j: usize| [m[0][j], m[1][j], m[2][j]];
    let (x, y, z) = (col(0), col(1), col(2));
    let kb = (0..3).max_by(|&a, &c| z[a].abs().total_cmp(&z[c].abs()))?;
    let mut b = [0.0; 3];
    b[kb] = z[kb].signum();
    if (0..3).any(|k| (z[k] - b[k]).abs() > BASIS_TOLERANCE) {
        return None;
    }
    let ku = (0..3)
        .filter(|&k| k != kb)
        .max_by(|&a, &c| x[a].abs().total_cmp(&x[c].abs()))?;
    let sign = x[ku].signum();
    let mut u = [0.0; 3];
    u[ku] = sign;
    // Rz(phi) e_x = (cos phi, sin phi, 0) and E Rz(phi) e_x = u: cos phi = u . E e_x,
    // sin phi = u . E e_y (E orthonormal, u orthogonal to E e_z).
    let (c, s) = (sign * x[ku], sign * y[ku]);
    let h = c.hypot(s);
    let (c, s) = (c / h, s / h);
    let turn = Mat3([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]);
    let v = [
        b[1] * u[2] - b[2] * u[1],
        b[2] * u[0] - b[0] * u[2],
        b[0] * u[1] - b[1] * u[0],
    ];
    let p = Mat3([[u[0], v[0], b[0]], [u[1], v[1], b[1]], [u[2], v[2], b[2]]]);
    let turned = *e * turn;
    let close =
        (0..3).all(|i| (0..3).all(|j| (turned.0[i][j] - p.0[i][j]).abs() <= BASIS_TOLERANCE));
    close.then_some((turn, p))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every signed permutation `P` of determinant 1 turned by `Rz(theta)` about the joint
    /// axis: the turn found undoes it and gives a signed permutation with the same axis (`P`
    /// itself within an eighth of a turn); a permutation is left alone, and so is a rotation
    /// whose `E e_z` is not a basis vector.
    #[test]
    // `1.57079632679` is the URDF literal of a quarter turn (4.9e-12 short of pi/2), on purpose.
    #[allow(clippy::approx_constant)]
    fn a_turn_about_the_axis_gives_the_permutation_back() {
        let mut perms = Vec::new();
        for col in crate::spatial::sparse::PATTERNS {
            for signs in 0..8 {
                let mut m = [[0.0; 3]; 3];
                for (i, &c) in col.iter().enumerate() {
                    m[i][c] = if signs >> i & 1 == 1 { -1.0 } else { 1.0 };
                }
                let d = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
                    - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
                    + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
                if d > 0.0 {
                    perms.push(Mat3(m));
                }
            }
        }
        assert_eq!(perms.len(), 24);
        let z = Vec3([0.0, 0.0, 1.0]);
        for p in &perms {
            assert!(permutation_by_turn(p).is_none());
            for theta in [1e-11, -4.9e-12, 0.3, -0.7, 0.78, 1.57079632679, 2.5, -3.1] {
                let e = *p * Mat3::rotation(&z, theta);
                let (turn, back) = permutation_by_turn(&e).expect("a turned permutation");
                if theta.abs() < std::f64::consts::FRAC_PI_4 {
                    assert_eq!(back, *p, "theta {theta}");
                }
                assert!(back.0.iter().flatten().all(|&x| x == 0.0 || x.abs() == 1.0));
                assert_eq!(back.mul_vec(&z), p.mul_vec(&z), "theta {theta}");
                let t = e * turn;
                for i in 0..3 {
                    for j in 0..3 {
                        assert!((t.0[i][j] - back.0[i][j]).abs() < 1e-15, "theta {theta}");
                    }
                }
                let phi = turn.0[1][0].atan2(turn.0[0][0]);
                assert!(
                    phi.abs() <= std::f64::consts::FRAC_PI_4 + 1e-12,
                    "theta {theta}"
                );
            }
            let tilted = *p * Mat3::rotation(&Vec3([1.0, 0.0, 0.0]), 0.2);
            assert!(permutation_by_turn(&tilted).is_none());
        }
    }

    #[test]
    fn rotation_takes_z_onto_the_axis() {
        let axes = [
            [0.0, 0.0, 1.0],
            [0.0, 0.0, -1.0],
            [1.0, 0.0, 0.0],
            [-1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, -1.0, 0.0],
            [0.6, 0.0, 0.8],
            [0.0, -0.6, -0.8],
            [0.48, 0.6, -0.64],
        ];
        for a in axes {
            let r = rotation_to_axis(&Vec3(a));
            let z = r.mul_vec(&Vec3([0.0, 0.0, 1.0]));
            for k in 0..3 {
                assert!((z.0[k] - a[k]).abs() < 1e-15, "{a:?}");
            }
            let rrt = r * r.transpose();
            let det = r.0[0][0] * (r.0[1][1] * r.0[2][2] - r.0[1][2] * r.0[2][1])
                - r.0[0][1] * (r.0[1][0] * r.0[2][2] - r.0[1][2] * r.0[2][0])
                + r.0[0][2] * (r.0[1][0] * r.0[2][1] - r.0[1][1] * r.0[2][0]);
            assert!((det - 1.0).abs() < 1e-14, "{a:?}");
            for i in 0..3 {
                for j in 0..3 {
                    let want = if i == j { 1.0 } else { 0.0 };
                    assert!((rrt.0[i][j] - want).abs() < 1e-15, "{a:?}");
                }
            }
        }
    }
}
