//! The second-order pass for any tree of revolute and prismatic joints (every model whose
//! bodies have a centre of mass): `tau(q, qd, qdd)` on the symmetric second-order Taylor number
//! [`Taylor2`] over the directions `(q_j, qd_j)` of a set of up to [`PASS_JOINTS`] "active"
//! joints per pass, giving the Hessian blocks of every `tau_i` in those joints.
//!
//! The passes follow the tree ([`plan`]):
//! * `d2 tau_i / dz_j dz_k` is zero unless `j` and `k` lie on one root-to-leaf path: the
//!   force a branch sends to a common ancestor depends on that branch's joints (and its
//!   ancestors') only, so two arms on a torso have no cross terms. Every pair of joints on a
//!   path is covered by one pass: the path itself when it has at most [`PASS_JOINTS`] joints,
//!   else the pairs of its chunks of `PASS_JOINTS / 2`; passes whose union fits are merged.
//! * Active joints are numbered in body order (`q_j -> 2 p`, `qd_j -> 2 p + 1` for the `p`-th;
//!   a root whose coordinate is cyclic has `qd` only, see [`plan`], and the later ones shift
//!   by one), so body `i`'s forward quantities, which depend on its ancestors' and its own joints only,
//!   lie in a prefix of the directions: up to its deepest active ancestor-or-self (`fw`); its
//!   accumulated force in the prefix that also covers its subtree (`bw`). Each body runs on
//!   `Taylor2<W, ..>` of that width rounded up to a built width (`built_width`; 0 = plain values: a body no
//!   active joint affects), in place in full-width buffers whose parts beyond the prefix are
//!   kept zero.
//! * A side subtree (no active joint in it or above its root but the root's active
//!   ancestors: the other arm, the head) reaches the active joints only through its force on
//!   its parent, a function of those ancestors' directions: computed in the first pass that
//!   has them on the same directions and added in the later ones ([`Mode`]).
//! * Joint functions of `q_i` (`cos`, `sin`, the prismatic offset) and `qd_i` are [`OneHot2`]
//!   numbers: one gradient and one Hessian entry, on a run-time direction.
//!
//! Motor terms depend on `qd_i` alone: their only second derivative, the friction curvature
//! `d2 tau_i / dqd_i^2`, is added once after the passes. The recursion is that of
//! [`crate::algorithm::rnea`] with the joint axis `+z` (`Model::finish` aligns every joint
//! frame): revolute `v = Rz^T X^-1 v_p + z qd`, prismatic `v = T(-q z) X^-1 v_p + (0, z) qd`,
//! `a` likewise with `v x S qd`, `f = I a + v x* I v`, `tau = S . f`, `f_p += X J f`; every
//! derivative is that of the arithmetic rules of `Taylor2`, nothing written by hand.

use super::chain_pass2::{
    OneHot2, Scratch, Sv, act_inv_motion, base_acceleration, body_force, q0_is_cyclic, row2,
    set_lin_on,
};
use super::motor::motor_torque;
use super::types::SecondOrder;
use crate::model::{Body, JointKind, Model};
use crate::spatial::{CentralInertia, Placement};
use dual::{Dual, Taylor2, tri};

/// Most joints whose directions one pass carries.
pub(crate) const PASS_JOINTS: usize = 10;
/// The full width of a pass: two directions per active joint.
const FW: usize = 2 * PASS_JOINTS;
/// The packed Hessian length of the full width.
const FH: usize = FW * (FW + 1) / 2;
/// No direction in this pass.
const NONE: usize = usize::MAX;

/// One pass of the plan: its active joints (in body order) and, per body, the directions of
/// `q_i` and `qd_i` ([`NONE`] if inactive; `q_i` has none where it is cyclic, see [`plan`]),
/// the forward width `fw` (its ancestors' and its own directions) and the backward width `bw`
/// (also its subtree's).
#[derive(Clone, Debug, PartialEq, Hash)]
pub(crate) struct Pass {
    /// `(joint, direction of q, direction of qd)` of the active joints, directions increasing.
    joints: Vec<(usize, usize, usize)>,
    dq: Vec<usize>,
    dqd: Vec<usize>,
    fw: Vec<usize>,
    bw: Vec<usize>,
    mode: Vec<Mode>,
}

