//! The f64 CRBA for serial chains of revolute joints about z whose constant placements are
//! signed permutations ([`is_rev_z_perm_chain`]): every DH arm with twists and offsets in
//! multiples of `pi/2`, the PUMA-560 among them. Same recursion as
//! [`crba_into`](super::crba_f64::crba_into), with the chain's structure spelled out:
//!
//! * The composite inertia is one running value, `Ic_{j-1} = I_{j-1} + X_j* Ic_j X_j` (no
//!   per-body buffer), moved in its compact form `(m, h, I_o)` by [`RzPerm::act_inertia`].
//! * Column `j` of `M` starts as `F_j = Ic_j S_j` with `S_j = e_z`: the third column of the
//!   6x6 inertia, `(I_o e_z, e_z x h)`, read, not computed; `M_jj = (I_o)_zz`.
//! * All columns walk up the chain together: at joint `j` the forces `F_i` (`i >= j`) go to
//!   the parent frame by [`RzPerm::act_force`] (`E f` in 5 products), two columns in the
//!   lanes of a [`Pair`], and `M_{j-1,i} = n'_z`.
//! * The last step, into the root joint's frame, needs only `n'_z`
//!   ([`RzPerm::force_moment_z`]) and of `Ic_0` only `(I_o)_zz`.
//!
//! Each joint's rotation enters as `cos q`, `sin q` only; `M` depends neither on the root
//! joint's angle nor on its placement, and neither is read.

use super::pair::Pair;
use super::rz_perm::RzPerm;
use super::subspace_f64::Subspace;
use crate::model::Model;
use crate::spatial::Inertia;

/// Longest chain the kernel takes (the columns live in fixed arrays on the stack).
pub(crate) const MAX_CHAIN: usize = 8;

/// Two columns `F = (n, f)` in the lanes of six pairs: `n_x, n_y, n_z, f_x, f_y, f_z`.
type Two = [Pair; 6];

/// True if `model` is a serial chain (body `i`'s parent is `i - 1`) of at most
/// [`MAX_CHAIN`] revolute joints about +z whose placements, except the root's, are signed
/// permutations: [`detect_rev_z_perm_chain`], read from the model's kernel
/// (`Model::kernel`), chosen once when it was built.
#[inline(always)]
pub(crate) fn is_rev_z_perm_chain(model: &Model) -> bool {
    model.kernel.f64_chain()
}

/// The test behind [`is_rev_z_perm_chain`], on the model's bodies, subspaces and placements
/// (run by `Model::finish`; about 80 instructions, which every call of the kernels paid).
pub(crate) fn detect_rev_z_perm_chain(model: &Model) -> bool {
    let n = model.dof();
    if n == 0 || n > MAX_CHAIN {
        return false;
    }
    let kinds = &model.subspace[..n];
    let xf = &model.xf[..n];
    model.bodies[..n].iter().enumerate().all(|(i, b)| {
        kinds[i] == Subspace::RevZ
            && b.parent == i.checked_sub(1)
            && (i == 0 || xf[i].z_row().is_some())
    })
}

/// Column `j`'s start `F_j = Ic_j e_z = (I_o e_z, e_z x h)`.
#[inline(always)]
fn start_column(yc: &Inertia<f64>) -> [f64; 6] {
    let io = &yc.rot_origin.0;
    let h = &yc.first_moment.0;
    [io[0][2], io[1][2], io[2][2], -h[1], h[0], 0.0]
}

/// The pair holding the column in slot `s`: a fresh pair (second lane zero) for an even
/// slot, else the pair's first lane from `cols` and the column in the second. Built in
/// registers, so every pair in memory is written and read whole.
#[inline(always)]
fn top_pair(cols: &[Two], s: usize, v: [f64; 6]) -> Two {
    // Spelled out: `[T; N]::map` was an outlined call here.
    let [a, b, c, d, e, f] = v;
    if s.is_multiple_of(2) {
        [
            Pair([a, 0.0]),
            Pair([b, 0.0]),
            Pair([c, 0.0]),
            Pair([d, 0.0]),
            Pair([e, 0.0]),
            Pair([f, 0.0]),
        ]
    } else {
        let o = &cols[s / 2];
        [
            Pair([o[0].0[0], a]),
            Pair([o[1].0[0], b]),
            Pair([o[2].0[0], c]),
            Pair([o[3].0[0], d]),
            Pair([o[4].0[0], e]),
            Pair([o[5].0[0], f]),
        ]
    }
}

