//! PUMA-560 parameters: the Corke & Armstrong-Hélouvry (1994) consensus set, standard DH, SI units,
//! built through the dynamics crate's public builder.
