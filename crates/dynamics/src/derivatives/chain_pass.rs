//! The first-order dual RNEA specialised for trees of revolute joints about their z axis (every
//! DH model, the PUMA-560), with the dual width growing along the chain.
//!
//! Directions are interleaved per joint, `q_j -> 2 (j - j0)`, `qd_j -> 2 (j - j0) + 1`, for the
//! chunk of joints `j0 .. j0 + 6`. Body `i`'s velocity, acceleration and force of the forward pass
//! depend on its ancestors' joints only, all `<= i` (parents come first), so their derivative
//! parts beyond `2 (i + 1 - j0)` are exactly zero: the forward pass of body `i` runs on
//! `Dual<f64, w_i>` with that width rounded up to 4, 8 or 12 (0 = plain values for bodies before
//! the chunk), 48 of the 72 dense body-widths for six joints. The exact widths 2, 4, ..., 12 do
//! less arithmetic (42) but need six builds of the body code instead of three, and measured
//! slower: here less code ran faster than less arithmetic (BENCHMARKS.md, "Smaller code").
//! The backward pass accumulates the subtree forces: body `i`'s force and `tau_i` lie in the
//! prefix of its own and its subtree's forward widths (on a tree, a body beside the chunk's
//! branch runs narrow or on plain values), rounded the same way.
//!
//! Joint rotations and joint rates are [`OneHot`] duals (`cos q_i`, `sin q_i`, `qd_i` have one
//! nonzero derivative, on a lane chosen at run time), so `Rz(q_i)` and `v x S qd_i` cost a
//! constant product each; each body's force is evaluated about its centre of mass
//! ([`body_force`]: two cross products of duals instead of three), its constant inertia
//! multiplying by `f64` (dense: branching on zero entries measured slower), constant
//! placements by the signed permutations of `ConstXf`, read in place from the parent's buffers.
//! All derivatives are those of dual arithmetic on the same recursion as
//! [`crate::algorithm::rnea`].

use super::motor::motor_torque;
use super::onehot::OneHot;
use super::seed::{FIRST_WIDTH, Tangent};
use crate::model::{Body, JointKind, Model};
use crate::scalar::Real;
use crate::spatial::{CentralInertia, ConstXf, Force, Motion, Vec3};
use dual::Dual;

/// Joints per chunk: two directions (`q_j`, `qd_j`) each.
pub(crate) const CHUNK_JOINTS: usize = FIRST_WIDTH / 2;

/// Whether [`chain_rnea`] applies (the model's kernel, `Model::kernel`): every joint about or
/// along its frame's +z axis (every model once built: `Model::finish` aligns the joint
/// frames), and every body's inertia expressible about its centre of mass
/// ([`CentralInertia::of`]).
#[inline(always)]
pub(crate) fn applies(model: &Model) -> bool {
    model.kernel.first_order_chain()
}

/// Per-pass state: forward-pass quantities zero-padded to the full width.
#[derive(Clone, Debug)]
pub(crate) struct ChainBuffers {
    v: Vec<Motion<Tangent>>,
    a: Vec<Motion<Tangent>>,
    f: Vec<Force<Tangent>>,
    /// `(sin q_i, cos q_i)` of a revolute joint, `(q_i, q_i)` of a prismatic one, as one-hot
    /// duals.
    rot: Vec<(OneHot, OneHot)>,
    /// `(sin q_i, cos q_i)` of every joint, set once per `q` by [`ChainBuffers::set_angles`]
    /// for all the chunks' passes.
    sin_cos: Vec<(f64, f64)>,
    /// Each body's forward-pass width in the current chunk.
    width: Vec<usize>,
    /// Each body's backward-pass width: its own and its subtree's forward widths.
    sub: Vec<usize>,
    /// The plain values of each body's own force and of the force it sends to its parent, from
    /// the chunk at `j0 = 0`, for the later chunks' bodies that no direction reaches.
    own_f: Vec<Force<f64>>,
    trans_f: Vec<Force<f64>>,
    /// `tau` of the last pass.
    pub(crate) tau: Vec<Tangent>,
}

