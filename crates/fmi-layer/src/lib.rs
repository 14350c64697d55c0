//! A generic FMI 2.0 export layer: Co-Simulation, and Model Exchange for models that provide it.
//!
//! A model implements [`Model`] (its variable table, getters and setters, initialization and
//! `do_step`; for Model Exchange its state derivatives, event indicators and discrete update);
//! [`export_fmi2!`] then generates the 44 `fmi2*` functions of an FMI 2.0 FMU over it, and
//! [`xml::model_description`] writes its modelDescription.xml. The layer owns everything the
//! standard asks of an FMU and nothing about the model:
//!
//! - the call-sequence state machines of both interfaces in one allowed-state table
//!   (`instance`): a call in the wrong state (or of the other interface), an unknown value
//!   reference, a variable that may not be set now, a non-finite Real, a step that does not start
//!   at the FMU's time, or a non-positive step size is refused with fmi2Error and a message, and
//!   has no effect;
//! - pointer checks and `catch_unwind` at every entry point (`entry`): no panic crosses the C ABI;
//! - logging with declared categories through the host's logger, always as `"%s"` + message, and
//!   folding of the statuses reported in a call into its return value (`log`);
//! - FMU states: snapshots owned by the instance, and a versioned, length- and checksum-guarded
//!   serialized form that restores in a fresh process (`state`);
//! - no process-wide mutable state: instances are independent and may live on different threads.

pub mod boundary;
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

pub use fmi2::types::Fmi2Status;
pub use instance::Named;
pub use log::Log;
pub use model::{
    Causality, EnumItem, EventUpdate, Experiment, Initial, InstantiateContext, Interface, Model, ModelInfo, StepError,
    Unit, VarType, Variability, Variable,
};
pub use status::{Standard, Status};
