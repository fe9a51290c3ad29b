//! Every builder and algorithm error is typed and names what is wrong.

use dynamics::spatial::Transform;
use dynamics::{
    Actuator, BodySpec, Coulomb, CoulombMode, DhLink, DhModelBuilder, DynamicsError, JointKind,
    JointLimits, ModelBuilder, ModelError, Workspace,
};

fn diag(x: f64) -> [[f64; 3]; 3] {
    [[x, 0.0, 0.0], [0.0, x, 0.0], [0.0, 0.0, x]]
}

fn good() -> DhLink {
    DhLink::revolute(0.5, 0.1, 0.3).inertial(1.0, [0.1, 0.0, 0.0], diag(0.01))
}

fn two_links(second: DhLink) -> Result<dynamics::Model, ModelError> {
    DhModelBuilder::standard().link(good()).link(second).build()
}

#[test]
fn empty_models() {
    assert_eq!(
        DhModelBuilder::standard().build().unwrap_err(),
        ModelError::Empty
    );
    assert_eq!(ModelBuilder::new().build().unwrap_err(), ModelError::Empty);
}

#[test]
fn inertial_errors_name_the_link() {
    let e = two_links(good().inertial(-1.0, [0.0; 3], diag(0.01))).unwrap_err();
    assert_eq!(
        e,
        ModelError::NegativeMass {
            link: "link2".into(),
            mass: -1.0
        }
    );
    let mut asym = diag(0.01);
    asym[0][1] = 0.005;
    let e = two_links(good().inertial(1.0, [0.0; 3], asym)).unwrap_err();
    assert!(
        matches!(e, ModelError::NonSymmetricInertia { ref link, .. } if link == "link2"),
        "{e}"
    );
    let e = two_links(good().inertial(
        1.0,
        [0.0; 3],
        [[0.01, 0.0, 0.0], [0.0, -0.02, 0.0], [0.0, 0.0, 0.01]],
    ))
    .unwrap_err();
    assert!(
        matches!(e, ModelError::IndefiniteInertia { ref link, min_eigenvalue } if link == "link2" && min_eigenvalue < 0.0),
        "{e}"
    );
    let e = two_links(good().inertial(f64::NAN, [0.0; 3], diag(0.01))).unwrap_err();
    assert_eq!(
        e,
        ModelError::NonFinite {
            link: "link2".into(),
            field: "mass"
        }
    );
    let e = two_links(good().inertial(1.0, [0.0, f64::INFINITY, 0.0], diag(0.01))).unwrap_err();
    assert_eq!(
        e,
        ModelError::NonFinite {
            link: "link2".into(),
            field: "com"
        }
    );
    let e = two_links(DhLink::revolute(f64::NAN, 0.0, 0.0).name("elbow")).unwrap_err();
    assert_eq!(
        e,
        ModelError::NonFinite {
            link: "elbow".into(),
            field: "a"
        }
    );
    // Message names the link.
    assert!(e.to_string().contains("elbow"));
}