impl ChainBuffers {
    pub(crate) fn new(n: usize) -> Self {
        ChainBuffers {
            v: vec![Motion::zeros(); n],
            a: vec![Motion::zeros(); n],
            f: vec![Force::zeros(); n],
            rot: vec![(OneHot::variable(0.0, 0), OneHot::variable(1.0, 0)); n],
            sin_cos: vec![(0.0, 1.0); n],
            width: vec![0; n],
            sub: vec![0; n],
            own_f: vec![Force::zeros(); n],
            trans_f: vec![Force::zeros(); n],
            tau: vec![Tangent::constant(0.0); n],
        }
    }

    /// The joint angles' sines and cosines for [`chain_rnea`] at `q`.
    pub(crate) fn set_angles(&mut self, model: &Model, q: &[f64]) {
        for ((sc, &x), b) in self.sin_cos.iter_mut().zip(q).zip(&model.bodies) {
            *sc = b.joint_angle(x).sin_cos();
        }
    }
}

/// One pass: its joints (at most [`CHUNK_JOINTS`], in body order) and each body's direction
/// of `q_i` (`2 p` for the chunk's `p`-th joint, `qd_i` the next one; [`OneHot::NONE`] for the
/// other bodies).
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Chunk {
    pub(crate) joints: Vec<usize>,
    pub(crate) dir: Vec<usize>,
}

/// The chunks of a model's joints (bodies in topological order). A body's width is its
/// deepest direction among its ancestors and itself, so a chunk that ran along two branches
/// would widen the second branch's bodies by the first's directions, which they do not
/// depend on: each chunk is a run of joints along one root-to-leaf path (a body continues the
/// chunk that ends at its parent while it has room; a serial chain is cut every
/// [`CHUNK_JOINTS`] joints), then the smallest chunks are merged while their union fits (a
/// pass costs every body's plain values; a short branch's few widened bodies cost less).
pub(crate) fn chunk_plan(bodies: &[Body]) -> Vec<Chunk> {
    let mut runs: Vec<Vec<usize>> = Vec::new();
    for (i, b) in bodies.iter().enumerate() {
        let open = runs
            .iter()
            .position(|r| r.len() < CHUNK_JOINTS && r.last().copied() == b.parent);
        match open {
            Some(r) => runs[r].push(i),
            None => runs.push(vec![i]),
        }
    }
    loop {
        let mut by_size: Vec<usize> = (0..runs.len()).collect();
        by_size.sort_by_key(|&r| (runs[r].len(), r));
        let [a, b, ..] = by_size[..] else { break };
        if runs[a].len() + runs[b].len() > CHUNK_JOINTS {
            break;
        }
        let (keep, gone) = (a.min(b), a.max(b));
        let moved = runs.remove(gone);
        runs[keep].extend(moved);
        runs[keep].sort_unstable();
    }
    runs.into_iter()
        .map(|joints| {
            let mut dir = vec![OneHot::NONE; bodies.len()];
            for (p, &j) in joints.iter().enumerate() {
                dir[j] = 2 * p;
            }
            Chunk { joints, dir }
        })
        .collect()
}

