//! The second-variation sweep method: backward Riccati integration with terminal constraints.
//!
//! Given a linearized model `δẋ = F δx + G δτ` along a nominal trajectory and the second
//! derivatives of the Hamiltonian, computes time-varying gains `K1(t)`, `K2(t)` so that
//! `δτ = -K1 δx - K2 δψ` (paper eq. 27-40), off-line.