/// What a pass does with a body. A side subtree (no active joint in it or above its root
/// except the active ancestors of the root) sends its parent a force that depends on those
/// ancestors' directions only: where an earlier pass of the same call had the same ancestors
/// on the same directions, that force is the same, kept from that pass ([`TreeBuffers::side`]),
/// and the subtree is not run again (its own Hessian entries in those directions are written
/// by the earlier pass).
#[derive(Clone, Copy, Debug, PartialEq, Hash)]
enum Mode {
    /// Forward and backward as usual.
    Run,
    /// A side root whose force a later pass reuses: run, and its force on the parent kept.
    Record,
    /// A side root whose force an earlier pass kept: added to the parent, nothing run.
    Reuse,
    /// In a reused side subtree, or in a tree without active joints: not run.
    Skip,
}

/// A model's passes and a fingerprint of them: the entries of the tensors the passes write
/// depend on the plan only, so a call after another plan's (or another kernel's, which write
/// other entries) zeroes the tensors first ([`SecondWriter`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Plan {
    pub(crate) passes: Vec<Pass>,
    pub(crate) id: u64,
}

/// Who wrote the second-order tensors last: the tree passes of the plan with this id, or
/// another kernel (`None`).
pub(crate) type SecondWriter = Option<u64>;

/// The [`Plan`] of `model` (see [`passes`]). The coordinate of a root joint is cyclic (no
/// body-frame quantity depends on it, so every part along it is exactly zero) when the joint
/// is prismatic (a translation leaves the base's pure linear acceleration as it is) or
/// revolute about the direction of gravity (see `chain_pass2::q0_is_cyclic`, the floor-mounted
/// arm's vertical first joint): its pass directions are `qd` alone.
pub(crate) fn plan(model: &Model) -> Plan {
    use std::hash::{Hash, Hasher};
    let cyclic: Vec<bool> = model
        .bodies
        .iter()
        .zip(&model.placements)
        .map(|(b, xf)| {
            b.parent.is_none()
                && match b.kind {
                    JointKind::Prismatic => true,
                    JointKind::Revolute => q0_is_cyclic(&base_acceleration(xf, &model.gravity.0)),
                }
        })
        .collect();
    let passes = passes(&model.bodies, &cyclic);
    let mut h = std::collections::hash_map::DefaultHasher::new();
    (model.bodies.len(), &passes).hash(&mut h);
    Plan {
        passes,
        id: h.finish(),
    }
}

/// The passes that cover every pair of joints on a common root-to-leaf path (see the module
/// doc), for bodies in topological order; `cyclic` joints get no `q` direction.
fn passes(bodies: &[Body], cyclic: &[bool]) -> Vec<Pass> {
    let n = bodies.len();
    let mut has_child = vec![false; n];
    for p in bodies.iter().filter_map(|b| b.parent) {
        has_child[p] = true;
    }
    let mut sets: Vec<Vec<usize>> = Vec::new();
    for leaf in (0..n).filter(|&i| !has_child[i]) {
        let mut path = Vec::new();
        let mut at = Some(leaf);
        while let Some(i) = at {
            path.push(i);
            at = bodies[i].parent;
        }
        path.reverse();
        if path.len() <= PASS_JOINTS {
            sets.push(path);
        } else {
            let chunks: Vec<&[usize]> = path.chunks(PASS_JOINTS / 2).collect();
            for (a, ca) in chunks.iter().enumerate() {
                for cb in &chunks[a + 1..] {
                    sets.push([*ca, *cb].concat());
                }
            }
        }
    }
    // Merge any two sets whose union fits in one pass (a subset always does), first fit.
    'merge: loop {
        for a in 0..sets.len() {
            for b in a + 1..sets.len() {
                let mut u = [sets[a].as_slice(), sets[b].as_slice()].concat();
                u.sort_unstable();
                u.dedup();
                if u.len() <= PASS_JOINTS {
                    sets[a] = u;
                    sets.swap_remove(b);
                    continue 'merge;
                }
            }
        }
        break;
    }
    let mut passes: Vec<Pass> = sets
        .into_iter()
        .map(|mut joints| {
            joints.sort_unstable();
            let (mut dq, mut dqd) = (vec![NONE; n], vec![NONE; n]);
            let mut next = 0;
            let joints: Vec<_> = joints
                .into_iter()
                .map(|j| {
                    if !cyclic[j] {
                        dq[j] = next;
                        next += 1;
                    }
                    dqd[j] = next;
                    next += 1;
                    (j, dq[j], dqd[j])
                })
                .collect();
            let mut fw = vec![0; n];
            for (i, b) in bodies.iter().enumerate() {
                let inherited = b.parent.map_or(0, |p| fw[p]);
                fw[i] = if dqd[i] == NONE {
                    inherited
                } else {
                    dqd[i] + 1
                };
            }
            let mut bw = fw.clone();
            for i in (0..n).rev() {
                if let Some(p) = bodies[i].parent {
                    bw[p] = bw[p].max(bw[i]);
                }
            }
            let round = |w: &mut usize| *w = built_width(*w);
            fw.iter_mut().chain(bw.iter_mut()).for_each(round);
            Pass {
                joints,
                dq,
                dqd,
                fw,
                bw,
                mode: vec![Mode::Run; n],
            }
        })
        .collect();
    side_modes(bodies, &mut passes);
    passes
}