simd::dispatched! {
    /// `tau(q, qd, qdd)` on `Dual<f64, 12>` with the derivatives along the joints of `chunk`
    /// (interleaved, see the module doc) into `buf.tau`, armature and friction included.
    /// Requires [`applies`], and `buf.set_angles(q)` first; a call that is not `first` reuses
    /// the plain values of the last `first` call, which must have had the same state. Built
    /// for each instruction set, run in the CPU's best ([`simd`]), bit for bit the baseline's.
    pub(crate) fn chain_rnea['a][](
        model: &'a Model,
        buf: &'a mut ChainBuffers,
        q: &'a [f64],
        qd: &'a [f64],
        qdd: &'a [f64],
        chunk: &'a Chunk,
        first: bool,
    ) {
        let g = Vec3::<Tangent>::from_f64(&model.gravity);
        let a0 = Motion::new(Vec3::zeros(), -g);
        let v0 = Motion::zeros();
        let central = model.central.as_deref().unwrap_or_default();
        let bodies = model.bodies.iter().zip(&model.xf).zip(central);
        for (i, ((b, xf), y)) in bodies.enumerate() {
            let kq = chunk.dir[i];
            let prismatic = b.kind == JointKind::Prismatic;
            let joint = if prismatic {
                let qi = OneHot::variable(q[i], kq);
                (qi, qi)
            } else {
                OneHot::sin_cos_of_variable(buf.sin_cos[i], kq)
            };
            buf.rot[i] = joint;
            let qdi = OneHot::variable(qd[i], kq.saturating_add(1));
            // Parents come first: split so the parent is read while body i is written in place.
            let (v_done, v_rest) = buf.v.split_at_mut(i);
            let (a_done, a_rest) = buf.a.split_at_mut(i);
            let (vp, ap) = match b.parent {
                Some(p) => (&v_done[p], &a_done[p]),
                None => (&v0, &a0),
            };
            let out = Out {
                v: &mut v_rest[0],
                a: &mut a_rest[0],
                f: &mut buf.f[i],
            };
            // Width of body i: the directions of its ancestors and itself in the chunk. Its own
            // are the last of them when it is in the chunk (directions follow the body
            // order); else its parent's (none without an active ancestor).
            let width = if kq != OneHot::NONE {
                kq + 2
            } else {
                b.parent.map_or(0, |p| buf.width[p])
            };
            let was = buf.width[i];
            buf.width[i] = width;
            buf.sub[i] = width;
            if width == 0 && !first {
                // No direction of this chunk reaches the body: its plain values are the first
                // chunk's (the same state). v, a stay; the force restarts from its own.
                if was > 0 {
                    zero_eps(&mut out.v.angular, &mut out.v.linear);
                    zero_eps(&mut out.a.angular, &mut out.a.linear);
                }
                let own = &buf.own_f[i];
                *out.f = Force::new(constant3(&own.angular), constant3(&own.linear));
                continue;
            }
            let args = (y, xf, joint, vp, ap, qdi, qdd[i], out);
            // The joint kind a compile-time branch: the revolute body code is the same as
            // without prismatic joints (a run-time branch in it measured 15 % slower on the
            // PUMA-560).
            match (width, prismatic) {
                (0, false) => forward_body::<0, false>(args),
                (2 | 4, false) => forward_body::<4, false>(args),
                (6 | 8, false) => forward_body::<8, false>(args),
                (_, false) => forward_body::<FIRST_WIDTH, false>(args),
                (0, true) => forward_body::<0, true>(args),
                (2 | 4, true) => forward_body::<4, true>(args),
                (6 | 8, true) => forward_body::<8, true>(args),
                (_, true) => forward_body::<FIRST_WIDTH, true>(args),
            }
            if first {
                buf.own_f[i] = plain(&buf.f[i]);
            }
        }
        for i in (0..model.bodies.len()).rev() {
            // Width of body i's accumulated force: its own and its subtree's (the children,
            // later in the order, have raised it).
            let w = buf.sub[i];
            if let Some(p) = model.bodies[i].parent {
                buf.sub[p] = buf.sub[p].max(w);
            }
            if w == 0 && !first {
                // Plain values only, the first chunk's: tau_i and the force sent to the parent.
                buf.tau[i].eps = [0.0; FIRST_WIDTH];
                if let Some(p) = model.bodies[i].parent {
                    let (t, fp) = (&buf.trans_f[i], &mut buf.f[p]);
                    let parts = fp.angular.0.iter_mut().chain(&mut fp.linear.0);
                    for (o, x) in parts.zip(t.angular.0.iter().chain(&t.linear.0)) {
                        o.re += x;
                    }
                }
                continue;
            }
            let args = (model, &mut *buf, i, qd[i], qdd[i]);
            match (w, model.bodies[i].kind == JointKind::Prismatic) {
                (0, false) => backward_body::<0, false>(args),
                (2 | 4, false) => backward_body::<4, false>(args),
                (6 | 8, false) => backward_body::<8, false>(args),
                (_, false) => backward_body::<FIRST_WIDTH, false>(args),
                (0, true) => backward_body::<0, true>(args),
                (2 | 4, true) => backward_body::<4, true>(args),
                (6 | 8, true) => backward_body::<8, true>(args),
                (_, true) => backward_body::<FIRST_WIDTH, true>(args),
            }
        }
    }
}