/// `liMi* F` of two columns.
#[inline(always)]
fn act_force<const Z: usize>(x: &RzPerm<Z>, c: &Two) -> Two {
    let (n, f) = x.act_force([c[0], c[1], c[2]], [c[3], c[4], c[5]]);
    [n[0], n[1], n[2], f[0], f[1], f[2]]
}

/// Joint `j >= 2`: moves the columns in slots `0..=s` (`s = n - 1 - j`, column `j` in
/// `top`) into joint frame `j - 1`, their `n'_z` into `moments`.
#[inline(always)]
fn joint_step<const Z: usize>(
    cols: &mut [Two],
    top: Two,
    s: usize,
    x: &RzPerm<Z>,
    moments: &mut [f64; MAX_CHAIN],
) {
    let last = s / 2;
    for (p, c) in cols[..last].iter_mut().enumerate() {
        *c = act_force(x, c);
        moments[2 * p] = c[2].0[0];
        moments[2 * p + 1] = c[2].0[1];
    }
    let c = act_force(x, &top);
    cols[last] = c;
    moments[2 * last] = c[2].0[0];
    moments[2 * last + 1] = c[2].0[1];
}

/// Joint 1, into the root joint's frame: `n'_z` of the columns in slots `0..=s`
/// (`s = n - 2`, column 1 in `top`) into `moments`.
#[inline(always)]
fn root_step<const Z: usize>(
    cols: &[Two],
    top: Two,
    s: usize,
    x: &RzPerm<Z>,
    moments: &mut [f64; MAX_CHAIN],
) {
    let last = s / 2;
    let mz = |c: &Two| x.force_moment_z([c[0], c[1], c[2]], [c[3], c[4], c[5]]);
    for (p, c) in cols[..last].iter().enumerate() {
        let m = mz(c);
        moments[2 * p] = m.0[0];
        moments[2 * p + 1] = m.0[1];
    }
    let m = mz(&top);
    moments[2 * last] = m.0[0];
    moments[2 * last + 1] = m.0[1];
}

/// `M_{j-1,i} = M_{i,j-1}` for the columns `i = n - 1 - s'` in slots `s' = 0..=s`.
#[inline(always)]
fn write_moments(mass: &mut [f64], n: usize, j: usize, s: usize, moments: &[f64; MAX_CHAIN]) {
    for (sp, &m) in moments[..=s].iter().enumerate() {
        let i = n - 1 - sp;
        mass[(j - 1) * n + i] = m;
        mass[i * n + j - 1] = m;
    }
}

/// Fills `mass` (`n x n`, both triangles) for a chain accepted by [`is_rev_z_perm_chain`];
/// `cs(j)` gives `[cos q_j, sin q_j]` (read for `j >= 1`), `armature` adds the reflected
/// rotor inertias. Column `i` lives in slot `n - 1 - i` (pair `slot / 2`, lane `slot % 2`),
/// so the pairs stay fixed as columns join at the bottom.
#[inline(always)]
pub(crate) fn crba_chain(
    model: &Model,
    cs: impl Fn(usize) -> [f64; 2],
    mass: &mut [f64],
    armature: bool,
) {
    let n = model.dof().clamp(1, MAX_CHAIN);
    let bodies = &model.bodies[..n];
    let xf = &model.xf[..n];
    let mass = &mut mass[..n * n];
    let arm = |j: usize| {
        if armature {
            bodies[j].actuator.armature
        } else {
            0.0
        }
    };
    let mut cols = [[Pair([0.0; 2]); 6]; MAX_CHAIN / 2];
    let mut moments = [0.0; MAX_CHAIN];
    let mut yc = bodies[n - 1].inertia;
    for j in (1..n).rev() {
        let s = n - 1 - j;
        let v = start_column(&yc);
        mass[j * n + j] = v[2] + arm(j);
        let top = top_pair(&cols, s, v);
        let (b, [c, sn]) = (&bodies[j], cs(j));
        let p = &bodies[j - 1].inertia;
        if j >= 2 {
            yc = match xf[j].z_row() {
                Some(0) => {
                    let x = RzPerm::<0>::new(&b.placement, c, sn);
                    joint_step(&mut cols, top, s, &x, &mut moments);
                    *p + x.act_inertia(&yc)
                }
                Some(1) => {
                    let x = RzPerm::<1>::new(&b.placement, c, sn);
                    joint_step(&mut cols, top, s, &x, &mut moments);
                    *p + x.act_inertia(&yc)
                }
                _ => {
                    let x = RzPerm::<2>::new(&b.placement, c, sn);
                    joint_step(&mut cols, top, s, &x, &mut moments);
                    *p + x.act_inertia(&yc)
                }
            };
        } else {
            // Of `Ic_0` only `(I_o)_zz = M_00` is needed.
            let zz = match xf[1].z_row() {
                Some(0) => {
                    let x = RzPerm::<0>::new(&b.placement, c, sn);
                    root_step(&cols, top, s, &x, &mut moments);
                    x.act_inertia(&yc).rot_origin.0[2][2]
                }
                Some(1) => {
                    let x = RzPerm::<1>::new(&b.placement, c, sn);
                    root_step(&cols, top, s, &x, &mut moments);
                    x.act_inertia(&yc).rot_origin.0[2][2]
                }
                _ => {
                    let x = RzPerm::<2>::new(&b.placement, c, sn);
                    root_step(&cols, top, s, &x, &mut moments);
                    x.act_inertia(&yc).rot_origin.0[2][2]
                }
            };
            yc.rot_origin.0[2][2] = p.rot_origin.0[2][2] + zz;
        }
        write_moments(mass, n, j, s, &moments);
    }
    mass[0] = yc.rot_origin.0[2][2] + arm(0);
}