/// The active `(joint, direction)` pairs above a side root: equal keys, equal forces.
type SideKey = Vec<(usize, usize)>;

/// The [`Mode`] of every body in every pass: side roots keyed by the active directions of
/// their ancestors, `(joint, direction)` pairs; the first pass with a key records, the later
/// ones with the same key reuse. A body with two keys (in different passes) is run as usual
/// in all but the first.
fn side_modes(bodies: &[Body], passes: &mut [Pass]) {
    let n = bodies.len();
    // Per body, the key of the pass that recorded it and that pass's index.
    let mut kept: Vec<Option<(SideKey, usize)>> = vec![None; n];
    for pi in 0..passes.len() {
        let pass = &passes[pi];
        // Ancestors-or-self of an active joint (the bodies whose subtree has one).
        let mut on_path = vec![false; n];
        for i in (0..n).rev() {
            if pass.dqd[i] != NONE {
                on_path[i] = true;
            }
            if on_path[i]
                && let Some(p) = bodies[i].parent
            {
                on_path[p] = true;
            }
        }
        let mut mode = vec![Mode::Run; n];
        for i in 0..n {
            if on_path[i] {
                continue;
            }
            match bodies[i].parent {
                // Inside a side subtree: as its root (below).
                Some(p) if !on_path[p] => {}
                // A root without active joints below: nothing active sees it.
                None => mode[i] = Mode::Skip,
                Some(_) => {
                    let mut key = Vec::new();
                    let mut at = bodies[i].parent;
                    while let Some(a) = at {
                        if pass.dqd[a] != NONE {
                            key.push((a, pass.dqd[a]));
                        }
                        at = bodies[a].parent;
                    }
                    match &kept[i] {
                        None => kept[i] = Some((key, pi)),
                        Some((k, _)) if *k == key => mode[i] = Mode::Reuse,
                        Some(_) => {}
                    }
                }
            }
        }
        // Below a reused root (parents come first, so one sweep in body order).
        for i in 0..n {
            if let Some(p) = bodies[i].parent
                && matches!(mode[p], Mode::Reuse | Mode::Skip)
                && !on_path[i]
            {
                mode[i] = Mode::Skip;
            }
        }
        passes[pi].mode = mode;
    }
    // The recording passes: those whose key a later pass reuses.
    for i in 0..n {
        let Some((_, first)) = kept[i] else { continue };
        if passes[first + 1..].iter().any(|p| p.mode[i] == Mode::Reuse) {
            passes[first].mode[i] = Mode::Record;
        }
    }
}

/// A [`Scratch`] per width of the pass's code: the prefixes rounded up to multiples of 4
/// ([`built_width`]).
#[derive(Clone, Debug)]
struct Scratches {
    s0: Scratch<0, 0>,
    s4: Scratch<4, 10>,
    s8: Scratch<8, 36>,
    s12: Scratch<12, 78>,
    s13: Scratch<13, 91>,
    s14: Scratch<14, 105>,
    s16: Scratch<16, 136>,
    s17: Scratch<17, 153>,
    s18: Scratch<18, 171>,
    s20: Scratch<FW, FH>,
}

/// The widths the body code is built for are multiples of this: half the builds of every
/// even width (the same arithmetic on the zero parts in between; the build time of eleven
/// widths, each for two instruction sets, was minutes)...
const WIDTH_STEP: usize = 4;

/// ... and 13, 14, 17 and 18, the widths of 7- and 9-joint paths with and without a cyclic
/// root (a 7-joint arm; with two fingers, or on a torso with one): the widest bodies dominate a
/// pass, and rounding them up would carry 15-30 % more Hessian parts.
fn built_width(w: usize) -> usize {
    if matches!(w, 13 | 14 | 17 | 18) {
        w
    } else {
        w.div_ceil(WIDTH_STEP) * WIDTH_STEP
    }
}

