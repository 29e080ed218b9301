//! Multi-contact CoM generator.
pub mod generator;