#[test]
fn actuator_and_limit_errors() {
    let bad_visc = good().actuator(Actuator {
        armature: 0.0,
        viscous: -1.0,
        coulomb: Coulomb::default(),
    });
    assert!(matches!(
        two_links(bad_visc).unwrap_err(),
        ModelError::InvalidJointParameter {
            field: "viscous",
            ..
        }
    ));
    let bad_arm = good().armature(-0.1);
    assert!(matches!(
        two_links(bad_arm).unwrap_err(),
        ModelError::InvalidJointParameter {
            field: "armature",
            ..
        }
    ));
    let bad_c = good().friction(
        0.0,
        Coulomb {
            positive: -0.1,
            negative: 0.1,
        },
    );
    assert!(matches!(
        two_links(bad_c).unwrap_err(),
        ModelError::InvalidJointParameter {
            field: "coulomb",
            ..
        }
    ));
    let bad_lim = good().limits(JointLimits {
        position: [1.0, -1.0],
        ..JointLimits::default()
    });
    assert!(matches!(
        two_links(bad_lim).unwrap_err(),
        ModelError::InvalidJointParameter {
            field: "limits.position",
            ..
        }
    ));
    let e = DhModelBuilder::standard()
        .coulomb_mode(CoulombMode::Smooth { eps: 0.0 })
        .link(good())
        .build()
        .unwrap_err();
    assert!(matches!(
        e,
        ModelError::InvalidParameter {
            field: "coulomb_mode.eps",
            ..
        }
    ));
    let m = DhModelBuilder::standard().link(good()).build().unwrap();
    assert!(matches!(
        m.with_mass_scale(-2.0).unwrap_err(),
        ModelError::InvalidParameter {
            field: "mass_scale",
            ..
        }
    ));
    assert!(matches!(
        m.with_payload(-1.0, [0.0; 3]).unwrap_err(),
        ModelError::NegativeMass { .. }
    ));
    assert!(matches!(
        m.with_gravity([f64::NAN, 0.0, 0.0]).unwrap_err(),
        ModelError::NonFinite {
            field: "gravity",
            ..
        }
    ));
}

fn spec(name: &str, parent: Option<&str>) -> BodySpec {
    let mut s = BodySpec::new(name);
    s.parent = parent.map(str::to_string);
    s.mass = 1.0;
    s.inertia = diag(0.01);
    s
}

#[test]
fn tree_errors() {
    let e = ModelBuilder::new()
        .body(spec("a", None))
        .body(spec("b", Some("nope")))
        .build()
        .unwrap_err();
    assert_eq!(
        e,
        ModelError::UnknownParent {
            link: "b".into(),
            parent: "nope".into()
        }
    );
    let e = ModelBuilder::new()
        .body(spec("r", None))
        .body(spec("a", Some("b")))
        .body(spec("b", Some("a")))
        .build()
        .unwrap_err();
    assert!(
        matches!(e, ModelError::KinematicLoop { ref link } if link == "a" || link == "b"),
        "{e}"
    );
    let e = ModelBuilder::new()
        .body(spec("a", None))
        .body(spec("a", None))
        .build()
        .unwrap_err();
    assert_eq!(e, ModelError::DuplicateLink { link: "a".into() });
    let mut z = spec("z", None);
    z.axis = [0.0; 3];
    assert_eq!(
        ModelBuilder::new().body(z).build().unwrap_err(),
        ModelError::ZeroAxis {
            joint: "z_joint".into()
        }
    );
    // A branching tree builds, with the parents before the children.
    let m = ModelBuilder::new()
        .body(spec("l", Some("root")))
        .body(spec("root", None))
        .body(spec("r", Some("root")))
        .build()
        .unwrap();
    assert_eq!(m.bodies()[0].name, "root");
    assert_eq!(m.bodies()[1].parent, Some(0));
    assert_eq!(m.bodies()[2].parent, Some(0));
    let mut p = spec("p", None);
    p.kind = JointKind::Prismatic;
    p.placement = Transform::trans_x(f64::NAN);
    assert_eq!(
        ModelBuilder::new().body(p).build().unwrap_err(),
        ModelError::JointNonFinite {
            joint: "p_joint".into(),
            field: "placement"
        }
    );
}

const LINK: &str = r#"<inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>"#;

