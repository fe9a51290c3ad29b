//! Physical-consistency checks that produce warnings, not errors.

use super::Body;
use super::builder::eigenvalues;

/// A physically implausible (but usable) link inertia.
#[derive(Clone, Debug, PartialEq)]
pub enum ConsistencyWarning {
    /// The principal moments `l1 <= l2 <= l3` about the centre of mass violate the triangle
    /// inequality `l1 + l2 >= l3`: no real rigid body has this inertia.
    TriangleInequality {
        /// Link name.
        link: String,
        /// Principal moments, ascending.
        principal_moments: [f64; 3],
    },
    /// A massless link with a non-zero rotational inertia.
    MasslessWithInertia {
        /// Link name.
        link: String,
    },
}

pub(super) fn check(bodies: &[Body]) -> Vec<ConsistencyWarning> {
    let mut w = Vec::new();
    for b in bodies {
        let ic = b.inertia.rot_com();
        let l = eigenvalues(&ic.0);
        let scale = l[2].abs().max(1e-300);
        if l[0] + l[1] < l[2] - 1e-9 * scale {
            w.push(ConsistencyWarning::TriangleInequality {
                link: b.name.clone(),
                principal_moments: l,
            });
        }
        if b.inertia.mass == 0.0 && l[2] > 0.0 {
            w.push(ConsistencyWarning::MasslessWithInertia {
                link: b.name.clone(),
            });
        }
    }
    w
}