/// `$f::<W, H>($args.., scratch of width W)` for the run-time width `$w` (one of
/// [`built_width`]).
macro_rules! by_width {
    ($w:expr, $s:expr, $f:ident($($arg:expr),*)) => {
        match $w {
            0 => $f::<0, 0>($($arg,)* &mut $s.s0),
            4 => $f::<4, 10>($($arg,)* &mut $s.s4),
            8 => $f::<8, 36>($($arg,)* &mut $s.s8),
            12 => $f::<12, 78>($($arg,)* &mut $s.s12),
            13 => $f::<13, 91>($($arg,)* &mut $s.s13),
            14 => $f::<14, 105>($($arg,)* &mut $s.s14),
            16 => $f::<16, 136>($($arg,)* &mut $s.s16),
            17 => $f::<17, 153>($($arg,)* &mut $s.s17),
            18 => $f::<18, 171>($($arg,)* &mut $s.s18),
            _ => $f::<FW, FH>($($arg,)* &mut $s.s20),
        }
    };
}

/// Per-pass state: every body's `v`, `a`, `f` at the full width, zero beyond what the pass
/// wrote (`hi_*`: the widest prefix that may hold nonzero parts).
#[derive(Clone, Debug)]
pub(crate) struct TreeBuffers {
    v: Vec<Sv<FW, FH>>,
    a: Vec<Sv<FW, FH>>,
    f: Vec<Sv<FW, FH>>,
    hi_va: Vec<usize>,
    hi_f: Vec<usize>,
    /// A side root's force on its parent, kept for later passes ([`Mode::Record`]).
    side: Vec<Sv<FW, FH>>,
    /// `(sin q_i, cos q_i)` (revolute) or `(q_i, q_i)` (prismatic).
    rot: Vec<(OneHot2, OneHot2)>,
    scratch: Box<Scratches>,
}

impl TreeBuffers {
    pub(crate) fn new(n: usize) -> Self {
        let z = [Taylor2::constant(0.0); 6];
        let (s, c) = OneHot2::sin_cos(0.0);
        TreeBuffers {
            v: vec![z; n],
            a: vec![z; n],
            f: vec![z; n],
            hi_va: vec![0; n],
            hi_f: vec![0; n],
            side: vec![z; n],
            rot: vec![(s, c); n],
            scratch: Box::new(Scratches {
                s0: Scratch::new(),
                s4: Scratch::new(),
                s8: Scratch::new(),
                s12: Scratch::new(),
                s13: Scratch::new(),
                s14: Scratch::new(),
                s16: Scratch::new(),
                s17: Scratch::new(),
                s18: Scratch::new(),
                s20: Scratch::new(),
            }),
        }
    }
}

/// The tensors' row-major storage, written by the passes.
struct Out<'a> {
    n: usize,
    qq: &'a mut [f64],
    qv: &'a mut [f64],
    vv: &'a mut [f64],
    /// The sum of `x * 0` over the stored entries: zero if all are finite, NaN otherwise (an
    /// output screen fused into the stores, instead of a sweep over all `3 n^3` entries).
    screen: f64,
}

