//! The pendubot of eq. 21: a two-link arm with torque on joint 1 only, balanced around the upright
//! equilibrium q = (0, 0).
//!
//! Pure model code: the dynamics ([`dynamics`], integrated by `simkit::rk4`), the
//! reward and failure box ([`FailureBox`]), seeded trial starts ([`StartDistribution`]) and the
//! [`Plant`] that strings them into trials. No FMI and no `unsafe`: the FMU and the native runner
//! both drive [`Plant`].
//!
//! State vector convention: `x = (q1, dq1, q2, dq2)` in rad and rad/s, `q1` link 1 from upright,
//! `q2` link 2 relative to link 1.

#![forbid(unsafe_code)]

pub mod dynamics;
mod plant;
mod trial;

pub use dynamics::{PendubotParams, State, Theta};
pub use plant::{FailureBox, Plant, PlantConfig, PlantError};
pub use simkit::{StepOutcome, TrialPlant};
pub use trial::{Centre, StartDistribution, TrialRng};
