//! Multi-contact CoM generator.
pub mod fmi;
pub mod generator;