simd::dispatched! {
    /// The four tensors of [`SecondOrder`] at `(q, qd, qdd)` by the passes of `plan` (see the
    /// module doc), armature and friction included; whether every entry is finite. Requires
    /// `Kernel::second` is `Tree` (`Model::kernel`). Entries no pass writes are zero by the
    /// tree's structure: `so` is zeroed first unless `writer` says this plan wrote it last.
    /// Built for each instruction set, run in the CPU's best ([`simd`]).
    pub(crate) fn tree_rnea2['a][](
        model: &'a Model,
        plan: &'a Plan,
        buf: &'a mut TreeBuffers,
        q: &'a [f64],
        qd: &'a [f64],
        qdd: &'a [f64],
        so: &'a mut SecondOrder,
        writer: &'a mut SecondWriter,
    ) -> bool {
        if *writer != Some(plan.id) {
            for t in [&mut so.d2tau_dq2, &mut so.d2tau_dq_dqd, &mut so.d2tau_dqd2, &mut so.dm_dq] {
                t.as_mut_slice().fill(0.0);
            }
            *writer = Some(plan.id);
        }
        let n = model.bodies.len();
        for (i, b) in model.bodies.iter().enumerate() {
            buf.rot[i] = match b.kind {
                JointKind::Revolute => OneHot2::sin_cos(b.joint_angle(q[i])),
                JointKind::Prismatic => (OneHot2::variable(q[i]), OneHot2::variable(q[i])),
            };
        }
        let mut out = Out {
            n,
            qq: so.d2tau_dq2.as_mut_slice(),
            qv: so.d2tau_dq_dqd.as_mut_slice(),
            vv: so.d2tau_dqd2.as_mut_slice(),
            screen: 0.0,
        };
        let central = model.central.as_deref().unwrap_or_default();
        for pass in &plan.passes {
            for i in 0..n {
                if matches!(pass.mode[i], Mode::Reuse | Mode::Skip) {
                    continue;
                }
                let o = Forward {
                    model,
                    i,
                    k: pass.dq[i],
                    kd: pass.dqd[i],
                    qd: qd[i],
                    qdd: qdd[i],
                    inertia: &central[i],
                    rot: buf.rot[i],
                };
                let bufs = Buffers {
                    v: &mut buf.v,
                    a: &mut buf.a,
                    f: &mut buf.f,
                    hi_va: &mut buf.hi_va,
                    hi_f: &mut buf.hi_f,
                };
                by_width!(pass.fw[i], buf.scratch, forward_body(o, bufs, pass.bw[i]));
            }
            for i in (0..n).rev() {
                let side = match pass.mode[i] {
                    Mode::Skip => continue,
                    Mode::Reuse => {
                        if let Some(p) = model.bodies[i].parent {
                            let kept = &buf.side[i];
                            by_width!(pass.bw[i], buf.scratch, add_kept(kept, &mut buf.f[p]));
                        }
                        continue;
                    }
                    Mode::Record => Some(&mut buf.side[i]),
                    Mode::Run => None,
                };
                let o = Backward {
                    model,
                    i,
                    k: pass.dq[i],
                    rot: buf.rot[i],
                    joints: &pass.joints,
                };
                by_width!(pass.bw[i], buf.scratch, backward_body(o, &mut buf.f, side, &mut out));
            }
        }
        let screen = out.screen;
        finish(model, qd, qdd, so, screen)
    }
}

/// `dM / dq` from the rigid body's `d2 tau / dqd2` by the Christoffel identity (see
/// `second::chain_tensors`), then the motors' curvature on the diagonal of `d2 tau / dqd2`;
/// whether every entry is finite, given `screen` of the stored ones ([`Out::screen`]; the
/// others are zero, and `dM / dq` is a mean of finite `vv` entries where they are).
fn finish(model: &Model, qd: &[f64], qdd: &[f64], so: &mut SecondOrder, mut screen: f64) -> bool {
    let n = model.bodies.len();
    let vv = so.d2tau_dqd2.as_mut_slice();
    let dm = so.dm_dq.as_mut_slice();
    // `dM / dq_k` is symmetric in `(i, j)`: the rows `j >= i`, each copied to `(j, i)`. Halves
    // first, so that finite entries give a finite mean (the output check reads `vv` only).
    for i in 0..n {
        for j in i..n {
            let (ij, ji) = ((i * n + j) * n, (j * n + i) * n);
            let row = dm[ij..ij + n].iter_mut();
            for ((d, x), y) in row.zip(&vv[ij..ij + n]).zip(&vv[ji..ji + n]) {
                *d = 0.5 * x + 0.5 * y;
            }
            if j > i {
                dm.copy_within(ij..ij + n, ji);
            }
        }
    }
    for (i, b) in model.bodies.iter().enumerate() {
        let x = Dual::new(Dual::variable(qd[i], 0), [Dual::constant(1.0)]);
        let m: Dual<Dual<f64, 1>, 1> = motor_torque(model, &b.actuator, x, qdd[i]);
        let d = &mut vv[(i * n + i) * n + i];
        *d += m.eps[0].eps[0];
        screen += *d * 0.0;
    }
    screen == 0.0
}

/// Body `i`'s inputs in the forward pass.
struct Forward<'a> {
    model: &'a Model,
    i: usize,
    /// Directions of `q_i` and `qd_i` ([`NONE`] if inactive, or `q_i` cyclic).
    k: usize,
    kd: usize,
    qd: f64,
    qdd: f64,
    inertia: &'a CentralInertia,
    rot: (OneHot2, OneHot2),
}

