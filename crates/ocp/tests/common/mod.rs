//! Shared test and bench fixtures.

pub mod puma;
