//! The URDF loader's joint order (depth-first preorder, each link's child joints in file order)
//! and its warnings.

use dynamics::{UrdfWarning, Workspace};

const INERTIAL: &str = r#"<inertial><origin xyz="0.1 0 0"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/></inertial>"#;

fn link(name: &str, inertial: bool) -> String {
    let body = if inertial { INERTIAL } else { "" };
    format!(r#"<link name="{name}">{body}</link>"#)
}

fn joint(name: &str, kind: &str, parent: &str, child: &str, xyz: &str) -> String {
    format!(
        r#"<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/><origin xyz="{xyz}"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="10" velocity="2"/></joint>"#
    )
}

/// A tree whose sibling joints are written out of name order, with a fixed joint in the middle
/// of one branch: base -> zeta (-> zeta_tip -> zeta_end), base -> alpha (-> alpha_b, alpha_a).
fn tree() -> String {
    let links = ["base", "zeta", "zeta_tip", "zeta_end", "alpha", "b", "a"]
        .map(|l| link(l, true))
        .concat();
    let joints = [
        joint("j_zeta", "revolute", "base", "zeta", "0 0 0.1"),
        joint("j_alpha", "revolute", "base", "alpha", "0 0.2 0"),
        joint("j_alpha_b", "revolute", "alpha", "b", "0.3 0 0"),
        joint("j_alpha_a", "prismatic", "alpha", "a", "0 0 0.3"),
        joint("f_zeta_tip", "fixed", "zeta", "zeta_tip", "0.1 0 0"),
        joint("j_zeta_end", "revolute", "zeta_tip", "zeta_end", "0.1 0 0"),
    ]
    .concat();
    format!(r#"<robot name="t">{links}{joints}</robot>"#)
}

#[test]
fn joints_come_depth_first_with_siblings_in_file_order() {
    let m = dynamics::from_urdf_str(&tree()).unwrap();
    assert_eq!(
        m.joint_names().collect::<Vec<_>>(),
        ["j_zeta", "j_zeta_end", "j_alpha", "j_alpha_b", "j_alpha_a"]
    );
    assert_eq!(
        m.link_names().collect::<Vec<_>>(),
        ["zeta", "zeta_end", "alpha", "b", "a"]
    );
    let parents: Vec<Option<usize>> = m.bodies().iter().map(|b| b.parent).collect();
    assert_eq!(parents, [None, Some(0), None, Some(2), Some(2)]);
    assert!(m.urdf_warnings().is_empty());
}

/// The same tree with its branches written in the other order gives the same dynamics with the
/// coordinates permuted accordingly: the order is a relabelling, nothing else.
#[test]
fn writing_the_branches_in_another_order_permutes_the_coordinates() {
    let a = dynamics::from_urdf_str(&tree()).unwrap();
    let swapped = tree()
        .replace(
            &joint("j_alpha_b", "revolute", "alpha", "b", "0.3 0 0"),
            "@B@",
        )
        .replace(
            &joint("j_alpha_a", "prismatic", "alpha", "a", "0 0 0.3"),
            &joint("j_alpha_b", "revolute", "alpha", "b", "0.3 0 0"),
        )
        .replace(
            "@B@",
            &joint("j_alpha_a", "prismatic", "alpha", "a", "0 0 0.3"),
        );
    let b = dynamics::from_urdf_str(&swapped).unwrap();
    assert_eq!(
        b.joint_names().collect::<Vec<_>>(),
        ["j_zeta", "j_zeta_end", "j_alpha", "j_alpha_a", "j_alpha_b"]
    );
    // perm[i]: the index in `b` of `a`'s joint i.
    let perm = [0, 1, 2, 4, 3];
    let qa = [0.3, -0.7, 1.1, 0.4, 0.05];
    let qda = [0.2, 0.5, -0.3, 0.9, -0.4];
    let qdda = [1.0, -2.0, 0.5, 0.3, 0.7];
    let permute = |x: &[f64; 5]| {
        let mut y = [0.0; 5];
        for i in 0..5 {
            y[perm[i]] = x[i];
        }
        y
    };
    let (mut wa, mut wb) = (Workspace::new(&a), Workspace::new(&b));
    let ta = wa.inverse_dynamics(&a, &qa, &qda, &qdda).unwrap().to_vec();
    let tb = wb
        .inverse_dynamics(&b, &permute(&qa), &permute(&qda), &permute(&qdda))
        .unwrap()
        .to_vec();
    for i in 0..5 {
        assert!(
            (ta[i] - tb[perm[i]]).abs() < 1e-12,
            "joint {i}: {ta:?} {tb:?}"
        );
    }
    assert!(ta.iter().zip(&tb).any(|(x, y)| (x - y).abs() > 1e-3));
}

#[test]
fn massless_moving_bodies_and_mimic_joints_are_reported() {
    let links = [
        link("base", false),
        link("l1", true),
        link("flange", false),
        link("l2", false),
    ]
    .concat();
    let mimic = joint("j2", "revolute", "l1", "l2", "0 0 0.1")
        .replace("</joint>", r#"<mimic joint="j1" multiplier="2"/></joint>"#);
    let joints = [
        joint("j1", "revolute", "base", "l1", "0 0 0.1"),
        joint("f", "fixed", "l1", "flange", "0 0 0.1"),
        mimic,
    ]
    .concat();
    let m =
        dynamics::from_urdf_str(&format!(r#"<robot name="t">{links}{joints}</robot>"#)).unwrap();
    assert_eq!(m.dof(), 2);
    // `base` has no inertial either, but it is fixed to the ground and never moves; `flange`
    // is fixed to the massive `l1`, so `l1`'s body has mass; `l2` alone is a massless body.
    assert_eq!(
        m.urdf_warnings(),
        [
            UrdfWarning::MimicJoint {
                joint: "j2".into(),
                mimicked: "j1".into()
            },
            UrdfWarning::NoInertial { link: "l2".into() },
        ]
    );
    let text = m.urdf_warnings()[1].to_string();
    assert!(
        text.contains("`l2`") && text.contains("<inertial>"),
        "{text}"
    );
}
