//! One FMU instance: the call-sequence state machines of Co-Simulation and Model Exchange, FMI
//! 2.0's and FMI 3.0's, around a [`Model`].
//!
//! Every method here takes Rust slices and a [`Log`]; the raw-pointer side lives in `entry`.
//! A call rejected for a bad argument or a wrong call sequence has no effect at all: the
//! instance stays in the state it was in and keeps everything it has computed or learned.
//!
//! `lookup`: the variable table by value reference; `permission`: which calls each state allows;
//! `values`: gets and sets with their checks; `cosim`: the life cycle and Co-Simulation steps;
//! `model_exchange`: Model Exchange's calls; `derivatives`: directional and adjoint products;
//! `store`: FMU states, their blobs and their restoration.

pub use crate::dialect::{Call, CallTable, Dialect, Values};

mod core;
mod cosim;
mod derivatives;
mod lookup;
mod model_exchange;
mod permission;
mod store;
mod values;

pub(crate) use core::LIVE;
pub use core::{CallResult, Core, Instance, Product};
pub use lookup::{Requested, Table};
pub use permission::allowed_in_both;
pub use values::{Incoming, Outgoing};
