//! # dualtrack
//!
//! Optimal trajectory tracking of robot manipulators with exact dual-number derivatives.
//!
//! This facade re-exports the workspace crates:
//!
//! | crate | what it does |
//! | --- | --- |
//! | [`dual`] | forward-mode dual numbers `Dual<T, N>`, nestable for exact second derivatives |
//! | [`simd`] | run-time choice of AVX2 or the baseline for the hot kernels (the same bits) |
//! | [`dynamics`] | robot-agnostic Newton-Euler dynamics, generic over the scalar |
//! | [`sweep`] | the second-variation sweep method: time-varying optimal gains |
//! | [`puma560`] | PUMA-560 parameters (one robot among possible ones) |
//! | [`sim`] | closed-loop simulation and the PUMA-560 study |

pub use dual;
pub use dynamics;
pub use puma560;
pub use sim;
pub use simd;
pub use sweep;
