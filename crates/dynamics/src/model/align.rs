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

use super::Body;
use crate::spatial::{Mat3, Transform, Vec3};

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

#[cfg(test)]
mod tests {
    use super::*;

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