fn urdf(joints: &str, links: &[&str]) -> String {
    let l: String = links
        .iter()
        .map(|n| format!(r#"<link name="{n}">{LINK}</link>"#))
        .collect();
    format!(r#"<robot name="t">{l}{joints}</robot>"#)
}

fn joint(name: &str, kind: &str, parent: &str, child: &str) -> String {
    format!(
        r#"<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="10" velocity="2"/></joint>"#
    )
}

#[test]
fn urdf_errors() {
    let ok = urdf(&joint("j1", "revolute", "base", "a"), &["base", "a"]);
    let m = dynamics::from_urdf_str(&ok).unwrap();
    assert_eq!(m.dof(), 1);
    assert_eq!(m.position_limits()[0], [-1.0, 1.0]);
    assert_eq!(m.torque_limits()[0], 10.0);
    for kind in ["floating", "planar"] {
        let t = urdf(&joint("free", kind, "base", "a"), &["base", "a"]);
        let e = dynamics::from_urdf_str(&t).unwrap_err();
        assert_eq!(
            e,
            ModelError::UnsupportedJoint {
                joint: "free".into(),
                kind: kind.into()
            }
        );
    }
    let t = urdf(&joint("j1", "revolute", "ghost", "a"), &["base", "a"]);
    assert_eq!(
        dynamics::from_urdf_str(&t).unwrap_err(),
        ModelError::UndefinedLink {
            joint: "j1".into(),
            role: "parent",
            link: "ghost".into()
        }
    );
    let t = urdf(&joint("j1", "revolute", "base", "ghost"), &["base", "a"]);
    let e = dynamics::from_urdf_str(&t).unwrap_err();
    assert_eq!(
        e.to_string(),
        "joint `j1`: child link `ghost` is not defined"
    );
    assert_eq!(
        dynamics::from_urdf_str(r#"<robot name="empty"/>"#).unwrap_err(),
        ModelError::NoLinks
    );
    let nan =
        joint("j1", "revolute", "base", "a").replace("<axis", r#"<origin xyz="0 NaN 0"/><axis"#);
    let e = dynamics::from_urdf_str(&urdf(&nan, &["base", "a"])).unwrap_err();
    assert_eq!(e.to_string(), "joint `j1`: non-finite value in `origin`");
    let deep = format!(
        r#"<robot name="t">{}{}</robot>"#,
        "<a>".repeat(100_000),
        "</a>".repeat(100_000)
    );
    assert!(matches!(
        dynamics::from_urdf_str(&deep).unwrap_err(),
        ModelError::XmlTooDeep {
            limit: dynamics::MAX_XML_DEPTH,
            line: 1
        }
    ));
    let two = urdf(
        &format!(
            "{}{}",
            joint("j1", "revolute", "base", "a"),
            joint("j2", "revolute", "a", "b")
        ),
        &["base", "a", "b"],
    );
    let one = dynamics::UrdfLimits {
        max_joints: 1,
        ..Default::default()
    };
    assert_eq!(
        dynamics::from_urdf_str_with(&two, &one).unwrap_err(),
        ModelError::TooManyJoints { count: 2, limit: 1 }
    );
    // Comments, quoted `>` and self-closing elements do not count as nesting.
    let flat = format!(
        "<robot name=\"t\">\n{}</robot>",
        r#"<!-- <a><b><c> --><link name="x>y"/><link name='z'/>"#.repeat(10)
    );
    dynamics::check_xml_depth(&flat, 1).unwrap();
    assert_eq!(
        dynamics::check_xml_depth("<a>\n<b>\n<c/></b></a>", 1).unwrap_err(),
        ModelError::XmlTooDeep { limit: 1, line: 2 }
    );
    let loops = format!(
        "{}{}{}",
        joint("j1", "revolute", "base", "a"),
        joint("j2", "revolute", "a", "b"),
        joint("j3", "revolute", "b", "a")
    );
    let e = dynamics::from_urdf_str(&urdf(&loops, &["base", "a", "b"])).unwrap_err();
    assert_eq!(
        e,
        ModelError::TwoParents {
            link: "a".into(),
            first: "j1".into(),
            second: "j3".into()
        }
    );
    // A cycle beside a root: every link on it has one parent, none is reached from the root.
    let cycle = format!(
        "{}{}{}",
        joint("j1", "revolute", "base", "a"),
        joint("j2", "revolute", "b", "c"),
        joint("j3", "revolute", "c", "b")
    );
    let e = dynamics::from_urdf_str(&urdf(&cycle, &["base", "a", "b", "c"])).unwrap_err();
    assert_eq!(e, ModelError::KinematicLoop { link: "b".into() });
    let bad = r#"<robot name="t"><link name="base"/><link name="a"><inertial><mass value="-3"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>"#.to_string()
        + &joint("j1", "revolute", "base", "a")
        + "</robot>";
    assert_eq!(
        dynamics::from_urdf_str(&bad).unwrap_err(),
        ModelError::NegativeMass {
            link: "a".into(),
            mass: -3.0
        }
    );
    let indef = r#"<robot name="t"><link name="base"/><link name="a"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0.5" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>"#.to_string()
        + &joint("j1", "revolute", "base", "a")
        + "</robot>";
    assert!(
        matches!(dynamics::from_urdf_str(&indef).unwrap_err(), ModelError::IndefiniteInertia { ref link, .. } if link == "a")
    );
    assert!(matches!(
        dynamics::from_urdf_str("<robot").unwrap_err(),
        ModelError::UrdfParse { .. }
    ));
    let e = dynamics::from_urdf_file("/nonexistent/robot.urdf").unwrap_err();
    assert!(
        matches!(e, ModelError::MissingFile { ref path, .. } if path == "/nonexistent/robot.urdf")
    );
    // Fixed joints merge: the child's mass moves into the parent body.
    let merged = format!(
        "{}{}",
        joint("j1", "revolute", "base", "a"),
        r#"<joint name="f" type="fixed"><parent link="a"/><child link="b"/><origin xyz="1 0 0"/></joint>"#
    );
    let m = dynamics::from_urdf_str(&urdf(&merged, &["base", "a", "b"])).unwrap();
    assert_eq!(m.dof(), 1);
    assert!((m.bodies()[0].inertia.mass - 2.0).abs() < 1e-15);
    assert!((m.bodies()[0].inertia.com().0[0] - 0.5).abs() < 1e-15);
}

#[test]
fn dynamics_errors() {
    let m = DhModelBuilder::standard()
        .link(good())
        .link(good())
        .build()
        .unwrap();
    let mut ws = Workspace::new(&m);
    let e = ws
        .inverse_dynamics(&m, &[0.0], &[0.0, 0.0], &[0.0, 0.0])
        .unwrap_err();
    assert_eq!(
        e,
        DynamicsError::Dimension {
            what: "q",
            expected: 2,
            got: 1
        }
    );
    let e = ws
        .forward_dynamics(&m, &[0.0, 0.0], &[0.0, f64::NAN], &[0.0, 0.0])
        .unwrap_err();
    assert_eq!(
        e,
        DynamicsError::NonFiniteInput {
            what: "qd",
            index: 1
        }
    );
    let e = ws
        .costate_hessian(&m, &[0.0; 2], &[0.0; 2], &[0.0; 2], &[0.0; 3])
        .unwrap_err();
    assert_eq!(
        e,
        DynamicsError::Dimension {
            what: "lambda",
            expected: 4,
            got: 3
        }
    );
    let one = DhModelBuilder::standard().link(good()).build().unwrap();
    assert_eq!(
        ws.mass_matrix(&one, &[0.0]).unwrap_err(),
        DynamicsError::ModelMismatch {
            workspace: 2,
            model: 1
        }
    );
    // A massless, inertia-free chain has M = 0: forward dynamics must say so, not return NaN.
    let ghost = DhModelBuilder::standard()
        .link(DhLink::revolute(0.3, 0.0, 0.0))
        .build()
        .unwrap();
    let mut wg = Workspace::new(&ghost);
    assert!(matches!(
        wg.forward_dynamics(&ghost, &[0.0], &[0.0], &[1.0])
            .unwrap_err(),
        DynamicsError::SingularMassMatrix { pivot: 0, .. }
    ));
    let e = wg
        .forward_dynamics(&ghost, &[0.0], &[0.0], &[1.0])
        .unwrap_err();
    assert!(
        e.to_string().contains("at joint 1 (counting from 1)"),
        "{e}"
    );
    assert!(matches!(
        wg.state_space(&ghost, &[0.0], &[0.0], &[1.0]).unwrap_err(),
        DynamicsError::SingularMassMatrix { .. }
    ));
    assert!(matches!(
        wg.mass_matrix_inverse(&ghost, &[0.0]).unwrap_err(),
        DynamicsError::SingularMassMatrix { .. }
    ));
    assert!(matches!(
        wg.costate_hessian(&ghost, &[0.0], &[0.0], &[1.0], &[1.0, 1.0])
            .unwrap_err(),
        DynamicsError::SingularMassMatrix { .. }
    ));
}

/// Finite inputs whose derivatives overflow are an error, not an infinity in `B` or `C`, on the
/// revolute-z chain pass (the PUMA-560's) and on the generic dual RNEA (a prismatic joint).
#[test]
fn linearize_reports_an_overflow() {
    let chain = DhModelBuilder::standard()
        .link(good())
        .link(good())
        .build()
        .unwrap();
    let generic = DhModelBuilder::standard()
        .link(good())
        .link(DhLink::prismatic(0.0, 0.2, 0.0).inertial(1.0, [0.1, 0.0, 0.0], diag(0.01)))
        .build()
        .unwrap();
    for model in [chain, generic] {
        let mut ws = Workspace::new(&model);
        // qd^2 overflows (the Coriolis terms, their q-derivatives in C); qd itself is finite.
        let big = [1e160, -1e160];
        assert!(
            ws.linearize(&model, &[0.1, 0.2], &[0.3, 0.4], &[0.0; 2])
                .is_ok()
        );
        assert_eq!(
            ws.linearize(&model, &[0.1, 0.2], &big, &[0.0; 2])
                .unwrap_err(),
            DynamicsError::NonFiniteOutput { what: "linearize" }
        );
    }
}

/// The same for `second_order` on each of its kernels: the chain pass (two revolute z
/// joints), the tree passes (a prismatic joint: they screen what they store instead of the
/// whole tensors) and the nested hyper-duals (`second_order_nested`); a finite call after the
/// overflow gives the right tensors again.
#[test]
fn second_order_reports_an_overflow() {
    let chain = DhModelBuilder::standard()
        .link(good())
        .link(good())
        .build()
        .unwrap();
    let tree = DhModelBuilder::standard()
        .link(good())
        .link(DhLink::prismatic(0.0, 0.2, 0.0).inertial(1.0, [0.1, 0.0, 0.0], diag(0.01)))
        .build()
        .unwrap();
    assert_eq!(tree.kernel(), dynamics::Kernel::Tree);
    let big = [1e160, -1e160];
    let (q, qd) = ([0.1, 0.2], [0.3, 0.4]);
    for model in [chain, tree] {
        let mut ws = Workspace::new(&model);
        let want = ws.second_order(&model, &q, &qd, &[0.0; 2]).unwrap().clone();
        for nested in [false, true] {
            let e = if nested {
                ws.second_order_nested(&model, &q, &big, &[0.0; 2])
            } else {
                ws.second_order(&model, &q, &big, &[0.0; 2])
            };
            assert_eq!(
                e.unwrap_err(),
                DynamicsError::NonFiniteOutput {
                    what: "second_order"
                }
            );
        }
        let again = ws.second_order(&model, &q, &qd, &[0.0; 2]).unwrap();
        assert_eq!(again.d2tau_dq2.as_slice(), want.d2tau_dq2.as_slice());
        assert_eq!(again.dm_dq.as_slice(), want.dm_dq.as_slice());
    }
}
