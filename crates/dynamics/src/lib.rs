//! Robot-agnostic rigid-body dynamics of fixed-base manipulators, generic over the scalar.
//!
//! Written once against [`dual::Scalar`], so `f64`, `Dual<f64, N>` and `Dual<Dual<f64, N>, M>`
//! run the same recursive Newton-Euler code; derivatives come out exactly, with no hand-written
//! Jacobians. Layout mirrors Pinocchio: `spatial` (6-D algebra), `model` (the immutable
//! description and its builders), `algorithm` (rnea, crba, forward dynamics, derivatives) and a
//! reusable workspace `Data`.
