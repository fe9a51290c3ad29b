//! Input checks of the f64 inverse dynamics moved behind the kernel: lengths first, then the
//! kernel, then one finiteness screen of the `n` torques; the inputs are scanned only when a
//! torque is not finite, so a call with finite inputs pays for `n` values instead of `3n`.
//!
//! Why this reports every non-finite input, not only the ones that happen to reach a torque:
//! in the f64 RNEA kernel ([`rnea_f64`](mod@super::rnea_f64)) each input reaches the torque of its
//! own joint through `+`, `-` and `*` only (and `sin_cos`, which maps `NaN` and `+-inf` to
//! `NaN`), and those operations never turn a non-finite operand into a finite result
//! (`0 * inf` and `inf - inf` are `NaN`). Every product is dense (no structurally zero factor
//! is skipped for f64, [`Real::SKIP_ZEROS`](crate::Real::SKIP_ZEROS)), so a massless or
//! inertia-free body still multiplies: `0 * NaN = NaN`. The paths, for `S` about z (the other
//! joint forms likewise fill whole 3-vectors):
//!
//! * `qdd_i`: `a_i.angular.z += qdd_i`, and `tau_i = (I_i a_i + ...).angular.z` contains
//!   `I_i[2][2] * a_i.angular.z`; the armature term `armature * qdd_i` too.
//! * `qd_i`: `v_i.angular.z += qd_i`, then `a_i.angular.x += v_i.angular.y * qd_i`, and
//!   `tau_i` contains `I_i[2][0] * a_i.angular.x`.
//! * `q_i`: `sin_cos(q_i)` is `NaN`, so columns 0 and 1 of `E_i = R_i Rz(q_i)` are `NaN` and
//!   `a_i.angular = E_i^T a_p.angular` has `NaN` x and y components (even for `a_p = 0`, since
//!   `NaN * 0 = NaN`), which reach `tau_i` as above. For a prismatic joint the translation
//!   `t_i = p + R u q_i` is `NaN`, so is `a_i.linear = E^T (a_p.linear - t_i x a_p.angular)`,
//!   and `tau_i = u . (m a_i.linear + ...)`.
//!
//! The Coulomb term compares `qd_i` with zero (a finite result), but it is added to the rigid
//! torque, which is already non-finite. So a non-finite torque comes either from a non-finite
//! input (found by the scan, reported exactly as the input checks did: first `q`, then `qd`,
//! then `qdd`, lowest index first) or from an overflow with finite inputs, which the input
//! checks did not report either (the torques are returned as computed). The equivalence is
//! tested on random trees with every joint form, massless bodies and every input position
//! (`tests/kernels_f64.rs`).

use crate::error::DynamicsError;

/// `Err(Dimension)` unless `x` has `n` entries.
#[inline(always)]
pub(crate) fn check_len(what: &'static str, x: &[f64], n: usize) -> Result<(), DynamicsError> {
    if x.len() == n {
        Ok(())
    } else {
        Err(DynamicsError::Dimension {
            what,
            expected: n,
            got: x.len(),
        })
    }
}

/// True if every entry is finite. Branch-free: `x * 0` is `+-0` for finite `x` and `NaN`
/// otherwise, so the sums are zero exactly when all are finite; summed in four independent
/// lanes (one serial sum does not vectorize), which vectorizes on any instruction set.
#[inline(always)]
pub(crate) fn all_finite(x: &[f64]) -> bool {
    let mut acc = [0.0f64; 4];
    let chunks = x.chunks_exact(4);
    for v in chunks.remainder() {
        acc[0] += v * 0.0;
    }
    for c in chunks {
        for (a, v) in acc.iter_mut().zip(c) {
            *a += v * 0.0;
        }
    }
    acc == [0.0; 4]
}

/// After a non-finite output: the first non-finite input, in argument order, as the input
/// checks would have reported it; `Ok` when every input is finite (an overflow).
#[cold]
#[inline(never)]
pub(crate) fn first_non_finite(inputs: &[(&'static str, &[f64])]) -> Result<(), DynamicsError> {
    for &(what, x) in inputs {
        if let Some(index) = x.iter().position(|v| !v.is_finite()) {
            return Err(DynamicsError::NonFiniteInput { what, index });
        }
    }
    Ok(())
}