#[cfg(test)]
mod tests {
    use super::is_rev_z_perm_chain;
    use crate::model::{BodySpec, DhLink, DhModelBuilder, JointKind, ModelBuilder};
    use core::f64::consts::FRAC_PI_2;

    const INERTIA: [[f64; 3]; 3] = [[0.01, 0.0, 0.0], [0.0, 0.02, 0.0], [0.0, 0.0, 0.02]];

    fn arm(links: Vec<DhLink>) -> crate::Model {
        links
            .into_iter()
            .fold(DhModelBuilder::standard(), |b, l| {
                b.link(l.inertial(1.0, [0.1, 0.0, 0.0], INERTIA))
            })
            .build()
            .unwrap()
    }

    /// DH arms with quarter-turn twists and any offsets take the kernel; prismatic joints,
    /// other twists, trees and chains longer than the arrays do not.
    #[test]
    fn detects_revolute_z_chains_with_permutation_placements() {
        let rev = |a, d, alpha| DhLink::revolute(a, d, alpha);
        let puma_like = vec![
            rev(0.0, 0.0, FRAC_PI_2),
            rev(0.43, 0.0, 0.0),
            rev(0.02, 0.15, -FRAC_PI_2),
            rev(0.0, 0.43, FRAC_PI_2),
            rev(0.0, 0.0, -FRAC_PI_2),
            rev(0.0, 0.0, 0.0).offset(FRAC_PI_2),
        ];
        assert!(is_rev_z_perm_chain(&arm(puma_like.clone())));
        let mut prismatic = puma_like.clone();
        prismatic[2] = DhLink::prismatic(0.1, 0.0, FRAC_PI_2);
        assert!(!is_rev_z_perm_chain(&arm(prismatic)));
        // Any joint offset is a turn about the joint's axis, moved into the joint angle
        // (`Body::angle_offset`); a twist that is not a quarter turn is not.
        let mut offset = puma_like.clone();
        offset[3] = offset[3].clone().offset(0.3);
        assert!(is_rev_z_perm_chain(&arm(offset)));
        let mut twisted = puma_like.clone();
        twisted[3] = rev(0.0, 0.43, 0.3);
        assert!(!is_rev_z_perm_chain(&arm(twisted)));
        assert!(is_rev_z_perm_chain(&arm(vec![rev(0.5, 0.1, 0.0); 8])));
        assert!(!is_rev_z_perm_chain(&arm(vec![rev(0.5, 0.1, 0.0); 9])));
        let body = |name: &str, parent: Option<&str>| {
            let mut s = BodySpec::new(name);
            s.parent = parent.map(String::from);
            s.kind = JointKind::Revolute;
            s.mass = 1.0;
            s
        };
        let tree = ModelBuilder::new()
            .body(body("a", None))
            .body(body("b", Some("a")))
            .body(body("c", Some("a")))
            .build()
            .unwrap();
        assert!(!is_rev_z_perm_chain(&tree));
    }
}