/// Every body's full-width buffers and the prefixes that may be nonzero.
struct Buffers<'a> {
    v: &'a mut [Sv<FW, FH>],
    a: &'a mut [Sv<FW, FH>],
    f: &'a mut [Sv<FW, FH>],
    hi_va: &'a mut [usize],
    hi_f: &'a mut [usize],
}

/// Zeroes the parts of `x` between the prefix `W` and the prefix `hi` (a part a wider
/// reader would otherwise see from an earlier pass).
#[inline(always)]
fn zero_beyond<const W: usize, const H: usize>(x: &mut Sv<FW, FH>, hi: usize) {
    if hi > W {
        for c in x {
            c.grad[W..hi].fill(0.0);
            c.hess[H..tri(0, hi)].fill(0.0);
        }
    }
}

/// Forward pass of body `i` on width `W`: `v`, `a` (written to the buffers for its children)
/// and its own force `f`, written with zeros up to `bw` for the subtree's sums.
#[inline(always)]
fn forward_body<const W: usize, const H: usize>(
    o: Forward<'_>,
    bufs: Buffers<'_>,
    bw: usize,
    s: &mut Scratch<W, H>,
) {
    let Forward {
        model,
        i,
        k,
        kd,
        qd,
        qdd,
        inertia,
        rot: (sn, c),
    } = o;
    let b = &model.bodies[i];
    let xf: &Placement = &model.placements[i];
    let Scratch { v, a, hv, f } = s;
    match b.parent {
        Some(p) => {
            act_inv_motion(xf, &bufs.v[p], v);
            act_inv_motion(xf, &bufs.a[p], a);
        }
        None => {
            // The base: at rest, accelerating by -g (gravity as a base acceleration).
            let base = base_acceleration(xf, &model.gravity.0);
            for r in 0..3 {
                v[r].set_constant(0.0);
                v[3 + r].set_constant(0.0);
                a[r].set_constant(0.0);
                a[3 + r].set_constant(base[r]);
            }
        }
    }
    let qdk = OneHot2::variable(qd);
    let nqdk = qdk.neg();
    match b.kind {
        JointKind::Revolute => {
            // Rz^T x = (c x0 + s x1, c x1 - s x0, x2), in place.
            for m in [&mut *v, &mut *a] {
                let (x0, rest) = m.split_at_mut(1);
                c.rotate_pair::<W, H>(sn, k, &mut x0[0], &mut rest[0]);
                let (x3, rest) = m[3..].split_at_mut(1);
                c.rotate_pair::<W, H>(sn, k, &mut x3[0], &mut rest[0]);
            }
            // + z qd_i; a: + z qdd_i + v x (z qd) = (w x z, u x z) qd, w x z = (w_y, -w_x, 0).
            v[2].re += qd;
            if kd < W {
                v[2].grad[kd] += 1.0;
            }
            a[2].re += qdd;
            qdk.add_mul_to_dir::<W, H>(kd, &v[1], &mut a[0]);
            nqdk.add_mul_to_dir::<W, H>(kd, &v[0], &mut a[1]);
            qdk.add_mul_to_dir::<W, H>(kd, &v[4], &mut a[3]);
            nqdk.add_mul_to_dir::<W, H>(kd, &v[3], &mut a[4]);
        }
        JointKind::Prismatic => {
            // The inverse translation by x = q_i along z: u += x (w_y, -w_x, 0).
            let x = sn;
            let nx = x.neg();
            for m in [&mut *v, &mut *a] {
                let (w, u) = m.split_at_mut(3);
                x.add_mul_to_dir::<W, H>(k, &w[1], &mut u[0]);
                nx.add_mul_to_dir::<W, H>(k, &w[0], &mut u[1]);
            }
            // + (0, z) qd_i; a: + (0, z) qdd_i + v x (0, z qd) = (0, w x z qd).
            v[5].re += qd;
            if kd < W {
                v[5].grad[kd] += 1.0;
            }
            a[5].re += qdd;
            qdk.add_mul_to_dir::<W, H>(kd, &v[1], &mut a[3]);
            nqdk.add_mul_to_dir::<W, H>(kd, &v[0], &mut a[4]);
        }
    }
    body_force(inertia, v, a, hv, f);
    // v, a for the children (read through the prefix of their own, wider or equal, width).
    let next_is_child = model.bodies.get(i + 1).is_some_and(|c| c.parent == Some(i));
    if next_is_child || model.has_other_child[i] {
        let (vo, ao) = (&mut bufs.v[i], &mut bufs.a[i]);
        zero_beyond::<W, H>(vo, bufs.hi_va[i]);
        zero_beyond::<W, H>(ao, bufs.hi_va[i]);
        for r in 0..6 {
            v[r].copy_into_prefix(&mut vo[r]);
            a[r].copy_into_prefix(&mut ao[r]);
        }
        bufs.hi_va[i] = W;
    }
    let fo = &mut bufs.f[i];
    zero_beyond::<W, H>(fo, bufs.hi_f[i]);
    for r in 0..6 {
        f[r].copy_into_prefix(&mut fo[r]);
    }
    // The children add their forces on widths up to bw.
    bufs.hi_f[i] = bw;
}

