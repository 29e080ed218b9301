//! Online multi-contact 3D CoM trajectory generator (Morisawa et al., AIST) as a pure Rust
//! core ([`generator`]) and an FMI 2.0 Co-Simulation FMU ([`fmi`]).
//!
//! Equation numbers in the docs refer to the paper
//! *Online 3D CoM Trajectory Generation for Multi-Contact Locomotion Synchronizing Contact*.
#![warn(missing_docs)]
// `!(x > 0.0)` is used on purpose throughout: unlike `x <= 0.0` it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
// The numeric kernels index several parallel fixed-size arrays with one loop variable.
#![allow(clippy::needless_range_loop)]

pub mod fmi;
pub mod generator;