/// Backward pass of body `i` on width `W` (the directions of its ancestors and its subtree;
/// the force's parts beyond are zero): `tau_i = S . f_i` plus the motor terms,
/// `f_p += pX_i^* f_i` on the parent's prefix `W`.
#[inline(always)]
fn backward_body<const W: usize, const PRISMATIC: bool>(
    (model, buf, i, qd, qdd): (&Model, &mut ChainBuffers, usize, f64, f64),
) {
    let b = &model.bodies[i];
    let (f_done, f_rest) = buf.f.split_at_mut(i);
    let fi = narrow_force::<W>(&f_rest[0]);
    let (s, c) = buf.rot[i];
    // `qd_i` follows `q_i` (inside the prefix `W` when `q_i` is a direction of the chunk).
    let qdi = OneHot::variable(qd, s.k.saturating_add(1)).to_dual::<W>();
    let motor = motor_torque(model, &b.actuator, qdi, qdd);
    // S . f with S = (z, 0) (revolute) or (0, z) (prismatic).
    let tau = if PRISMATIC {
        fi.linear.0[2] + motor
    } else {
        fi.angular.0[2] + motor
    };
    pad(&tau, &mut buf.tau[i]);
    let Some(p) = b.parent else { return };
    // The force in the parent's joint frame before the placement: `Rz f`, or
    // `(n + q z x l, l)`.
    let transmitted = if PRISMATIC {
        let [n0, n1, n2] = fi.angular.0;
        let [l0, l1, _] = fi.linear.0;
        // z x l = (-l_y, l_x, 0).
        Force {
            angular: Vec3([n0 - s.mul(l1), n1 + s.mul(l0), n2]),
            linear: fi.linear,
        }
    } else {
        Force {
            angular: rz(c, s, &fi.angular),
            linear: rz(c, s, &fi.linear),
        }
    };
    let t = model.xf[i].act_force(&transmitted);
    buf.trans_f[i] = plain(&t);
    let fp = &mut f_done[p];
    add_prefix6(&t.angular, &t.linear, &mut fp.angular, &mut fp.linear);
}

/// The inputs of [`forward_body`]: body inertia, placement, the joint's function of `q`
/// (`(sin q_i, cos q_i)`, or `(q_i, q_i)` for a prismatic joint), parent velocity and
/// acceleration, `qd` (one-hot), `qdd`, outputs.
type BodyArgs<'a> = (
    &'a CentralInertia,
    &'a ConstXf,
    (OneHot, OneHot),
    &'a Motion<Tangent>,
    &'a Motion<Tangent>,
    OneHot,
    f64,
    Out<'a>,
);

/// Where body `i`'s forward-pass results go (full width, zero-padded).
struct Out<'a> {
    v: &'a mut Motion<Tangent>,
    a: &'a mut Motion<Tangent>,
    f: &'a mut Force<Tangent>,
}

type D<const W: usize> = Dual<f64, W>;

/// Forward pass of one body on width `W` (parent quantities narrowed from the full width):
/// revolute `v = Rz^T X^-1 v_p + z qd`, `a = Rz^T X^-1 a_p + z qdd + v x z qd` (angular `z`);
/// prismatic the same with the translation `q z` for `Rz` and `z` in the linear part;
/// `f = I a + v x* I v`.
#[inline(always)]
fn forward_body<const W: usize, const PRISMATIC: bool>(
    (y, xf, (s, c), vp, ap, qd, qdd, out): BodyArgs<'_>,
) {
    let vp = act_inv_narrow::<W>(xf, vp);
    let ap = act_inv_narrow::<W>(xf, ap);
    let (v, a) = if !PRISMATIC {
        let mut v = Motion::new(rz_t(c, s, &vp.angular), rz_t(c, s, &vp.linear));
        v.angular.0[2] = qd.add_to(v.angular.0[2]);
        let mut a = Motion::new(rz_t(c, s, &ap.angular), rz_t(c, s, &ap.linear));
        a.angular.0[2].re += qdd;
        // v x (z qd) = (w x z, u x z) qd, with w x z = (w_y, -w_x, 0).
        a.angular.0[0] += qd.mul(v.angular.0[1]);
        a.angular.0[1] -= qd.mul(v.angular.0[0]);
        a.linear.0[0] += qd.mul(v.linear.0[1]);
        a.linear.0[1] -= qd.mul(v.linear.0[0]);
        (v, a)
    } else {
        let x = s;
        let mut v = translate_inv(x, &vp);
        v.linear.0[2] = qd.add_to(v.linear.0[2]);
        let mut a = translate_inv(x, &ap);
        a.linear.0[2].re += qdd;
        // v x (0, z qd) = (0, w x z qd).
        a.linear.0[0] += qd.mul(v.angular.0[1]);
        a.linear.0[1] -= qd.mul(v.angular.0[0]);
        (v, a)
    };
    let f = body_force(y, &v, &a);
    pad6(&v.angular, &v.linear, &mut out.v.angular, &mut out.v.linear);
    pad6(&a.angular, &a.linear, &mut out.a.angular, &mut out.a.linear);
    pad6(&f.angular, &f.linear, &mut out.f.angular, &mut out.f.linear);
}

