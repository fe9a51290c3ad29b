//! A second robot: the 2-link planar arm against its closed-form dynamics (Spong, Hutchinson &
//! Vidyasagar, "Robot Modeling and Control", sec. 7.4), built by the standard-DH, modified-DH
//! and URDF builders. Gravity `-g y` in the plane of motion.
//!
//! `M11 = m1 lc1^2 + m2 (l1^2 + lc2^2 + 2 l1 lc2 cos q2) + I1 + I2`,
//! `M12 = m2 (lc2^2 + l1 lc2 cos q2) + I2`, `M22 = m2 lc2^2 + I2`,
//! `c = [-h (2 qd1 qd2 + qd2^2), h qd1^2]` with `h = m2 l1 lc2 sin q2`,
//! `g = [(m1 lc1 + m2 l1) g cos q1 + m2 lc2 g cos(q1 + q2), m2 lc2 g cos(q1 + q2)]`.
//! (The closed form is written generic over `Scalar`, evaluated at f64.)

use dual::Scalar;
use dynamics::{DhLink, DhModelBuilder, Model, Workspace};
use proptest::prelude::*;

#[derive(Clone, Copy, Debug)]
struct Arm {
    l1: f64,
    l2: f64,
    lc1: f64,
    lc2: f64,
    m1: f64,
    m2: f64,
    i1: f64,
    i2: f64,
    g: f64,
}

fn c<S: Scalar>(x: f64) -> S {
    <S as Scalar>::from_f64(x)
}

/// `(M, c, g)` in closed form.
fn closed_form<S: Scalar>(a: &Arm, q: [S; 2], qd: [S; 2]) -> ([[S; 2]; 2], [S; 2], [S; 2]) {
    let (l1, lc1, lc2, m1, m2, i1, i2, g) = (
        c::<S>(a.l1),
        c::<S>(a.lc1),
        c::<S>(a.lc2),
        c::<S>(a.m1),
        c::<S>(a.m2),
        c::<S>(a.i1),
        c::<S>(a.i2),
        c::<S>(a.g),
    );
    let two = c::<S>(2.0);
    let c2 = q[1].cos();
    let m11 = m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + two * l1 * lc2 * c2) + i1 + i2;
    let m12 = m2 * (lc2 * lc2 + l1 * lc2 * c2) + i2;
    let m22 = m2 * lc2 * lc2 + i2;
    let h = m2 * l1 * lc2 * q[1].sin();
    let cor = [
        -h * (two * qd[0] * qd[1] + qd[1] * qd[1]),
        h * qd[0] * qd[0],
    ];
    let c12 = (q[0] + q[1]).cos();
    let grav = [
        (m1 * lc1 + m2 * l1) * g * q[0].cos() + m2 * lc2 * g * c12,
        m2 * lc2 * g * c12,
    ];
    ([[m11, m12], [m12, m22]], cor, grav)
}

/// The tool position `(l1 c1 + l2 c12, l1 s1 + l2 s12, 0)`.
fn tool_closed<S: Scalar>(a: &Arm, q: [S; 2]) -> [S; 3] {
    let (l1, l2) = (c::<S>(a.l1), c::<S>(a.l2));
    let q12 = q[0] + q[1];
    [
        l1 * q[0].cos() + l2 * q12.cos(),
        l1 * q[0].sin() + l2 * q12.sin(),
        S::zero(),
    ]
}

fn tau_closed<S: Scalar>(a: &Arm, q: [S; 2], qd: [S; 2], qdd: [S; 2]) -> [S; 2] {
    let (m, cor, g) = closed_form(a, q, qd);
    [
        m[0][0] * qdd[0] + m[0][1] * qdd[1] + cor[0] + g[0],
        m[1][0] * qdd[0] + m[1][1] * qdd[1] + cor[1] + g[1],
    ]
}

/// Frame {i} at the distal end: the centre of mass is at `lc_i - l_i` along x_i.
fn dh_model(a: &Arm) -> Model {
    let inertia = |iz: f64| [[iz, 0.0, 0.0], [0.0, iz, 0.0], [0.0, 0.0, iz]];
    DhModelBuilder::standard()
        .gravity([0.0, -a.g, 0.0])
        .link(DhLink::revolute(a.l1, 0.0, 0.0).inertial(
            a.m1,
            [a.lc1 - a.l1, 0.0, 0.0],
            inertia(a.i1),
        ))
        .link(DhLink::revolute(a.l2, 0.0, 0.0).inertial(
            a.m2,
            [a.lc2 - a.l2, 0.0, 0.0],
            inertia(a.i2),
        ))
        .build()
        .unwrap()
}

/// Modified DH: frame {i} on joint i; the centre of mass is at `lc_i` along x_i.
fn mdh_model(a: &Arm) -> Model {
    let inertia = |iz: f64| [[iz, 0.0, 0.0], [0.0, iz, 0.0], [0.0, 0.0, iz]];
    DhModelBuilder::modified()
        .gravity([0.0, -a.g, 0.0])
        .link(DhLink::revolute(0.0, 0.0, 0.0).inertial(a.m1, [a.lc1, 0.0, 0.0], inertia(a.i1)))
        .link(DhLink::revolute(a.l1, 0.0, 0.0).inertial(a.m2, [a.lc2, 0.0, 0.0], inertia(a.i2)))
        .build()
        .unwrap()
}

