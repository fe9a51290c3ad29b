//! Models of a given tree shape for the unit tests of the passes' plans: unit bodies about
//! the builder's default axis, body `i`'s parent `parents[i]`.

use super::{BodySpec, Model, ModelBuilder};

/// Bodies of mass 1 and inertia `0.1 I` with these parents.
pub(crate) fn from_parents(parents: &[Option<usize>]) -> Model {
    let mut b = ModelBuilder::new();
    for (i, p) in parents.iter().enumerate() {
        let mut s = BodySpec::new(format!("b{i}"));
        s.parent = p.map(|p| format!("b{p}"));
        s.mass = 1.0;
        s.inertia = [[0.1, 0.0, 0.0], [0.0, 0.1, 0.0], [0.0, 0.0, 0.1]];
        b = b.body(s);
    }
    b.build().unwrap()
}

/// A torso joint (0), two 7-joint arms with a finger each (1..=8 and 9..=16), a 2-joint head
/// (17, 18): the parents of the 19 bodies.
pub(crate) fn torso_two_arms_head() -> Vec<Option<usize>> {
    let mut parents = vec![None];
    for first in [1, 9] {
        parents.push(Some(0));
        parents.extend((first..first + 7).map(Some));
    }
    parents.extend([Some(0), Some(17)]);
    parents
}
