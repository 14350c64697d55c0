//! FMI call-state conformance: the state machines of FMI 2.0 and FMI 3.0 transcribed from the
//! standards once, as data ([`standard`]), what they expect of one call ([`rules`]), and a driver
//! that brings instances of an FMU library into every state it can reach and checks every function
//! there against them, with no knowledge of how the FMU is built ([`drive`]). [`machine`] follows
//! an instance's state from the outside, for randomized callers.
//!
//! It reads the FMU only through its model description and its C functions, so the same check
//! runs on a model linked into a test binary and on a packaged FMU's shared library.

pub mod description;
pub mod drive;
pub mod machine;
pub mod rules;
pub mod standard;

pub use description::Description;
pub use drive::{Fmu, Misbehaviour, Report};
pub use rules::{Deviation, Verdict, expected, layer_deviations};
pub use standard::{Interface, Standard, State};
