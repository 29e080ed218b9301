//! Online multi-contact 3D CoM trajectory generator (Morisawa et al., AIST) as a pure Rust
//! core ([`generator`]) and an FMI 2.0 Co-Simulation FMU ([`fmi`]).
//!
//! Equation numbers in the docs refer to the paper
//! *Online 3D CoM Trajectory Generation for Multi-Contact Locomotion Synchronizing Contact*.
//!
//! # The surface
//!
//! A [`Generator`] is built from [`Params`] and a [`Plan`]; every control cycle
//! [`Generator::step`] takes a [`StepInput`] (measured contact wrenches, online
//! [`Modification`]s) and gives an [`Output`]; what it refuses comes back as a
//! [`GeneratorError`] or [`StepError`] naming the cause, with the generator untouched. The
//! paper's individual methods (long-term window, short-term tracking, height and ratio
//! interpolation, force distribution, ...) are the public modules of [`generator`], for
//! tests, benchmarks and tools.
//!
//! ```
//! use multicontact_com::{Generator, Params, Plan, StepInput};
//!
//! let plan = Plan::from_toml_str(
//!     "initial_com_height = 0.8
//!      [[phase]]
//!      duration = 2.0
//!      [phase.contacts.left_foot]
//!      position = [0.0, 0.1, 0.0]
//!      ratio = 0.5
//!      [phase.contacts.right_foot]
//!      position = [0.0, -0.1, 0.0]
//!      ratio = 0.5",
//! )?;
//! let mut g = Generator::new(Params::default(), plan)?;
//! // 1 s of standing with the contacts as planned (no contact sensing).
//! for _ in 0..200 {
//!     g.step(&StepInput::default())?;
//! }
//! let o = g.output();
//! assert!((o.com.z - 0.8).abs() < 1e-12);
//! assert!(o.com.x.abs() < 1e-9 && o.com.y.abs() < 1e-9);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]
// `!(x > 0.0)` is used on purpose throughout: unlike `x <= 0.0` it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
// The numeric kernels index several parallel fixed-size arrays with one loop variable.
#![allow(clippy::needless_range_loop)]

pub mod fmi;
pub mod generator;

pub use generator::distribution::QpStatus;
pub use generator::limb::{Limb, LIMB_COUNT};
pub use generator::params::{ParamError, Params};
pub use generator::plan::{Plan, PlanError};
pub use generator::wrench::Wrench;
pub use generator::Generator;
pub use generator::{GeneratorError, LimbOutput, Modification, Output, StepError, StepInput};
