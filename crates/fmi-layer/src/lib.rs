//! A generic FMI export layer: FMI 2.0 and FMI 3.0, Co-Simulation, and Model Exchange for models
//! that provide it, from one model and one variable table.
//!
//! A model implements [`Model`] (its variable table, getters and setters, initialization and
//! `do_step`; for Model Exchange its state derivatives, event indicators and discrete update);
//! [`export_fmi2!`] and [`export_fmi3!`] then generate the 44 `fmi2*` and the 75 `fmi3*`
//! functions over it in one library, and [`description::model_description`] and
//! [`description::model_description_fmi3`] write the two modelDescription.xml. The shared core owns
//! everything that does not depend on the standard, and nothing about the model:
//!
//! - the call-sequence state machines of both interfaces, from the rows of the call-state table
//!   both standards share and each front end's own rows (`instance`): a call in the wrong state (or of the other interface), an
//!   unknown value reference, a variable that may not be set now, a non-finite Real, a step that
//!   does not start at the FMU's time, or a non-positive step size is refused with an Error status
//!   and a message, and has no effect;
//! - the bodies of every function both standards share, with pointer checks and `catch_unwind`
//!   (`boundary`): no panic crosses the C ABI;
//! - logging with declared categories through the host's logger (FMI 2.0: always `"%s"` +
//!   message), and folding of the statuses reported in a call into its return value (`log`);
//! - FMU states: snapshots owned by the instance, and a versioned, length- and checksum-guarded
//!   serialized form that restores in a fresh process, through either standard (`state`);
//! - no process-wide mutable state: instances are independent and may live on different threads.
//!
//! The front ends (`fmi2`, `fmi3`) decode their standard's arguments, add what only their
//! standard has (FMI 2.0's status functions; FMI 3.0's array counts, byte Booleans, Int64
//! Enumerations, the independent variable, out-arguments), state their standard's rules and names
//! as a [`Dialect`] (its own call-state rows, state and type names, the rules only FMI 2.0 has),
//! and write their standard's XML. The core branches on a dialect's data only, never on which
//! standard it serves.

pub mod boundary;
pub mod capabilities;
pub mod description;
pub mod dialect;
pub mod fmi2;
pub mod fmi3;
pub mod instance;
pub mod log;
pub mod model;
pub mod state;
pub mod status;
#[cfg(feature = "testing")]
pub mod testing;
pub mod xml;

pub use dialect::Dialect;
pub use fmi2::types::Fmi2Status;
pub use log::Log;
pub use model::Named;
pub use model::{
    Causality, Declaration, DefaultExperiment, DerivativeRequest, EnumItem, EventUpdate, Experiment, Initial,
    InstantiateContext, Interface, Model, ModelInfo, Name, StepError, TIME_NAME, Unit, VarType, Variability, Variable,
};
pub use status::Status;