/// Body `i`'s inputs in the backward pass.
struct Backward<'a> {
    model: &'a Model,
    i: usize,
    k: usize,
    rot: (OneHot2, OneHot2),
    joints: &'a [(usize, usize, usize)],
}

/// Backward pass of body `i` on width `W` (its subtree's and ancestors' directions), in place
/// on the prefix `W` of its full-width buffer (zero beyond it, see [`TreeBuffers`]): the
/// Hessian of `tau_i = S . f_i` into the tensors, then `f_p += X J f_i` with `J = Rz`
/// (revolute) or the translation `q z` (prismatic: `n += q z x l`); `f_i` is not read again
/// in this pass. A side root's `X J f_i` is kept in `side` and added from there.
#[inline(always)]
fn backward_body<const W: usize, const H: usize>(
    o: Backward<'_>,
    f: &mut [Sv<FW, FH>],
    side: Option<&mut Sv<FW, FH>>,
    out: &mut Out<'_>,
    s: &mut Scratch<W, H>,
) {
    let Backward {
        model,
        i,
        k,
        rot: (sn, c),
        joints,
    } = o;
    let b = &model.bodies[i];
    let (f_done, f_rest) = f.split_at_mut(i);
    let fi = &mut f_rest[0];
    let tau = match b.kind {
        JointKind::Revolute => &fi[2],
        JointKind::Prismatic => &fi[5],
    };
    let in_prefix = joints.partition_point(|&(_, _, d)| d < W);
    store_hessian(out, i, &joints[..in_prefix], tau);
    let Some(p) = b.parent else { return };
    match b.kind {
        JointKind::Revolute => {
            // Rz x = (c x0 - s x1, s x0 + c x1, x2), in place.
            let (n0, rest) = fi.split_at_mut(1);
            c.rotate_pair_on::<W, H, FW, FH>(sn.neg(), k, &mut n0[0], &mut rest[0]);
            let (l0, rest) = fi[3..].split_at_mut(1);
            c.rotate_pair_on::<W, H, FW, FH>(sn.neg(), k, &mut l0[0], &mut rest[0]);
        }
        JointKind::Prismatic => {
            // n += x z x l = x (-l_y, l_x, 0).
            let x = sn;
            let (nn, l) = fi.split_at_mut(3);
            x.neg()
                .add_mul_to_dir_on::<W, H, FW, FH>(k, &l[1], &mut nn[0]);
            x.add_mul_to_dir_on::<W, H, FW, FH>(k, &l[0], &mut nn[1]);
        }
    }
    // n_p += R n + [p]x R l, l_p += R l, on the prefix W of the parent's buffer.
    let xf = &model.placements[i];
    let nl = [&fi[0], &fi[1], &fi[2], &fi[3], &fi[4], &fi[5]];
    let zero = [[0.0; 3]; 3];
    let fp = &mut f_done[p];
    match side {
        None => {
            for r in 0..3 {
                set_lin_on::<true, W, H, FW, FH, FW, FH>(&mut fp[r], row2(&xf.r, &xf.px_r, r), nl);
                set_lin_on::<true, W, H, FW, FH, FW, FH>(&mut fp[3 + r], row2(&zero, &xf.r, r), nl);
            }
        }
        Some(kept) => {
            for r in 0..3 {
                set_lin_on::<false, W, H, FW, FH, FW, FH>(
                    &mut kept[r],
                    row2(&xf.r, &xf.px_r, r),
                    nl,
                );
                set_lin_on::<false, W, H, FW, FH, FW, FH>(
                    &mut kept[3 + r],
                    row2(&zero, &xf.r, r),
                    nl,
                );
            }
            add_kept::<W, H>(kept, fp, s);
        }
    }
}