fn urdf_model(a: &Arm) -> Model {
    let text = format!(
        r#"<robot name="planar2">
  <link name="base"/>
  <link name="upper"><inertial><origin xyz="{lc1} 0 0"/><mass value="{m1}"/>
    <inertia ixx="{i1}" ixy="0" ixz="0" iyy="{i1}" iyz="0" izz="{i1}"/></inertial></link>
  <link name="fore"><inertial><origin xyz="{lc2} 0 0"/><mass value="{m2}"/>
    <inertia ixx="{i2}" ixy="0" ixz="0" iyy="{i2}" iyz="0" izz="{i2}"/></inertial></link>
  <link name="hand"/>
  <joint name="shoulder" type="continuous"><parent link="base"/><child link="upper"/><axis xyz="0 0 1"/></joint>
  <joint name="elbow" type="continuous"><parent link="upper"/><child link="fore"/>
    <origin xyz="{l1} 0 0"/><axis xyz="0 0 1"/></joint>
  <joint name="wrist" type="fixed"><parent link="fore"/><child link="hand"/><origin xyz="{l2} 0 0"/></joint>
</robot>"#,
        lc1 = a.lc1,
        m1 = a.m1,
        i1 = a.i1,
        lc2 = a.lc2,
        m2 = a.m2,
        i2 = a.i2,
        l1 = a.l1,
        l2 = a.l2
    );
    dynamics::from_urdf_str(&text)
        .unwrap()
        .with_gravity([0.0, -a.g, 0.0])
        .unwrap()
}

fn arm() -> impl Strategy<Value = Arm> {
    (
        0.2..1.5f64,
        0.2..1.5f64,
        0.1..0.9f64,
        0.1..0.9f64,
        0.5..5.0f64,
        0.5..5.0f64,
        0.01..0.5f64,
        0.01..0.5f64,
    )
        .prop_map(|(l1, l2, f1, f2, m1, m2, i1, i2)| Arm {
            l1,
            l2,
            lc1: f1.mul_add(l1, 0.0),
            lc2: f2.mul_add(l2, 0.0),
            m1,
            m2,
            i1,
            i2,
            g: 9.81,
        })
}

fn max_rel(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).fold(0.0f64, |w, (x, y)| {
        let (x, y): (f64, f64) = (*x, *y);
        w.max(<f64 as core::ops::Div>::div(
            (x - y).abs(),
            y.abs().max(1.0),
        ))
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn rnea_crba_match_closed_form(a in arm(), q in prop::array::uniform2(-3.0..3.0f64), qd in prop::array::uniform2(-3.0..3.0f64), qdd in prop::array::uniform2(-3.0..3.0f64)) {
        let (m_ref, c_ref, g_ref) = closed_form::<f64>(&a, q, qd);
        let tau_ref = tau_closed::<f64>(&a, q, qd, qdd);
        for model in [dh_model(&a), mdh_model(&a), urdf_model(&a)] {
            let mut ws = Workspace::new(&model);
            let tau = ws.inverse_dynamics(&model, &q, &qd, &qdd).unwrap().to_vec();
            prop_assert!(max_rel(&tau, &tau_ref) < 1e-12, "{:?} vs {:?}", tau, tau_ref);
            let m = ws.mass_matrix(&model, &q).unwrap().clone();
            prop_assert!(max_rel(m.as_slice(), &[m_ref[0][0], m_ref[1][0], m_ref[0][1], m_ref[1][1]]) < 1e-12);
            let cv = ws.coriolis(&model, &q, &qd).unwrap().to_vec();
            prop_assert!(max_rel(&cv, &c_ref) < 1e-12);
            let gv = ws.gravity_torques(&model, &q).unwrap().to_vec();
            prop_assert!(max_rel(&gv, &g_ref) < 1e-12);
        }
    }

    /// Dual derivatives of the library against dual derivatives of the closed form.
    #[test]
    fn linearize_matches_closed_form_derivatives(a in arm(), q in prop::array::uniform2(-3.0..3.0f64), qd in prop::array::uniform2(-3.0..3.0f64), qdd in prop::array::uniform2(-3.0..3.0f64)) {
        type D = dual::Dual<f64, 4>;
        let qv = [D::variable(q[0], 0), D::variable(q[1], 1)];
        let qdv = [D::variable(qd[0], 2), D::variable(qd[1], 3)];
        let t = tau_closed::<D>(&a, qv, qdv, [D::constant(qdd[0]), D::constant(qdd[1])]);
        let model = dh_model(&a);
        let mut ws = Workspace::new(&model);
        let lin = ws.linearize(&model, &q, &qd, &qdd).unwrap();
        for i in 0..2 {
            for j in 0..2 {
                prop_assert!((lin.c[(i, j)] - t[i].eps[j]).abs() < 1e-11);
                prop_assert!((lin.b[(i, j)] - t[i].eps[2 + j]).abs() < 1e-11);
            }
        }
    }

    /// Forward kinematics: the tool (end of link 2) is at `(l1 c1 + l2 c12, l1 s1 + l2 s12)`.
    #[test]
    fn tool_frame_matches_closed_form(a in arm(), q in prop::array::uniform2(-3.0..3.0f64)) {
        let expected = tool_closed::<f64>(&a, q);
        for model in [dh_model(&a), urdf_model(&a)] {
            let mut ws = Workspace::new(&model);
            let t = ws.tool_frame(&model, &q).unwrap();
            prop_assert!(max_rel(&t.translation.0, &expected) < 1e-12, "{:?} vs {:?}", t.translation.0, expected);
        }
    }
}