/// A motion through the inverse of the translation `x z`: `w' = w`, `u' = u - x z x w`, with
/// `z x w = (-w_y, w_x, 0)`.
#[inline(always)]
fn translate_inv<const W: usize>(x: OneHot, m: &Motion<D<W>>) -> Motion<D<W>> {
    let w = m.angular;
    let [u0, u1, u2] = m.linear.0;
    Motion::new(w, Vec3([u0 + x.mul(w.0[1]), u1 - x.mul(w.0[0]), u2]))
}

/// `f = I a + v x* I v`, evaluated about the centre of mass `c`: there `I = diag(I_c, m)`, the
/// twist is `(w, u_c)` with `u_c = u - c x w` (likewise `a_c`), and the linear momentum's term
/// `u_c x m u_c` vanishes, so `f_c = (I_c alpha + w x I_c w, m (a_c + w x u_c))`, moved back to
/// the origin as `(n_c + c x f, f)`: two cross products of duals instead of the origin form's
/// three (`I v` and `v x* I v` at the origin; BENCHMARKS.md, "Forces about the centre of mass").
#[inline(always)]
fn body_force<const W: usize>(
    y: &CentralInertia,
    v: &Motion<D<W>>,
    a: &Motion<D<W>>,
) -> Force<D<W>> {
    let c = &y.com;
    let w = &v.angular;
    let alpha = &a.angular;
    let u_c = v.linear - c.cross_s(w);
    let a_c = a.linear - c.cross_s(alpha);
    let iw = y.rot_com.mul_vec_s(w);
    let n = y.rot_com.mul_vec_s(alpha) + w.cross_r(&iw);
    let f = Vec3((a_c + w.cross_r(&u_c)).0.map(|x| x.mul_f64(y.mass)));
    Force::new(n + c.cross_s(&f), f)
}

/// `Rz v` with one-hot `cos`, `sin`.
#[inline(always)]
fn rz<const W: usize>(c: OneHot, s: OneHot, v: &Vec3<D<W>>) -> Vec3<D<W>> {
    let [x, y, z] = &v.0;
    let (x, y) = c.rotate(s.neg(), x, y);
    Vec3([x, y, *z])
}

/// `Rz^T v` with one-hot `cos`, `sin`.
#[inline(always)]
fn rz_t<const W: usize>(c: OneHot, s: OneHot, v: &Vec3<D<W>>) -> Vec3<D<W>> {
    let [x, y, z] = &v.0;
    let (x, y) = c.rotate(s, x, y);
    Vec3([x, y, *z])
}

/// The parent's motion `m` in the joint frame before the joint rotation, `X^-1 m`, narrowed to
/// `W`; for a signed-permutation placement gathered from `m` in place (no permuted copy).
#[inline(always)]
fn act_inv_narrow<const W: usize>(xf: &ConstXf, m: &Motion<Tangent>) -> Motion<D<W>> {
    match xf.tr_gather() {
        Some(g) => g.act_inv_motion(m, narrow::<W>),
        None => xf.act_inv_motion(&narrow_motion::<W>(m)),
    }
}

/// The first `W` directions (the rest are zero by the chain structure).
#[inline(always)]
fn narrow<const W: usize>(x: &Tangent) -> D<W> {
    let mut eps = [0.0; W];
    eps.copy_from_slice(&x.eps[..W]);
    Dual::new(x.re, eps)
}

#[inline(always)]
fn narrow3<const W: usize>(v: &Vec3<Tangent>) -> Vec3<D<W>> {
    Vec3(v.0.each_ref().map(narrow))
}

#[inline(always)]
fn narrow_motion<const W: usize>(m: &Motion<Tangent>) -> Motion<D<W>> {
    Motion::new(narrow3(&m.angular), narrow3(&m.linear))
}

#[inline(always)]
fn narrow_force<const W: usize>(f: &Force<Tangent>) -> Force<D<W>> {
    Force::new(narrow3(&f.angular), narrow3(&f.linear))
}