/// `f_p += kept` on the prefix `W` (a side root's force, zero beyond it).
#[inline(always)]
fn add_kept<const W: usize, const H: usize>(
    kept: &Sv<FW, FH>,
    fp: &mut Sv<FW, FH>,
    _: &mut Scratch<W, H>,
) {
    for (o, x) in fp.iter_mut().zip(kept) {
        o.re += x.re;
        for (o, x) in o.grad[..W].iter_mut().zip(&x.grad[..W]) {
            *o += x;
        }
        for (o, x) in o.hess[..H].iter_mut().zip(&x.hess[..H]) {
            *o += x;
        }
    }
}

/// `tau_i`'s Hessian blocks in the active joints `joints` (`(joint, q direction, qd
/// direction)`, those in `tau_i`'s prefix: the others' entries are zero) into the tensors. A
/// cyclic `q` (no direction) has zero entries, left as they are (zero, see [`tree_rnea2`]).
#[inline(always)]
fn store_hessian<const N: usize, const HN: usize>(
    out: &mut Out<'_>,
    i: usize,
    joints: &[(usize, usize, usize)],
    tau: &Taylor2<N, HN>,
) {
    let n = out.n;
    let base = i * n * n;
    for (p, &(j, dj, vj)) in joints.iter().enumerate() {
        for &(k, dk, vk) in &joints[p..] {
            let (jk, kj) = (base + j * n + k, base + k * n + j);
            let vv = tau.hess[tri(vj, vk)];
            out.vv[jk] = vv;
            out.vv[kj] = vv;
            let mut screen = vv * 0.0;
            if dj != NONE {
                let qv = tau.hess[tri(dj, vk)];
                out.qv[jk] = qv;
                screen += qv * 0.0;
                if dk != NONE {
                    let qq = tau.hess[tri(dj, dk)];
                    out.qq[jk] = qq;
                    out.qq[kj] = qq;
                    screen += qq * 0.0;
                }
            }
            if dk != NONE {
                let vq = tau.hess[tri(dk, vj)];
                out.qv[kj] = vq;
                screen += vq * 0.0;
            }
            out.screen += screen;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{Mode, NONE, plan};
    use crate::model::test_trees::{from_parents, torso_two_arms_head};

    /// The torso-two-arms-head tree: the arm paths and the head's are three passes; the
    /// second arm and the head are recorded in the first, the first arm in the second, and
    /// the later passes reuse them instead of running 18 bodies again.
    #[test]
    fn side_subtrees_are_recorded_once_and_reused() {
        let m = from_parents(&torso_two_arms_head());
        let passes = plan(&m).passes;
        assert_eq!(passes.len(), 3);
        let count = |p: usize, mode: Mode| passes[p].mode.iter().filter(|&&x| x == mode).count();
        // Pass 0 (the first arm): the second arm and the head run and are kept.
        assert_eq!(passes[0].mode[9], Mode::Record);
        assert_eq!(passes[0].mode[17], Mode::Record);
        assert_eq!(count(0, Mode::Run), 17);
        // Pass 1 (the second arm): the first arm is kept, the head reused.
        assert_eq!(passes[1].mode[1], Mode::Record);
        assert_eq!(passes[1].mode[17], Mode::Reuse);
        assert_eq!(count(1, Mode::Skip), 1);
        // Pass 2 (the head): both arms reused, only the torso and the head run.
        assert_eq!(
            (passes[2].mode[1], passes[2].mode[9]),
            (Mode::Reuse, Mode::Reuse)
        );
        assert_eq!(count(2, Mode::Run), 3);
        assert_eq!(count(2, Mode::Skip), 14);
        // The torso turns about gravity (z, the builder's default axis and gravity): its `q`
        // has no direction, so an arm's pass is 17 directions wide, the head's 5 (built 8).
        for p in &passes {
            assert_eq!((p.dq[0], p.dqd[0]), (NONE, 0));
        }
        assert_eq!((passes[0].dq[1], passes[0].dqd[1]), (1, 2));
        assert_eq!((passes[0].bw[0], passes[0].fw[8]), (17, 17));
        assert_eq!(passes[2].bw[0], 8);
        // Tilted gravity: every direction back.
        let tilted = m.with_gravity([0.0, -9.81, 0.0]).unwrap();
        let passes = plan(&tilted).passes;
        assert_eq!((passes[0].dq[0], passes[0].dqd[0]), (0, 1));
        assert_eq!(passes[0].bw[0], 18);
        assert_eq!(tilted.tree_plan.passes, passes);
    }
}