/// The plain values of a dual force.
#[inline(always)]
fn plain<const W: usize>(f: &Force<D<W>>) -> Force<f64> {
    Force::new(
        Vec3(f.angular.0.map(|x| x.re)),
        Vec3(f.linear.0.map(|x| x.re)),
    )
}

/// Plain values as duals with zero derivatives.
#[inline(always)]
fn constant3(v: &Vec3<f64>) -> Vec3<Tangent> {
    Vec3(v.0.map(Tangent::constant))
}

/// `out += x` on the prefix `W` (the parts beyond are zero in `x`).
#[inline(always)]
fn add_prefix6<const W: usize>(
    x: &Vec3<D<W>>,
    y: &Vec3<D<W>>,
    ox: &mut Vec3<Tangent>,
    oy: &mut Vec3<Tangent>,
) {
    for (xs, os) in [(x, ox), (y, oy)] {
        for (a, o) in xs.0.iter().zip(os.0.iter_mut()) {
            o.re += a.re;
            for (e, oe) in a.eps.iter().zip(&mut o.eps[..W]) {
                *oe += e;
            }
        }
    }
}

#[inline(always)]
fn zero_eps(x: &mut Vec3<Tangent>, y: &mut Vec3<Tangent>) {
    for e in x.0.iter_mut().chain(y.0.iter_mut()) {
        e.eps = [0.0; FIRST_WIDTH];
    }
}

/// Stores `x` zero-padded to the full width.
#[inline(always)]
fn pad<const W: usize>(x: &D<W>, out: &mut Tangent) {
    out.re = x.re;
    out.eps[..W].copy_from_slice(&x.eps);
    out.eps[W..].fill(0.0);
}

#[inline(always)]
fn pad6<const W: usize>(
    x: &Vec3<D<W>>,
    y: &Vec3<D<W>>,
    ox: &mut Vec3<Tangent>,
    oy: &mut Vec3<Tangent>,
) {
    for k in 0..3 {
        pad(&x.0[k], &mut ox.0[k]);
        pad(&y.0[k], &mut oy.0[k]);
    }
}

#[cfg(test)]
mod tests {
    use super::{CHUNK_JOINTS, OneHot, chunk_plan};
    use crate::model::test_trees::{from_parents, torso_two_arms_head};

    fn joints(parents: &[Option<usize>]) -> Vec<Vec<usize>> {
        let m = from_parents(parents);
        let chunks = chunk_plan(m.bodies());
        assert_eq!(m.chunks, chunks);
        // Every joint in one chunk, at its direction; the others without one.
        let mut seen = vec![0; parents.len()];
        for c in &chunks {
            assert!(!c.joints.is_empty() && c.joints.len() <= CHUNK_JOINTS);
            assert!(c.joints.windows(2).all(|w| w[0] < w[1]));
            for (i, &d) in c.dir.iter().enumerate() {
                match c.joints.iter().position(|&j| j == i) {
                    Some(p) => assert_eq!(d, 2 * p),
                    None => assert_eq!(d, OneHot::NONE),
                }
            }
            for &j in &c.joints {
                seen[j] += 1;
            }
        }
        assert!(seen.iter().all(|&s| s == 1));
        chunks.into_iter().map(|c| c.joints).collect()
    }

    fn chain(n: usize) -> Vec<Option<usize>> {
        (0..n).map(|i| i.checked_sub(1)).collect()
    }

    /// Chains are cut every six joints; a tree along its paths, the short branches merged.
    #[test]
    fn chunks_follow_the_paths() {
        assert_eq!(joints(&chain(6)), [(0..6).collect::<Vec<_>>()]);
        assert_eq!(
            joints(&chain(14)),
            [(0..6).collect(), (6..12).collect(), vec![12, 13]]
        );
        // An arm with two fingers on its hand (the Panda): the hand's joint with both.
        let mut panda = chain(7);
        panda.extend([Some(6), Some(6)]);
        assert_eq!(joints(&panda), [(0..6).collect(), vec![6, 7, 8]]);
        // A torso with two 7-joint arms with a finger each and a 2-joint head: no chunk runs
        // along two arms; the second arm's hand and finger share one with the head.
        assert_eq!(
            joints(&torso_two_arms_head()),
            [
                (0..6).collect::<Vec<_>>(),
                vec![6, 7, 8],
                (9..15).collect(),
                vec![15, 16, 17, 18],
            ]
        );
    }
}
